//! The frequency response: every branch of periodic orbits that the procedure finds over a
//! speed range, their stability and bifurcations, and the orbits at asked speeds.
//!
//! **Starts**, in this order (Deliver 2 of issue 14):
//! 1. the linear-regime orbit at the lowest speed: Newton from the rest state
//!    ([`ForcedSystem::rest_state`], the static deflection), period 1;
//! 2. at every period-doubling point of a computed branch, the doubled branch
//!    ([`super::bifurcation`]), while its period is at most [`FrfSettings::max_switch_period`];
//! 3. every periodic attractor that a sweep reached ([`Seed`], from [`seeds_of`]: the perturbed
//!    start and the up and down continuation), in sweep order, unless a computed branch of its
//!    period already passes through it; each new branch is again followed by its switches.
//!
//! A start is "on a computed branch" when the branch's section point (any of its n iterates,
//! linearly interpolated in Ω between two computed points) is within 10⁻³ of it (max norm);
//! between 10⁻³ and 0.05 (or half the segment's length, if longer) the branch point is solved
//! at that Ω by Newton and compared within 10⁻⁶ (or 10 Newton tolerances). Every new branch is
//! followed both ways from its start (a doubled branch only away from its parent) and ends
//! where it runs onto a branch computed before it, by the same test.
//!
//! **Orbits at a speed** ([`frequency_response`]'s `at`): every crossing of a computed branch with
//! the speed, solved by Newton at exactly that speed from the interpolated point; repeats (the
//! same orbit from two segments) are dropped.
//!
//! A period doubling where an earlier doubled branch already ends by collapsing (the two period
//! doublings of a bubble) gets that branch as its doubled branch, without a switch of its own.
//!
//! Failures (a start whose Newton iteration does not converge, a step-size collapse, an empty
//! range) are reported per branch in [`Frf::failures`]; the other branches go on. The result
//! depends only on the inputs: branches are computed in a fixed order, and the orbits at the
//! asked speeds, computed in parallel, are collected in order.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::arclength::{COLLAPSE_GAP, Direction, End, follow};
use super::bifurcation::switch_at_period_doubling;
use super::corrector::{Point, Vec3, tangent, unknowns};
use super::floquet::Kind;
use super::floquet::{Stability, liouville_error, multipliers};
use super::settings::FrfSettings;
use super::shooting::{ForcedSystem, Orbit, divisor_gap, refine};
use crate::dynamics::ode::State;
use crate::dynamics::{DynamicsError, GearMesh, Initial, Sweep};

/// Where a branch started.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Source {
    /// The linear-regime orbit at the lowest speed.
    Linear,
    /// A periodic attractor of the perturbed-start sweep.
    Perturbed,
    /// A periodic attractor of the up or down continuation sweep.
    SweepUp,
    SweepDown,
    /// The period-doubling point of another branch.
    PeriodDoubling,
}

/// A periodic attractor reached by a sweep: a candidate start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Seed {
    pub source: Source,
    pub omega: f64,
    pub period: u32,
    /// The section point at phase 0.
    pub point: State,
}

/// The periodic attractors of a sweep (perturbed start, or the up and down continuation), in
/// speed order, up then down.
pub fn seeds_of(sweep: &Sweep) -> Vec<Seed> {
    let first = match sweep.settings.initial {
        Initial::Perturbed { .. } => Source::Perturbed,
        Initial::Continuation => Source::SweepUp,
    };
    let mut out = Vec::new();
    let branches = std::iter::once((first, &sweep.response))
        .chain(sweep.down.iter().map(|d| (Source::SweepDown, d)));
    for (source, b) in branches {
        for (i, &omega) in sweep.mesh_frequency_ratio.iter().enumerate() {
            if let (Some(period), Some(point)) = (b.periodicity[i], b.poincare[i]) {
                out.push(Seed {
                    source,
                    omega,
                    period,
                    point,
                });
            }
        }
    }
    out
}

