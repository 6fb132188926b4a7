//! Tests across the stage: the integrators against exact and published solutions, the gear
//! model against independent references (the forced linear oscillator, a fixed-step RK4), the
//! representative gear case's resonances, determinism and failure handling of sweeps.

use rayon::ThreadPoolBuilder;

use super::test_models::*;
use super::*;

fn settings(rtol: f64, atol: f64) -> IntegratorSettings {
    IntegratorSettings {
        rtol,
        atol,
        max_steps: 10_000_000,
    }
}

/// Dense output sampled at the midpoint of every accepted step.
struct Midpoints(Vec<(f64, State)>);

impl StepObserver for Midpoints {
    fn accepted<D: DenseStep>(&mut self, d: &D) {
        let t = 0.5 * (d.t_old() + d.t_new());
        self.0.push((t, d.eval(t)));
    }
}

fn integrate_forced_oscillator<I: Integrator>() -> (State, f64, SolverStats) {
    let m = ForcedOscillator {
        zeta: 0.05,
        omega: 1.3,
        amplitude: 0.7,
    };
    let y0 = [1.0, -0.4];
    let mut integ = I::new(&settings(1e-10, 1e-12), 0.0, y0).unwrap();
    let mut mid = Midpoints(vec![]);
    // In pieces, as the sweeps do.
    for k in 1..=8 {
        integ.advance_to(&m, 2.5 * k as f64, &mut mid).unwrap();
    }
    assert_eq!(integ.time(), 20.0);
    let exact = m.exact(20.0, y0);
    let y = integ.state();
    let end_error = (y[0] - exact[0]).abs().max((y[1] - exact[1]).abs());
    let dense_error = mid
        .0
        .iter()
        .map(|&(t, y)| {
            let e = m.exact(t, y0);
            (y[0] - e[0]).abs().max((y[1] - e[1]).abs())
        })
        .fold(0.0, f64::max);
    ([end_error, dense_error], mid.0.len() as f64, integ.stats())
}

#[test]
fn radau5_and_dopri5_match_the_exact_forced_oscillator() {
    for (name, ([end, dense], steps, stats)) in [
        ("radau5", integrate_forced_oscillator::<Radau5>()),
        ("dopri5", integrate_forced_oscillator::<Dopri5>()),
    ] {
        assert!(end < 1e-8, "{name}: end error {end:e}");
        // The dense output is of order 3 (RADAU5) or 4 (DOPRI5) between the steps.
        assert!(dense < 1e-7, "{name}: dense error {dense:e}");
        assert_eq!(steps as u64, stats.steps);
    }
}

#[test]
fn radau5_solves_a_stiff_linear_system_where_dopri5_needs_its_stability_limit() {
    let m = StiffLinear { lambda: -1e4 };
    let y0 = [1.0, 3.0];
    let run = |radau: bool| {
        let s = settings(1e-8, 1e-10);
        let (y, stats) = if radau {
            let mut i = Radau5::new(&s, 0.0, y0).unwrap();
            i.advance_to(&m, 5.0, &mut ()).unwrap();
            (i.state(), i.stats())
        } else {
            let mut i = Dopri5::new(&s, 0.0, y0).unwrap();
            i.advance_to(&m, 5.0, &mut ()).unwrap();
            (i.state(), i.stats())
        };
        let e = m.exact(5.0, y0);
        let err = ((y[0] - e[0]) / e[0])
            .abs()
            .max(((y[1] - e[1]) / e[1]).abs());
        (err, stats.steps)
    };
    let (err_r, steps_r) = run(true);
    let (err_d, steps_d) = run(false);
    assert!(err_r < 1e-7, "radau5 relative error {err_r:e}");
    assert!(err_d < 1e-6, "dopri5 relative error {err_d:e}");
    // h·|λ| ≤ 3.3 bounds the explicit steps: ≥ 5·10⁴/3.3 ≈ 15000 steps for t = 5.
    assert!(steps_r < 300, "radau5 took {steps_r} steps");
    assert!(steps_d > 10_000, "dopri5 took {steps_d} steps");
}

