//! Issue 14's acceptance on the paper's case A (unmodified: its numbers do not move with the
//! contact model of modified flanks), 200 speeds over 500–25 000 rpm, at each of the three
//! loads: the frequency response of the study's settings, seeded by the perturbed-start and
//! the up/down sweeps, with the orbits of every branch at the 200 speeds (`--at`).
//!
//! Found (revision of this file): every periodic point of the perturbed-start sweep lies on a
//! stable branch of its least period, RMS within 10⁻⁴ relative: 200 of 200 at 470 N m (3 of
//! them reported as period 8 by the sweep's cycle test are period-2 orbits), 200 of 200 at
//! 310.2 N m, 192 of 192 at 155.1 N m (3 reported as period 8 are of period 2 or 4; 8 speeds
//! are not periodic within 8 mesh periods). No periodic point has a period without a branch.
//! Every jump of the up and down sweeps (6 up and 4 down at 470 N m, 8 and 4 at 310.2 N m,
//! 7 and 3 at 155.1 N m) is explained by a fold or period doubling of the branch it leaves:
//! within the two speeds it jumps between (widened by 0.5 %), and within 0.5 % of the jump
//! located to 1/25 of the sweep's spacing by a finer continuation without the sweeps' secant
//! extrapolation (which can jump off a stable orbit: see `check_jumps`).

use spurlab::dynamics::continuation::{BifurcationKind, EndKind, Frf, FrfBranch, Stability};
use spurlab::dynamics::{Branch, Initial, Sweep, SweepSettings, speed_response};
use spurlab::fe::ComplianceCache;
use spurlab::run::Engine;