/// One computed point of a branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrfPoint {
    pub rpm: f64,
    pub mesh_frequency_ratio: f64,
    /// RMS of x̄ − mean x̄ over the orbit's periods, as in the sweeps; max, min, mean of x̄.
    pub rms: f64,
    pub max: f64,
    pub min: f64,
    pub mean: f64,
    /// Where the multipliers lie against the unit circle, with the band of
    /// [`FrfSettings::neutral_tolerance`].
    pub stability: Stability,
    /// Floquet multipliers (re, im), the larger modulus first.
    pub multipliers: [[f64; 2]; 2],
    /// (x̄, x̄') at mesh phase 0.
    pub poincare: State,
    /// The bifurcation located at this point.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bifurcation: Option<Kind>,
    /// K_v = max F_dyn/F_static over the orbit, where computed
    /// ([`add_dynamic_factors`](crate::dynamics::mesh_force::add_dynamic_factors)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dynamic_factor: Option<f64>,
}

/// How a branch started.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Start {
    pub source: Source,
    pub rpm: f64,
    /// The branch whose period doubling it started from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parent: Option<usize>,
}

/// How one end of a branch came about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EndKind {
    /// The speed range's bound.
    Range,
    /// Back at its own start: a closed branch (an isola when it never reaches the range's
    /// bounds).
    Closed,
    /// The orbits collapsed onto orbits of a divisor period (the far end of a doubled branch).
    Collapsed,
    /// It ran onto another computed branch.
    Joined,
    /// An orbit left the model's range: its amplitude exceeded `max_amplitude`.
    Amplitude,
    /// The point cap.
    PointCap,
    /// The step size fell below its minimum: a failure.
    StepCollapse,
    /// The branch was continued in one direction only (from a period doubling).
    Start,
}

/// One end of a branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BranchEnd {
    pub kind: EndKind,
    pub rpm: f64,
    /// The other branch (`joined`) or the divisor period (`collapsed`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub other: Option<usize>,
}

/// A branch of period-n orbits, its points ordered along the arclength.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrfBranch {
    pub period: u32,
    pub start: Start,
    /// The ends at the first and the last point.
    pub ends: [BranchEnd; 2],
    pub points: Vec<FrfPoint>,
}

/// A located bifurcation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Bifurcation {
    pub kind: Kind,
    /// Index into [`Frf::branches`].
    pub branch: usize,
    pub rpm: f64,
    pub mesh_frequency_ratio: f64,
    pub rms: f64,
    pub multipliers: [[f64; 2]; 2],
    /// For a period doubling: the doubled branch started there, or the one it joins.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub doubled_branch: Option<usize>,
}

/// A failure, with the branch it belongs to (none for a start that produced no branch).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrfFailure {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub branch: Option<usize>,
    pub rpm: f64,
    pub message: String,
}

/// One orbit at an asked speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AtOrbit {
    pub branch: usize,
    pub period: u32,
    pub rms: f64,
    pub max: f64,
    pub min: f64,
    pub mean: f64,
    pub stability: Stability,
    pub multipliers: [[f64; 2]; 2],
    pub poincare: State,
}

/// All the orbits of the computed branches at one asked speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AtSpeed {
    pub rpm: f64,
    pub orbits: Vec<AtOrbit>,
    /// Crossings whose Newton iteration failed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub failures: Vec<FrfFailure>,
}

/// How the sweeps' attractors were used.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SeedCounts {
    /// Periodic attractors offered (of period ≤ max_period).
    pub offered: usize,
    /// Already on a computed branch.
    pub on_branch: usize,
    /// Started a new branch.
    pub started: usize,
    /// Whose Newton iteration failed.
    pub failed: usize,
    /// Of a period above max_period.
    pub too_long: usize,
}

/// The frequency response of one model over a speed range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Frf {
    pub settings: FrfSettings,
    pub rpm_min: f64,
    pub rpm_max: f64,
    pub branches: Vec<FrfBranch>,
    pub bifurcations: Vec<Bifurcation>,
    /// max over all points of |det M / e^{n T tr J} − 1|.
    pub liouville_max_rel_error: f64,
    pub seeds: SeedCounts,
    pub failures: Vec<FrfFailure>,
    /// The orbits at the asked speeds (none asked: empty).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub at: Vec<AtSpeed>,
}

/// A branch under construction.
struct Computed {
    period: u32,
    start: Start,
    points: Vec<Point>,
    ends: [BranchEnd; 2],
}