#[test]
fn radau5_solves_van_der_pol_mu_1000_to_the_test_set_reference() {
    // VDPOL of the IVP test set, y(2000) from (2, 0), at rtol = atol = 1e-10.
    let mut i = Radau5::new(&settings(1e-10, 1e-10), 0.0, [2.0, 0.0]).unwrap();
    i.advance_to(&VanDerPol { mu: 1000.0 }, 2000.0, &mut ())
        .unwrap();
    let y = i.state();
    for k in 0..2 {
        let rel = ((y[k] - VDPOL_REFERENCE[k]) / VDPOL_REFERENCE[k]).abs();
        assert!(
            rel < 1e-7,
            "y{} = {} (reference {}), rel {rel:e}",
            k + 1,
            y[k],
            VDPOL_REFERENCE[k]
        );
    }
    // A stiff problem: an explicit method would need ~10⁶ steps.
    assert!(i.stats().steps < 3000, "{:?}", i.stats());
}

#[test]
fn linear_limit_amplitude_matches_the_forced_sdof_within_0_1_percent() {
    let mesh = linear_limit_mesh();
    for method in [Method::Radau5, Method::Dopri5] {
        let s = SweepSettings {
            method,
            ..SweepSettings::default()
        };
        for omega in [0.3, 0.8, 0.97, 1.0, 1.25, 2.0] {
            let rpm = omega * 60.0 / std::f64::consts::TAU;
            let r = speed_response(&mesh, rpm, [0.0, 0.0], &s).unwrap();
            let exact = ForcedOscillator {
                zeta: mesh.zeta,
                omega,
                amplitude: 0.05,
            }
            .steady_amplitude();
            let amp_rms = r.rms * 2f64.sqrt();
            let amp_peak = 0.5 * (r.max - r.min);
            for (what, amp) in [("rms·√2", amp_rms), ("(max − min)/2", amp_peak)] {
                let rel = (amp / exact - 1.0).abs();
                assert!(
                    rel < 1e-3,
                    "{method:?} Ω = {omega}: {what} = {amp}, exact {exact}, rel {rel:e}"
                );
            }
            assert!((r.mean - 11.0).abs() < 1e-6 * 11.0, "mean {}", r.mean);
            assert!(r.steady && !r.contact_loss && !r.backside_impact);
        }
    }
}

/// Fixed-step classical Runge–Kutta on the mesh model: x̄ at each of `periods` period ends.
fn rk4_period_ends(
    m: &MeshAtSpeed,
    y0: State,
    periods: usize,
    steps_per_period: usize,
) -> Vec<State> {
    let h = m.period() / steps_per_period as f64;
    let f = |t: f64, y: State| m.rhs(&m.freeze(t), y);
    let mut y = y0;
    let mut out = vec![];
    let mut min_x = f64::INFINITY;
    for i in 0..periods * steps_per_period {
        let t = i as f64 * h;
        y = rk4_step(f, t, y, h);
        min_x = min_x.min(y[0]);
        if (i + 1) % steps_per_period == 0 {
            out.push(y);
        }
    }
    out
}

#[test]
fn time_varying_stiffness_with_backlash_agrees_with_fixed_step_rk4_to_1e_6() {
    let mesh = representative_mesh();
    let m = mesh.at_ratio(0.9);
    let y0 = [0.0, 0.0];
    let periods = 3;
    // h ≈ 2·10⁻⁵, about one step per 1/(λb·|x̄'|) across the transitions; halving it changes
    // the result by less than 1e-9, so the reference is good to far better than 1e-6.
    let reference = rk4_period_ends(&m, y0, periods, 350_000);
    let coarse = rk4_period_ends(&m, y0, periods, 175_000);
    for (a, b) in reference.iter().zip(&coarse) {
        assert!(max_norm(*a, *b) < 1e-9, "RK4 not converged: {a:?} {b:?}");
    }
    // RADAU5 works to rtol' = 0.1·rtol^{2/3} internally, and at a contact transition (a step
    // across the kink of F₁) its local error reaches that bound: a velocity error of ~3e-8 at
    // rtol = 1e-10, which the free flight and the next impact amplify to 3e-6 after two periods.
    // At rtol = 1e-11 the deviation stays below 3e-8 (DOPRI5: 5e-10).
    for method in ["radau5", "dopri5"] {
        let s = settings(1e-11, 1e-13);
        let mut ends = vec![];
        let mut min_x = f64::INFINITY;
        let mut max_x = f64::NEG_INFINITY;
        let mut observe = Midpoints(vec![]);
        if method == "radau5" {
            let mut i = Radau5::new(&s, 0.0, y0).unwrap();
            for _ in 0..periods {
                i.advance_to(&m, m.period(), &mut observe).unwrap();
                i.set_time(0.0);
                ends.push(i.state());
            }
        } else {
            let mut i = Dopri5::new(&s, 0.0, y0).unwrap();
            for _ in 0..periods {
                i.advance_to(&m, m.period(), &mut observe).unwrap();
                i.set_time(0.0);
                ends.push(i.state());
            }
        }
        for (_, y) in &observe.0 {
            min_x = min_x.min(y[0]);
            max_x = max_x.max(y[0]);
        }
        // The run crosses the contact transition x̄ = 1 (free flight, impacts).
        assert!(min_x < 0.9 && max_x > 1.1, "{min_x} {max_x}");
        for (k, (a, b)) in ends.iter().zip(&reference).enumerate() {
            let e = (a[0] - b[0]).abs();
            assert!(
                e < 1e-6,
                "{method}, period {}: x̄ = {} vs RK4 {}, {e:e}",
                k + 1,
                a[0],
                b[0]
            );
        }
    }
}