/// Case A at load `index`: the perturbed-start sweep, the up/down sweep, the FRF with the
/// orbits at the sweep's speeds, and the model.
fn case_a(index: usize) -> (Sweep, Sweep, Frf, spurlab::dynamics::GearMesh) {
    let study =
        spurlab::study::load(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/paper.yaml").as_ref())
            .unwrap();
    let compliance = ComplianceCache::new(spurlab::fe::default_cache_dir())
        .pair(&study.pair, &study.ste.fe)
        .unwrap();
    let engine = Engine::new(&study, &compliance).unwrap();
    let ste = engine
        .ste(&study.relief_box.unmodified(), study.loads[index].torque)
        .unwrap();
    let s = study.dynamics.sweep;
    assert_eq!((s.speeds, s.rpm_min, s.rpm_max), (200, 500.0, 25000.0));
    let perturbed = engine.sweep(&ste, &s).unwrap();
    let continuation = engine
        .sweep(
            &ste,
            &SweepSettings {
                initial: Initial::Continuation,
                ..s
            },
        )
        .unwrap();
    let frf = engine
        .frf(
            &ste,
            &study.dynamics.frf,
            &s,
            &[&perturbed, &continuation],
            &perturbed.rpm,
        )
        .unwrap();
    let mesh = engine.mesh(&ste, Vec::new()).unwrap();
    (perturbed, continuation, frf, mesh)
}

/// The stable orbit at speed index `i` whose period divides `n` and whose RMS is within
/// `tol`·RMS of `rms`: (branch, its period).
fn on_branch_within(frf: &Frf, i: usize, n: u32, rms: f64, tol: f64) -> Option<(usize, u32)> {
    frf.at[i]
        .orbits
        .iter()
        .find(|o| {
            o.stability == Stability::Stable
                && n.is_multiple_of(o.period)
                && (o.rms - rms).abs() <= tol * rms
        })
        .map(|o| (o.branch, o.period))
}

/// [`on_branch_within`] 10⁻⁴: the acceptance's test.
fn on_stable_branch(frf: &Frf, i: usize, n: u32, rms: f64) -> Option<(usize, u32)> {
    on_branch_within(frf, i, n, rms, 1e-4)
}

/// Periods up to 8 all divide this (the sweeps' longest cycle).
const ANY_PERIOD: u32 = 840;

/// The branch of a point of an up or down sweep. Those converge to their steady state with an
/// absolute tolerance (10⁻⁶ on the section) from a nearby start, so at a tiny RMS 10⁻⁴
/// relative is more than they resolve: within max(10⁻⁴·RMS, 10⁻⁶) then. A point without a
/// detected cycle (not converged in time) is matched by its RMS alone.
fn sweep_branch(frf: &Frf, sweep: &Branch, i: usize) -> Option<usize> {
    let rms = sweep.rms[i]?;
    let n = sweep.periodicity[i].unwrap_or(ANY_PERIOD);
    on_branch_within(frf, i, n, rms, 1e-4f64.max(1e-6 / rms)).map(|(b, _)| b)
}

struct Counts {
    periodic: usize,
    on_branch: usize,
    by_least_period: usize,
    not_periodic: usize,
    no_branch_of_period: usize,
}

fn perturbed_points_on_branches(load: usize) -> Counts {
    let (perturbed, _, frf, _) = case_a(load);
    for f in &frf.failures {
        eprintln!("load {load}: {}", f.message);
    }
    assert!(
        frf.liouville_max_rel_error < 1e-8,
        "Liouville {:e}",
        frf.liouville_max_rel_error
    );
    let r = &perturbed.response;
    let mut c = Counts {
        periodic: 0,
        on_branch: 0,
        by_least_period: 0,
        not_periodic: 0,
        no_branch_of_period: 0,
    };
    let mut missing = vec![];
    for i in 0..perturbed.rpm.len() {
        let (Some(n), Some(rms)) = (r.periodicity[i], r.rms[i]) else {
            // A transient that did not settle on a cycle within the sweep's budget. It is still
            // near an orbit that attracts slowly: a stable one whose multipliers have a modulus
            // near 1, or one just past a period doubling (|μ| slightly above 1).
            c.not_periodic += 1;
            let slow = |o: &&spurlab::dynamics::continuation::frf::AtOrbit| {
                o.multipliers.iter().all(|m| m[0].hypot(m[1]) < 1.01)
            };
            let nearest = r.rms[i].and_then(|rms| {
                frf.at[i]
                    .orbits
                    .iter()
                    .filter(slow)
                    .map(|o| ((o.rms - rms).abs() / rms, o.period))
                    .min_by(|a, b| a.0.total_cmp(&b.0))
            });
            eprintln!(
                "load {load}: not periodic at {:.0} rpm, RMS {:?}; nearest slowly attracting \
                 orbit (relative RMS difference, period) {nearest:?}",
                perturbed.rpm[i], r.rms[i]
            );
            assert!(
                nearest.is_some_and(|(d, _)| d < 0.05),
                "load {load}, {:.0} rpm: not periodic and far from every orbit",
                perturbed.rpm[i]
            );
            continue;
        };
        c.periodic += 1;
        if !frf.branches.iter().any(|b| n.is_multiple_of(b.period)) {
            c.no_branch_of_period += 1;
        }
        match on_stable_branch(&frf, i, n, rms) {
            Some((_, p)) => {
                c.on_branch += 1;
                c.by_least_period += usize::from(p != n);
            }
            None => missing.push((perturbed.rpm[i], n, rms, &frf.at[i].orbits)),
        }
    }
    assert!(missing.is_empty(), "not on a stable branch: {missing:#?}");
    c
}

#[test]
fn case_a_nominal_perturbed_start_lies_on_stable_branches() {
    // Measured: 199 periodic, all on a stable branch; one (24 631 rpm) still settling onto the
    // stable period-3 orbit (RMS 0.4 % away, |μ| = 0.93 per three periods).
    let c = perturbed_points_on_branches(0);
    assert_eq!(c.periodic + c.not_periodic, 200);
    assert_eq!(c.on_branch, c.periodic);
    assert!(c.not_periodic <= 1, "{} not periodic", c.not_periodic);
    assert_eq!(c.no_branch_of_period, 0);
    assert!(c.by_least_period <= 3, "{}", c.by_least_period);
}

#[test]
fn case_a_at_66_percent_perturbed_start_lies_on_stable_branches() {
    let c = perturbed_points_on_branches(1);
    assert_eq!((c.periodic, c.on_branch, c.not_periodic), (200, 200, 0));
    assert_eq!(c.no_branch_of_period, 0);
}

#[test]
fn case_a_at_33_percent_perturbed_start_lies_on_stable_branches() {
    // Measured: 191 periodic, all on a stable branch; 9 still settling: 6533 rpm next to the
    // period-1 orbit just past its period doubling at 6528 rpm (μ = −1.004), and eight between
    // 17 100 and 18 600 rpm onto the stable period-4 orbits (|μ| ≈ 0.87 per four periods).
    let c = perturbed_points_on_branches(2);
    assert_eq!(c.periodic + c.not_periodic, 200);
    assert_eq!(c.on_branch, c.periodic);
    assert_eq!(c.no_branch_of_period, 0);
    assert!(c.not_periodic <= 9, "{} not periodic", c.not_periodic);
}

#[test]
fn both_period_doublings_of_a_bubble_get_its_doubled_branch() {
    // At 155.1 N m a period-4 branch born at the period doubling of a period-2 branch at
    // 7963 rpm collapses back onto it at the one at 7040 rpm. The switch at 7040 rpm, tried
    // first, did not converge and was reported as a failure; it is that same branch.
    let (_, _, frf, _) = case_a(2);
    assert!(frf.failures.is_empty(), "{:#?}", frf.failures);
    let pd = |rpm: f64| {
        frf.bifurcations
            .iter()
            .find(|b| b.kind == BifurcationKind::PeriodDoubling && (b.rpm - rpm).abs() < 5.0)
            .unwrap_or_else(|| panic!("no period doubling near {rpm} rpm"))
    };
    let (low, high) = (pd(7040.0), pd(7963.0));
    assert_eq!(low.branch, high.branch);
    let doubled = high.doubled_branch.expect("a switch at 7963 rpm");
    assert_eq!(low.doubled_branch, Some(doubled));
    let ends = &frf.branches[doubled].ends;
    assert!(
        ends.iter()
            .any(|e| e.kind == EndKind::Collapsed && (e.rpm - low.rpm).abs() < 1.0),
        "{ends:?}"
    );
}

/// Issue 21: at 470 N m the period-2 branches born at the period doublings of 19 451 and
/// 21 153 rpm (the bounds of the principal parametric instability) start as vertical families
/// of orbits at one speed, where the period-2 map is linear and the multiplier is 1. Every
/// point of them while contact holds (min x̄ − 1 beyond the contact layer, 20/λb, as in the
/// unit tests' grazing test) is neutral, none stable or unstable. Measured: 6 and 8 points,
/// |μ| − 1 within 1.2·10⁻⁸ and 1.3·10⁻⁸ of 0 (τ = 10⁻⁶). The next orbit, in the contact
/// layer at the same speed to 10⁻⁶ rpm, is still neutral at 19 451 rpm and unstable at
/// 21 153 rpm (|μ| = 1 + 9.7·10⁻⁶), where the branch leaves the family. And no bifurcation is listed twice (same kind and branch within 10⁻⁶ of the speed)
/// at 470 and 310.2 N m: the ends of the families once gave spurious folds beside the real
/// ones (19 195 and 6614.6 rpm at 310.2 N m).
#[test]
fn case_a_period_doubled_families_are_neutral_and_no_bifurcation_is_listed_twice() {
    for load in [0, 1] {
        let (_, _, frf, mesh) = case_a(load);
        for (i, a) in frf.bifurcations.iter().enumerate() {
            for b in &frf.bifurcations[i + 1..] {
                assert!(
                    a.kind != b.kind
                        || a.branch != b.branch
                        || (a.rpm - b.rpm).abs() > 1e-6 * a.rpm,
                    "load {load}: {:?} at {} rpm listed twice on branch {} ({} rpm)",
                    a.kind,
                    a.rpm,
                    a.branch,
                    b.rpm
                );
            }
        }
        if load != 0 {
            continue;
        }
        for at in [19451.0, 21153.0] {
            let b = frf
                .branches
                .iter()
                .find(|b| {
                    b.period == 2 && b.start.parent.is_some() && (b.start.rpm - at).abs() < 1.0
                })
                .unwrap_or_else(|| panic!("no period-2 branch from {at} rpm"));
            let family: Vec<_> = b
                .points
                .iter()
                .take_while(|p| {
                    (p.rpm - b.start.rpm).abs() <= 1e-6 * at
                        && (p.min - 1.0) * mesh.lambda_b >= 20.0
                })
                .collect();
            assert!(family.len() >= 5, "{at} rpm: {} points", family.len());
            for p in &family {
                assert_eq!(
                    p.stability,
                    Stability::Neutral,
                    "{at} rpm, RMS {}: multipliers {:?}",
                    p.rms,
                    p.multipliers
                );
            }
        }
    }
}

/// The stable stretch of branch `b` from the orbit at (rpm, rms) towards the speed `towards`:
/// its points (rpm, rms) in that direction, and where it ends before `towards` (rpm and kind of
/// the first point that is a bifurcation or unstable), `None` if it gets there stably.
#[allow(clippy::type_complexity)]
fn stretch(
    b: &FrfBranch,
    rpm: f64,
    rms: f64,
    towards: f64,
) -> (Vec<(f64, f64)>, Option<(f64, Option<BifurcationKind>)>) {
    let p = &b.points;
    let at = |k: usize| {
        let f = (rpm - p[k].rpm) / (p[k + 1].rpm - p[k].rpm);
        p[k].rms + f * (p[k + 1].rms - p[k].rms)
    };
    let k = (0..p.len() - 1)
        .filter(|&k| (p[k].rpm - rpm) * (p[k + 1].rpm - rpm) <= 0.0 && p[k].rpm != p[k + 1].rpm)
        .min_by(|&a, &c| (at(a) - rms).abs().total_cmp(&(at(c) - rms).abs()))
        .expect("the orbit's branch crosses its speed");
    let up = towards > rpm;
    let forward = (p[k + 1].rpm > p[k].rpm) == up;
    let idx: Vec<usize> = if forward {
        (k + 1..p.len()).collect()
    } else {
        (0..=k).rev().collect()
    };
    let mut path = vec![(rpm, at(k))];
    for i in idx {
        let q = &p[i];
        path.push((q.rpm, q.rms));
        if (up && q.rpm >= towards) || (!up && q.rpm <= towards) {
            return (path, None);
        }
        if q.bifurcation.is_some() || q.stability != Stability::Stable {
            return (path, Some((q.rpm, q.bifurcation)));
        }
    }
    (path, None)
}

/// The RMS on a path of (rpm, rms) at `rpm` (linear), `None` beyond its end.
fn on_path(path: &[(f64, f64)], rpm: f64) -> Option<f64> {
    path.windows(2).find_map(|w| {
        let ((a, ra), (b, rb)) = (w[0], w[1]);
        ((a - rpm) * (b - rpm) <= 0.0 && a != b).then(|| ra + (rpm - a) / (b - a) * (rb - ra))
    })
}

/// The jumps of one sweep direction and the bifurcation that explains each (module doc).
fn check_jumps(
    mesh: &spurlab::dynamics::GearMesh,
    s: &SweepSettings,
    rpm: &[f64],
    sweep: &Branch,
    frf: &Frf,
    downward: bool,
) -> usize {
    let order: Vec<usize> = if downward {
        (0..rpm.len()).rev().collect()
    } else {
        (0..rpm.len()).collect()
    };
    let mut jumps = 0;
    for w in order.windows(2) {
        let (i, j) = (w[0], w[1]);
        let (Some(n), Some(rms)) = (sweep.periodicity[i], sweep.rms[i]) else {
            continue;
        };
        let Some(b) = sweep_branch(frf, sweep, i) else {
            panic!(
                "{} rpm: the sweep's orbit (period {n}, RMS {rms}) is on no stable branch: {:?}; \
                 {:?}",
                rpm[i],
                frf.at[i]
                    .orbits
                    .iter()
                    .map(|o| (o.branch, o.period, o.stability, o.rms))
                    .collect::<Vec<_>>(),
                frf.failures
            );
        };
        let (path, end) = stretch(&frf.branches[b], rpm[i], rms, rpm[j]);
        let next = sweep_branch(frf, sweep, j);
        let continues = end.is_none() && next == Some(b);
        if continues {
            continue;
        }
        jumps += 1;
        // A sweep may leave a stable branch a step early, where the previous speed's state
        // lies outside the shrinking basin of the orbit next to a fold: look one spacing on.
        let (path, end) = match end {
            Some(e) => (path, Some(e)),
            None => stretch(&frf.branches[b], rpm[i], rms, 2.0 * rpm[j] - rpm[i]),
        };
        let Some((at, kind)) = end else {
            panic!(
                "the sweep leaves branch {b} between {} and {} rpm where the branch goes on: \
                 {rms} → {:?} (period {:?}), next {next:?}, orbits {:?}, failures {:?}",
                rpm[i],
                rpm[j],
                sweep.rms[j],
                sweep.periodicity[j],
                frf.at[j]
                    .orbits
                    .iter()
                    .map(|o| (o.branch, o.period, o.stability, o.rms))
                    .collect::<Vec<_>>(),
                frf.failures
            );
        };
        assert!(
            matches!(
                kind,
                Some(BifurcationKind::Fold | BifurcationKind::PeriodDoubling)
            ),
            "branch {b} ends at {at} rpm without a fold or period doubling ({kind:?})"
        );
        // The sweep's own jump, between two of its speeds.
        let (lo, hi) = (rpm[i].min(rpm[j]), rpm[i].max(rpm[j]));
        assert!(
            at >= lo * (1.0 - 0.005) && at <= hi * (1.0 + 0.005),
            "the sweep jumps between {lo} and {hi} rpm, {kind:?} of branch {b} at {at} rpm"
        );
        // Locate the jump to 1/25 of the spacing by a finer continuation from speed i: the
        // first sub-speed whose response is not a stable orbit of branch b (Newton at that
        // speed) while the branch's stable stretch reaches that far. Next to a fold a
        // multiplier approaches 1 and the transient decays slowly, so the steady state is taken
        // as on the branch within 5 % of the RMS (a jump changes it far more).
        let sub: Vec<f64> = (1..=25)
            .map(|k| rpm[i] + k as f64 * (rpm[j] - rpm[i]) / 25.0)
            .collect();
        let orbits = frf.orbits_at(
            mesh,
            &sub.iter()
                .map(|&r| mesh.mesh_frequency_ratio(r))
                .collect::<Vec<_>>(),
        );
        let mut state = sweep.poincare[i].unwrap();
        let mut last = rpm[i];
        // Without the sweeps' secant extrapolation: it can jump off a stable orbit (found at
        // 155.1 N m, 20 479 rpm: from the period-2 orbit 5 rpm below, the accelerated sweep ends
        // on a transient of RMS 0.008, the plain integration stays on the orbit, RMS 0.0632).
        let fine = SweepSettings {
            extrapolate: false,
            ..*s
        };
        let mut jump = None;
        for (&r, at_r) in sub.iter().zip(&orbits) {
            let resp = speed_response(mesh, r, state, &fine).unwrap();
            state = resp.end_state;
            let on = on_path(&path, r).is_some()
                && at_r.orbits.iter().any(|o| {
                    o.branch == b
                        && o.stability == Stability::Stable
                        && (o.rms - resp.rms).abs() <= 0.05 * resp.rms
                });
            if !on {
                jump = Some((last, r));
                break;
            }
            last = r;
        }
        let (a, c) = jump.unwrap_or((last, rpm[j]));
        let (lo, hi) = (a.min(c), a.max(c));
        assert!(
            at >= lo * (1.0 - 0.005) && at <= hi * (1.0 + 0.005),
            "jump between {lo} and {hi} rpm, {kind:?} of branch {b} at {at} rpm"
        );
    }
    jumps
}

#[test]
fn case_a_jumps_of_the_up_and_down_sweeps_are_at_folds_or_period_doublings() {
    for load in 0..3 {
        let (_, cont, frf, mesh) = case_a(load);
        let s = cont.settings;
        let up = check_jumps(&mesh, &s, &cont.rpm, &cont.response, &frf, false);
        let down = check_jumps(
            &mesh,
            &s,
            &cont.rpm,
            cont.down.as_ref().unwrap(),
            &frf,
            true,
        );
        eprintln!("load {load}: {up} jumps up, {down} down, each at a fold or period doubling");
        assert!(
            up >= 1 && down >= 1,
            "load {load}: {up} jumps up, {down} down"
        );
    }
}