/// A start near a computed branch: within [`NEAR`] it is on it; up to [`FAR`] Newton decides.
const NEAR: f64 = 1e-3;
const FAR: f64 = 0.05;
/// Two Newton solutions closer than this (max norm) are the same orbit.
const SAME_ORBIT: f64 = 1e-6;

fn max_dist(a: State, b: State) -> f64 {
    (a[0] - b[0]).abs().max((a[1] - b[1]).abs())
}

struct Builder<'a, S: ForcedSystem> {
    system: &'a S,
    s: &'a FrfSettings,
    range: (f64, f64),
    branches: Vec<Computed>,
    failures: Vec<FrfFailure>,
    seeds: SeedCounts,
    /// Period-doubling points waiting for their switch: (branch, point index).
    pending: std::collections::VecDeque<(usize, usize)>,
    /// The doubled branch of each period doubling handled: (branch, point) → branch.
    doubled: Vec<((usize, usize), usize)>,
    /// Period doublings whose switch failed, with the failure, until [`Self::settle_unswitched`].
    unswitched: Vec<((usize, usize), FrfFailure)>,
}

impl<S: ForcedSystem> Builder<'_, S> {
    fn rpm(&self, omega: f64) -> f64 {
        self.system.rpm(omega)
    }

    /// The computed branch of `period` nearest to x at Ω: (branch, distance, interpolated
    /// point, length of the segment interpolated on).
    fn nearest(&self, period: u32, omega: f64, x: State) -> Option<(usize, f64, State, f64)> {
        let mut best: Option<(usize, f64, State, f64)> = None;
        for (bi, b) in self.branches.iter().enumerate() {
            if b.period != period {
                continue;
            }
            for w in b.points.windows(2) {
                let (p, q) = (&w[0].orbit, &w[1].orbit);
                let (lo, hi) = (p.omega.min(q.omega), p.omega.max(q.omega));
                if omega < lo || omega > hi {
                    continue;
                }
                let f = if hi > lo {
                    (omega - p.omega) / (q.omega - p.omega)
                } else {
                    0.0
                };
                for k in 0..period as usize {
                    let (a, c) = (p.map.iterates[k], q.map.iterates[k]);
                    let y = [a[0] + f * (c[0] - a[0]), a[1] + f * (c[1] - a[1])];
                    let d = max_dist(y, x);
                    if best.is_none_or(|(_, bd, _, _)| d < bd) {
                        best = Some((bi, d, y, max_dist(a, c)));
                    }
                }
            }
        }
        best
    }

    /// The branch an orbit lies on, if any (module doc).
    fn on_branch(&self, orbit: &Orbit) -> Option<usize> {
        let (b, d, y, segment) = self.nearest(orbit.period, orbit.omega, orbit.point())?;
        if d <= NEAR {
            return Some(b);
        }
        // Linear interpolation on a long segment may miss its curve by a part of its length.
        if d > FAR.max(0.5 * segment) {
            return None;
        }
        let other = refine(self.system, orbit.omega, orbit.period, y, self.s).ok()?;
        let x = orbit.point();
        other
            .map
            .iterates
            .iter()
            .take(orbit.period as usize)
            .any(|&it| max_dist(it, x) <= SAME_ORBIT.max(10.0 * self.s.newton_tol))
            .then_some(b)
    }

    fn end_of(&self, d: &Direction, start_omega: f64) -> BranchEnd {
        let last = d.points.last().map_or(start_omega, |p| p.orbit.omega);
        let (kind, omega, other) = match &d.end {
            End::Range(om) => (EndKind::Range, *om, None),
            End::Closed { .. } => (EndKind::Closed, last, None),
            End::Collapsed { period, omega } => {
                (EndKind::Collapsed, *omega, Some(*period as usize))
            }
            End::Joined { branch, omega } => (EndKind::Joined, *omega, Some(*branch)),
            End::Amplitude(om) => (EndKind::Amplitude, *om, None),
            End::PointCap => (EndKind::PointCap, last, None),
            End::StepCollapse { omega, .. } => (EndKind::StepCollapse, *omega, None),
        };
        BranchEnd {
            kind,
            rpm: self.rpm(omega),
            other,
        }
    }

    /// Follows a new branch from `start` (both ways, or only along its tangent when `one_way`)
    /// and records it with its failures and pending period doublings.
    fn add(&mut self, start: Point, source: Source, parent: Option<usize>, one_way: bool) {
        let index = self.branches.len();
        let period = start.orbit.period;
        let copies: Vec<Vec3> = start.orbit.map.iterates[..period as usize]
            .iter()
            .map(|&x| unknowns(x, start.orbit.omega))
            .collect();
        let joins = |o: &Orbit| self.on_branch(o);
        let forward = follow(
            self.system,
            &start,
            start.tangent,
            self.range,
            &copies,
            &joins,
            self.s,
        );
        let closed = matches!(forward.end, End::Closed { .. });
        let closes_on_start = forward.end == End::Closed { shift: 0 };
        let backward = if one_way || closed {
            None
        } else {
            let back = start.tangent.map(|v| -v);
            Some(follow(
                self.system,
                &start,
                back,
                self.range,
                &copies,
                &joins,
                self.s,
            ))
        };
        let omega0 = start.orbit.omega;
        let forward_end = self.end_of(&forward, omega0);
        let backward_end = match &backward {
            Some(d) => self.end_of(d, omega0),
            None => BranchEnd {
                kind: if closed {
                    EndKind::Closed
                } else {
                    EndKind::Start
                },
                rpm: self.rpm(omega0),
                other: None,
            },
        };
        let start_rpm = self.rpm(omega0);
        let label = |dir: &str| {
            format!(
                "branch {index} (period {period}, {} at {} rpm), {dir}",
                source_text(source),
                sig(start_rpm)
            )
        };
        for (d, dir) in [(Some(&forward), "forward"), (backward.as_ref(), "backward")] {
            if let Some(Direction {
                end: End::StepCollapse { omega, error },
                ..
            }) = d
            {
                self.failures.push(FrfFailure {
                    branch: Some(index),
                    rpm: self.rpm(*omega),
                    message: format!(
                        "{}: the step size fell below {:e} at {} rpm: {error}",
                        label(dir),
                        self.s.step_min,
                        sig(self.rpm(*omega))
                    ),
                });
            }
            if let Some(Direction {
                end: End::PointCap, ..
            }) = d
            {
                self.failures.push(FrfFailure {
                    branch: Some(index),
                    rpm: self.rpm(
                        d.and_then(|d| d.points.last())
                            .map_or(omega0, |p| p.orbit.omega),
                    ),
                    message: format!(
                        "{}: stopped at the cap of {} points",
                        label(dir),
                        self.s.max_points
                    ),
                });
            }
        }
        let mut points: Vec<Point> = backward
            .map(|d| d.points.into_iter().rev().collect())
            .unwrap_or_default();
        points.push(start);
        points.extend(forward.points);
        if closes_on_start {
            let first = points[0].clone();
            points.push(Point {
                event: None,
                ..first
            });
        }
        for (i, p) in points.iter().enumerate() {
            if p.event == Some(Kind::PeriodDoubling)
                && 2 * period <= self.s.max_switch_period.min(self.s.max_period)
            {
                self.pending.push_back((index, i));
            }
        }
        self.branches.push(Computed {
            period,
            start: Start {
                source,
                rpm: start_rpm,
                parent,
            },
            points,
            ends: [backward_end, forward_end],
        });
    }

    /// Switches at every pending period doubling, and at those of the branches it creates.
    fn switch_all(&mut self) {
        while let Some((b, i)) = self.pending.pop_front() {
            let pd = self.branches[b].points[i].orbit.clone();
            if let Some(existing) = self.collapsed_at(&pd) {
                self.doubled.push(((b, i), existing));
                continue;
            }
            match switch_at_period_doubling(self.system, &pd, self.s) {
                Ok(start) => {
                    if let Some(existing) = self.on_branch(&start.orbit) {
                        self.doubled.push(((b, i), existing));
                        continue;
                    }
                    self.doubled.push(((b, i), self.branches.len()));
                    self.add(start, Source::PeriodDoubling, Some(b), true);
                }
                Err(e) => self.unswitched.push((
                    (b, i),
                    FrfFailure {
                        branch: Some(b),
                        rpm: self.rpm(pd.omega),
                        message: format!(
                            "branch {b}: no switch onto the period-{} branch at the period \
                             doubling at {} rpm: {e}",
                            2 * pd.period,
                            sig(self.rpm(pd.omega))
                        ),
                    },
                )),
            }
        }
    }

    /// The switches that failed: a doubled branch computed after the attempt may end at the
    /// period doubling (the other end of a bubble); the rest are failures.
    fn settle_unswitched(&mut self) {
        for ((b, i), failure) in std::mem::take(&mut self.unswitched) {
            match self.collapsed_at(&self.branches[b].points[i].orbit) {
                Some(existing) => self.doubled.push(((b, i), existing)),
                None => self.failures.push(failure),
            }
        }
    }

    /// The doubled branch computed so far that ends by collapsing onto the period-doubling
    /// orbit `pd`: a branch of period 2n born at one period doubling of a period-n branch can
    /// end at another (a bubble), and that one needs no switch of its own. Its end is where the
    /// doubled orbits are within [`COLLAPSE_GAP`] of twice a period-n orbit, so within
    /// [`FAR`] of `pd`'s section point, at a speed within 1e-4 of its.
    fn collapsed_at(&self, pd: &Orbit) -> Option<usize> {
        let x = pd.point();
        let at_pd = |p: &Point| {
            (p.orbit.omega - pd.omega).abs() <= 1e-4 * pd.omega
                && p.orbit
                    .map
                    .iterates
                    .iter()
                    .any(|&it| max_dist(it, x) <= FAR)
        };
        self.branches.iter().position(|b| {
            let ends = b.ends.iter().zip([b.points.first(), b.points.last()]);
            b.period == 2 * pd.period
                && ends
                    .filter(|(end, _)| end.kind == EndKind::Collapsed)
                    .any(|(_, p)| p.is_some_and(at_pd))
        })
    }

    /// A start at `orbit`, its tangent pointing to higher speeds.
    fn start_point(&self, orbit: Orbit) -> Option<Point> {
        let t = tangent(&orbit, [0.0, 0.0, 1.0])?;
        Some(Point {
            orbit,
            tangent: t,
            event: None,
        })
    }

    fn seed(&mut self, seed: &Seed) {
        let s = self.s;
        if seed.period > s.max_period {
            self.seeds.too_long += 1;
            return;
        }
        self.seeds.offered += 1;
        if let Some((_, d, _, _)) = self.nearest(seed.period, seed.omega, seed.point)
            && d <= NEAR
        {
            self.seeds.on_branch += 1;
            return;
        }
        let refined = refine(self.system, seed.omega, seed.period, seed.point, s);
        let orbit = match refined {
            Ok(o) => o,
            Err(e) => {
                self.seeds.failed += 1;
                self.failures.push(FrfFailure {
                    branch: None,
                    rpm: self.rpm(seed.omega),
                    message: format!(
                        "the period-{} attractor of the {} at {} rpm: {e}",
                        seed.period,
                        source_text(seed.source),
                        sig(self.rpm(seed.omega))
                    ),
                });
                return;
            }
        };
        // A long cycle of the sweep can be a shorter orbit that converged slowly.
        let orbit = match (1..seed.period as usize)
            .filter(|d| (seed.period as usize).is_multiple_of(*d))
            .find(|&d| divisor_gap(&orbit, d) < COLLAPSE_GAP)
        {
            Some(d) => match refine(self.system, seed.omega, d as u32, orbit.point(), s) {
                Ok(o) => o,
                Err(_) => orbit,
            },
            None => orbit,
        };
        if self.on_branch(&orbit).is_some() {
            self.seeds.on_branch += 1;
            return;
        }
        match self.start_point(orbit) {
            Some(p) => {
                self.seeds.started += 1;
                self.add(p, seed.source, None, false);
                self.switch_all();
            }
            None => self.seeds.failed += 1,
        }
    }
}