fn max_norm(a: State, b: State) -> f64 {
    (a[0] - b[0]).abs().max((a[1] - b[1]).abs())
}

#[test]
fn radau5_steps_through_the_contact_transition_at_any_steepness() {
    // The slope of F₁ stays within about [−0.2, 1.2] whatever λb is, so the step count over
    // the same impacts hardly changes from λb = 1.6·10⁴ to 1.6·10⁶ (no step collapse).
    let steps = |lambda_b: f64| {
        let mesh = GearMesh {
            lambda_b,
            ..representative_mesh()
        };
        let m = mesh.at_ratio(0.9);
        let mut i = Radau5::new(&settings(1e-8, 1e-10), 0.0, [0.0, 0.0]).unwrap();
        for _ in 0..10 {
            i.advance_to(&m, m.period(), &mut ()).unwrap();
            i.set_time(0.0);
        }
        i.stats().steps
    };
    let (a, b) = (steps(1.6e4), steps(1.6e6));
    assert!(
        a < 3000 && b < 2 * a,
        "steps {a} at λb = 1.6e4, {b} at 1.6e6"
    );
}

/// The gear case of the resonance test: Table 2 data with the harmonics `k_bar`. For the
/// paper's case A at 470 N m, pass the contact stage's k̄_j, φ_j (and its k₀ through
/// `representative_parameters`) instead of [`REPRESENTATIVE_K_BAR`].
fn resonance_case(k_bar: &[Harmonic]) -> GearMesh {
    GearMesh::new(&representative_parameters(k_bar)).unwrap()
}

fn rpm_at(mesh: &GearMesh, omega: f64) -> f64 {
    omega * 60.0 * mesh.omega_n / (std::f64::consts::TAU * mesh.pinion_teeth as f64)
}