fn source_text(s: Source) -> &'static str {
    match s {
        Source::Linear => "linear-regime start",
        Source::Perturbed => "perturbed-start sweep",
        Source::SweepUp => "up sweep",
        Source::SweepDown => "down sweep",
        Source::PeriodDoubling => "period doubling",
    }
}

/// A speed for messages: rpm to 0.1.
fn sig(v: f64) -> String {
    format!("{v:.1}")
}

/// The output form of a point.
fn frf_point<S: ForcedSystem>(system: &S, s: &FrfSettings, p: &Point) -> FrfPoint {
    let o = &p.orbit;
    FrfPoint {
        rpm: system.rpm(o.omega),
        mesh_frequency_ratio: o.omega,
        rms: o.map.rms,
        max: o.map.max,
        min: o.map.min,
        mean: o.map.mean,
        stability: Stability::of(o.map.monodromy, s.neutral_tolerance()),
        multipliers: multipliers(o.map.monodromy),
        poincare: o.point(),
        bifurcation: p.event,
        dynamic_factor: None,
    }
}

/// The frequency response of `system` over Ω ∈ `omega_range` (module doc), with the orbits at
/// the frequency ratios `at_omega`. Errors only for invalid settings; failures are in the
/// result.
pub fn frequency_response<S: ForcedSystem>(
    system: &S,
    settings: &FrfSettings,
    omega_range: (f64, f64),
    seeds: &[Seed],
    at_omega: &[f64],
) -> Result<Frf, DynamicsError> {
    settings.validate()?;
    let (lo, hi) = omega_range;
    let mut b = Builder {
        system,
        s: settings,
        range: omega_range,
        branches: Vec::new(),
        failures: Vec::new(),
        seeds: SeedCounts::default(),
        pending: Default::default(),
        doubled: Vec::new(),
        unswitched: Vec::new(),
    };
    if !(lo > 0.0 && lo < hi && hi.is_finite()) {
        b.failures.push(FrfFailure {
            branch: None,
            rpm: system.rpm(lo),
            message: format!(
                "the speed range {}–{} rpm holds no branch to continue: it is empty",
                sig(system.rpm(lo)),
                sig(system.rpm(hi))
            ),
        });
    } else {
        match refine(system, lo, 1, system.rest_state(), settings) {
            Ok(orbit) => match b.start_point(orbit) {
                Some(p) => {
                    b.add(p, Source::Linear, None, false);
                    b.switch_all();
                }
                None => b.failures.push(FrfFailure {
                    branch: None,
                    rpm: system.rpm(lo),
                    message: "the linear-regime orbit at the lowest speed is a branch point".into(),
                }),
            },
            Err(e) => b.failures.push(FrfFailure {
                branch: None,
                rpm: system.rpm(lo),
                message: format!(
                    "no linear-regime orbit at the lowest speed, {} rpm: {e}",
                    sig(system.rpm(lo))
                ),
            }),
        }
        for seed in seeds {
            b.seed(seed);
        }
        b.settle_unswitched();
        if b.branches.is_empty() {
            b.failures.push(FrfFailure {
                branch: None,
                rpm: system.rpm(lo),
                message: format!(
                    "no periodic orbit was found between {} and {} rpm",
                    sig(system.rpm(lo)),
                    sig(system.rpm(hi))
                ),
            });
        }
    }
    Ok(finish(b, at_omega))
}

fn finish<S: ForcedSystem>(b: Builder<'_, S>, at_omega: &[f64]) -> Frf {
    let (system, s) = (b.system, b.s);
    let trace = system.jacobian_trace();
    let mut liouville: f64 = 0.0;
    let mut bifurcations = Vec::new();
    for (bi, br) in b.branches.iter().enumerate() {
        for (i, p) in br.points.iter().enumerate() {
            let o = &p.orbit;
            let log_det = o.period as f64 * std::f64::consts::TAU / o.omega * trace;
            liouville = liouville.max(liouville_error(o.map.monodromy, log_det));
            if let Some(kind) = p.event {
                bifurcations.push(Bifurcation {
                    kind,
                    branch: bi,
                    rpm: system.rpm(o.omega),
                    mesh_frequency_ratio: o.omega,
                    rms: o.map.rms,
                    multipliers: multipliers(o.map.monodromy),
                    doubled_branch: b
                        .doubled
                        .iter()
                        .find(|(key, _)| *key == (bi, i))
                        .map(|(_, d)| *d),
                });
            }
        }
    }
    let branches: Vec<FrfBranch> = b
        .branches
        .iter()
        .map(|br| FrfBranch {
            period: br.period,
            start: br.start,
            ends: br.ends.clone(),
            points: br.points.iter().map(|p| frf_point(system, s, p)).collect(),
        })
        .collect();
    let at: Vec<AtSpeed> = at_omega
        .par_iter()
        .map(|&omega| orbits_at(system, s, &branches, omega))
        .collect();
    Frf {
        settings: *s,
        rpm_min: system.rpm(b.range.0),
        rpm_max: system.rpm(b.range.1),
        branches,
        bifurcations,
        liouville_max_rel_error: liouville,
        seeds: b.seeds,
        failures: b.failures,
        at,
    }
}