#[test]
fn representative_case_has_the_primary_resonance_jump_and_the_superharmonic() {
    let mesh = resonance_case(&REPRESENTATIVE_K_BAR);
    let s = SweepSettings {
        rpm_min: rpm_at(&mesh, 0.40),
        rpm_max: rpm_at(&mesh, 1.10),
        speeds: 36,
        initial: Initial::Continuation,
        ..SweepSettings::default()
    };
    let sw = sweep(&mesh, &s).unwrap();
    let down = sw.down.as_ref().unwrap();
    assert!(sw.response.failures.is_empty() && down.failures.is_empty());
    let om = &sw.mesh_frequency_ratio;
    let up: Vec<f64> = sw.response.rms.iter().map(|r| r.unwrap()).collect();
    let dn: Vec<f64> = down.rms.iter().map(|r| r.unwrap()).collect();
    let near = |w: f64| {
        (0..om.len())
            .min_by(|&a, &b| (om[a] - w).abs().total_cmp(&(om[b] - w).abs()))
            .unwrap()
    };
    // Primary resonance: sweeping up, the low branch ends in a jump onto the resonant branch
    // (the largest rise between neighbouring speeds above Ω = 0.7), where contact is lost.
    let jump = (near(0.7)..om.len() - 1)
        .max_by(|&a, &b| (up[a + 1] / up[a]).total_cmp(&(up[b + 1] / up[b])))
        .unwrap();
    eprintln!(
        "up-sweep jump between Ω = {:.3} and {:.3}: RMS {:.4} → {:.4}",
        om[jump],
        om[jump + 1],
        up[jump],
        up[jump + 1]
    );
    assert!(
        (0.85..=1.0).contains(&om[jump + 1]),
        "jump at Ω = {}",
        om[jump + 1]
    );
    assert!(up[jump + 1] > 1.5 * up[jump]);
    assert!(sw.response.contact_loss[jump + 1] && !sw.response.contact_loss[jump]);
    // Above the jump the resonant branch decays with speed (the softening backbone).
    assert!(up[jump + 1] > up[om.len() - 1]);
    // Hysteresis: sweeping down, the response stays on the resonant branch below the jump.
    let i = near(0.75);
    eprintln!(
        "at Ω = {:.3}: RMS up {:.4}, down {:.4}",
        om[i], up[i], dn[i]
    );
    assert!(dn[i] > 2.0 * up[i] && down.contact_loss[i] && !sw.response.contact_loss[i]);
    // Superharmonic resonance near Ω = 1/2 on the up sweep (2Ω = 1: k̄₂ and the second
    // harmonic of the response), with contact loss at its peak.
    let (lo, hi) = (near(0.42), near(0.56));
    let peak = (lo..=hi).max_by(|&a, &b| up[a].total_cmp(&up[b])).unwrap();
    eprintln!(
        "superharmonic peak at Ω = {:.3}: RMS {:.4}",
        om[peak], up[peak]
    );
    assert!(
        (0.45..=0.53).contains(&om[peak]),
        "superharmonic at Ω = {}",
        om[peak]
    );
    assert!(up[peak] > 2.0 * up[near(0.6)] && up[peak] > 2.0 * up[near(0.40)]);
    assert!(sw.response.contact_loss[peak]);
}

#[test]
fn sweeps_are_identical_for_1_and_2_threads() {
    let mesh = representative_mesh();
    let run = |threads: usize, initial: Initial| {
        let s = SweepSettings {
            rpm_min: 500.0,
            rpm_max: 8000.0,
            speeds: 10,
            initial,
            ..SweepSettings::default()
        };
        let pool = ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let sw = pool.install(|| sweep(&mesh, &s)).unwrap();
        serde_json::to_string(&sw).unwrap()
    };
    for initial in [PERTURBED_START, Initial::Continuation] {
        assert_eq!(run(1, initial), run(2, initial), "{initial:?}");
    }
}

#[test]
fn a_failed_speed_is_reported_and_the_sweep_goes_on() {
    let mesh = representative_mesh();
    let s = SweepSettings {
        speeds: 5,
        ..SweepSettings::default()
    };
    // A step budget between the cheapest and the dearest speed makes some speeds fail.
    let work: Vec<u64> = sweep(&mesh, &s)
        .unwrap()
        .response
        .stats
        .iter()
        .map(|st| st.steps + st.rejected)
        .collect();
    let budget = (work.iter().min().unwrap() + work.iter().max().unwrap()) / 2;
    let sw = sweep(
        &mesh,
        &SweepSettings {
            max_steps: budget,
            ..s
        },
    )
    .unwrap();
    let b = &sw.response;
    assert!(
        !b.failures.is_empty() && b.failures.len() < 5,
        "{:?}",
        b.failures
    );
    for f in &b.failures {
        assert!(b.rms[f.index].is_none() && !b.steady[f.index]);
        assert_eq!(f.rpm, sw.rpm[f.index]);
        assert!(
            f.message.contains(&format!("more than {budget} steps")),
            "{}",
            f.message
        );
        assert!(f.message.contains("rpm"), "{}", f.message);
    }
    for i in 0..5 {
        assert_eq!(b.rms[i].is_some(), !b.failures.iter().any(|f| f.index == i));
    }
    assert!(matches!(
        sw.mean_rms(),
        Err(DynamicsError::SweepIncomplete { failed, speeds: 5, .. }) if failed == b.failures.len()
    ));
}