/// Every crossing of `branches` with Ω, solved at Ω (module doc).
fn orbits_at<S: ForcedSystem>(
    system: &S,
    s: &FrfSettings,
    branches: &[FrfBranch],
    omega: f64,
) -> AtSpeed {
    let mut orbits: Vec<AtOrbit> = Vec::new();
    let mut failures = Vec::new();
    for (bi, br) in branches.iter().enumerate() {
        let mut found: Vec<Orbit> = Vec::new();
        for w in br.points.windows(2) {
            let (p, q) = (&w[0], &w[1]);
            let (wp, wq) = (p.mesh_frequency_ratio, q.mesh_frequency_ratio);
            if omega < wp.min(wq) || omega > wp.max(wq) || wp == wq {
                continue;
            }
            let f = (omega - wp) / (wq - wp);
            let (a, c) = (p.poincare, q.poincare);
            let y = [a[0] + f * (c[0] - a[0]), a[1] + f * (c[1] - a[1])];
            match refine(system, omega, br.period, y, s) {
                Ok(o) => {
                    let x = o.point();
                    let seen = found.iter().any(|f| {
                        f.map.iterates[..br.period as usize]
                            .iter()
                            .any(|&it| max_dist(it, x) <= SAME_ORBIT.max(10.0 * s.newton_tol))
                    });
                    if !seen {
                        found.push(o);
                    }
                }
                Err(e) => failures.push(FrfFailure {
                    branch: Some(bi),
                    rpm: system.rpm(omega),
                    message: e.to_string(),
                }),
            }
        }
        for o in found {
            orbits.push(AtOrbit {
                branch: bi,
                period: br.period,
                rms: o.map.rms,
                max: o.map.max,
                min: o.map.min,
                mean: o.map.mean,
                stability: Stability::of(o.map.monodromy, s.neutral_tolerance()),
                multipliers: multipliers(o.map.monodromy),
                poincare: o.point(),
            });
        }
    }
    AtSpeed {
        rpm: system.rpm(omega),
        orbits,
        failures,
    }
}

impl Frf {
    /// The orbits of every computed branch at the frequency ratios `omega` of `system` (the
    /// one this response was computed for), as the `at` of [`frequency_response`].
    pub fn orbits_at<S: ForcedSystem>(&self, system: &S, omega: &[f64]) -> Vec<AtSpeed> {
        omega
            .par_iter()
            .map(|&w| orbits_at(system, &self.settings, &self.branches, w))
            .collect()
    }

    /// At each speed of `rpm`, the largest RMS among the stable orbits of the computed
    /// branches: on every stable segment that spans the speed ([`Stability::segment`]: two
    /// stable points, or a stable and a neutral one, which ends a stable stretch at its
    /// bifurcation), the RMS interpolated linearly in speed. A stretch of neutral points is no
    /// attractor and is left out: the orbits of a linear regime's period-doubled family at one
    /// speed, which span no speed of a grid but its own. `None` where no stable orbit crosses
    /// the speed.
    pub fn worst_stable(&self, rpm: &[f64]) -> Vec<Option<f64>> {
        self.worst_stable_of(rpm, |p| Some(p.rms))
    }

    /// [`Frf::worst_stable`] of the dynamic factor K_v of the points (`None` where a segment's
    /// ends have none).
    pub fn worst_stable_dynamic_factor(&self, rpm: &[f64]) -> Vec<Option<f64>> {
        self.worst_stable_of(rpm, |p| p.dynamic_factor)
    }

    /// [`Frf::worst_stable`] of `value` of the points.
    fn worst_stable_of(
        &self,
        rpm: &[f64],
        value: impl Fn(&FrfPoint) -> Option<f64>,
    ) -> Vec<Option<f64>> {
        rpm.iter()
            .map(|&r| self.worst_stable_at(r, &value).map(|(v, _)| v))
            .collect()
    }