#[test]
fn radau5_and_dopri5_sweeps_agree() {
    let mesh = representative_mesh();
    // From the static deflection, so that both stay on the small-amplitude branch (from the
    // default perturbed start, which of the coexisting attractors a trajectory reaches near
    // 18700 rpm depends on the integrator's rounding).
    let base = SweepSettings {
        rpm_min: 17000.0,
        rpm_max: 19500.0,
        speeds: 4,
        initial: Initial::Perturbed {
            x_bar: mesh.static_deflection(),
            v_bar: 0.0,
        },
        ..SweepSettings::default()
    };
    let low = SweepSettings {
        rpm_min: 500.0,
        rpm_max: 2000.0,
        ..base
    };
    for s in [base, low] {
        let r = sweep(&mesh, &s).unwrap();
        let d = sweep(
            &mesh,
            &SweepSettings {
                method: Method::Dopri5,
                ..s
            },
        )
        .unwrap();
        for i in 0..s.speeds {
            let (a, b) = (r.response.rms[i].unwrap(), d.response.rms[i].unwrap());
            assert!(((a - b) / a).abs() < 2e-4, "{} rpm: {a} vs {b}", r.rpm[i]);
            assert!(r.response.steady[i] && d.response.steady[i]);
        }
    }
}

#[test]
fn sweep_json_has_the_keys_of_the_issue_and_the_mean_rms_averages_the_speeds() {
    let mesh = representative_mesh();
    let s = SweepSettings {
        rpm_min: 18000.0,
        rpm_max: 19000.0,
        speeds: 3,
        ..SweepSettings::default()
    };
    let sw = sweep(&mesh, &s).unwrap();
    let v = serde_json::to_value(&sw).unwrap();
    for key in [
        "rpm",
        "mesh_frequency_ratio",
        "rms",
        "max",
        "min",
        "mean",
        "steady",
        "contact_loss",
        "backside_impact",
        "periodicity",
        "stats",
        "failures",
        "settings",
    ] {
        assert!(v.get(key).is_some(), "{key}");
    }
    for key in [
        "zeta",
        "lambda_b",
        "t_bar",
        "backside_phase_rad",
        "k_bar",
        "omega_n_rad_s",
        "backlash_m",
    ] {
        assert!(v["model"].get(key).is_some(), "model.{key}");
    }
    assert!(v.get("down").is_none());
    assert_eq!(v["rpm"].as_array().unwrap().len(), 3);
    assert_eq!(v["rpm"][0], 18000.0);
    let w = v["mesh_frequency_ratio"][2].as_f64().unwrap();
    assert!((w - mesh.mesh_frequency_ratio(19000.0)).abs() < 1e-15);
    for k in ["steps", "rejected", "newton_iterations"] {
        assert!(v["stats"][0][k].as_u64().unwrap() > 0, "{k}");
    }
    let back: SweepSettings = serde_json::from_value(v["settings"].clone()).unwrap();
    assert_eq!(back, s);
    let cont = SweepSettings {
        initial: Initial::Continuation,
        ..s
    };
    let text = serde_json::to_string(&cont).unwrap();
    assert!(
        text.contains(r#""initial":{"kind":"continuation"}"#),
        "{text}"
    );
    assert_eq!(serde_json::from_str::<SweepSettings>(&text).unwrap(), cont);
    let mean: f64 = sw.response.rms.iter().map(|r| r.unwrap()).sum::<f64>() / 3.0;
    assert_eq!(sw.mean_rms().unwrap(), mean);
    assert_eq!(speed_averaged_rms(&mesh, &s).unwrap(), mean);
}

#[test]
fn invalid_settings_name_the_field() {
    let mesh = representative_mesh();
    for (field, s) in [
        (
            "rpm_max",
            SweepSettings {
                rpm_max: 100.0,
                ..SweepSettings::default()
            },
        ),
        (
            "speeds",
            SweepSettings {
                speeds: 0,
                ..SweepSettings::default()
            },
        ),
        (
            "rtol",
            SweepSettings {
                rtol: 0.0,
                ..SweepSettings::default()
            },
        ),
    ] {
        match sweep(&mesh, &s) {
            Err(DynamicsError::InvalidSettings { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{field}: {other:?}"),
        }
    }
    let bad = GearMesh { zeta: -0.1, ..mesh };
    assert!(matches!(
        sweep(&bad, &SweepSettings::default()),
        Err(DynamicsError::InvalidModel { field: "zeta", .. })
    ));
}