    /// The branch whose stable orbit has the largest dynamic factor at `rpm`
    /// ([`Frf::worst_stable_dynamic_factor`] at one speed), with that value.
    pub fn worst_stable_dynamic_factor_branch(&self, rpm: f64) -> Option<(f64, &FrfBranch)> {
        self.worst_stable_at(rpm, &|p: &FrfPoint| p.dynamic_factor)
            .map(|(v, b)| (v, &self.branches[b]))
    }

    /// The largest `value` over the stable segments that span `r`, interpolated linearly in
    /// speed, and the index of its branch.
    fn worst_stable_at(
        &self,
        r: f64,
        value: &impl Fn(&FrfPoint) -> Option<f64>,
    ) -> Option<(f64, usize)> {
        let mut worst: Option<(f64, usize)> = None;
        for (i, b) in self.branches.iter().enumerate() {
            for w in b.points.windows(2) {
                let (p, q) = (&w[0], &w[1]);
                let (lo, hi) = (p.rpm.min(q.rpm), p.rpm.max(q.rpm));
                let stable = p.stability.segment(q.stability) == Stability::Stable;
                let (Some(vp), Some(vq)) = (value(p), value(q)) else {
                    continue;
                };
                if !stable || r < lo || r > hi {
                    continue;
                }
                let v = if hi > lo {
                    vp + (r - p.rpm) / (q.rpm - p.rpm) * (vq - vp)
                } else {
                    vp.max(vq)
                };
                if worst.is_none_or(|(w, _)| v > w || w.is_nan()) {
                    worst = Some((v, i));
                }
            }
        }
        worst
    }
}

/// The objective `dte_rms_worst_stable` of one load: the mean over the speeds of `sweeps[0]` of
/// the largest RMS among the stable responses, i.e. the stable orbits of `frf`
/// ([`Frf::worst_stable`]) and the attractors that the sweeps reached at that speed (those
/// that are not periodic within the FRF's periods have no branch).
pub fn worst_stable_mean(frf: &Frf, sweeps: &[&Sweep]) -> f64 {
    let rpm = &sweeps[0].rpm;
    let branch = frf.worst_stable(rpm);
    let mut total = 0.0;
    for (i, b) in branch.iter().enumerate() {
        let mut worst = b.unwrap_or(0.0);
        for sw in sweeps {
            for r in std::iter::once(&sw.response).chain(sw.down.iter()) {
                if let Some(v) = r.rms.get(i).copied().flatten() {
                    worst = worst.max(v);
                }
            }
        }
        total += worst;
    }
    total / rpm.len() as f64
}

/// The frequency response of the gear mesh over the speed range of the first of `sweeps`
/// (rpm_min to rpm_max of its settings), seeded by the periodic attractors of all of them, with
/// the orbits at the speeds `at_rpm`. Errors for an invalid model or settings, or no sweep.
pub fn gear_frf(
    mesh: &GearMesh,
    settings: &FrfSettings,
    sweeps: &[&Sweep],
    at_rpm: &[f64],
) -> Result<Frf, DynamicsError> {
    mesh.validate()?;
    let first = sweeps.first().ok_or(DynamicsError::InvalidSettings {
        field: "sweeps",
        reason: "a frequency response needs at least one sweep for its range and starts".into(),
    })?;
    let range = (
        mesh.mesh_frequency_ratio(first.settings.rpm_min),
        mesh.mesh_frequency_ratio(first.settings.rpm_max),
    );
    let seeds: Vec<Seed> = sweeps.iter().flat_map(|s| seeds_of(s)).collect();
    let at: Vec<f64> = at_rpm
        .iter()
        .map(|&r| mesh.mesh_frequency_ratio(r))
        .collect();
    let mut frf = frequency_response(mesh, settings, range, &seeds, &at)?;
    // The speeds as given, not as converted there and back.
    (frf.rpm_min, frf.rpm_max) = (first.settings.rpm_min, first.settings.rpm_max);
    for p in frf.branches.iter_mut().flat_map(|b| b.points.iter_mut()) {
        if p.mesh_frequency_ratio == range.0 {
            p.rpm = frf.rpm_min;
        } else if p.mesh_frequency_ratio == range.1 {
            p.rpm = frf.rpm_max;
        }
    }
    for (a, &r) in frf.at.iter_mut().zip(at_rpm) {
        a.rpm = r;
    }
    Ok(frf)
}
