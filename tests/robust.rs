//! Robust objectives (the q-quantile over tolerance samples of the k-chart) against the K
//! separate evaluations they stand for, and their determinism. The expectations are computed
//! here from the draws, so they hold whatever the contact model gives.

use spurlab::contact::FlankProfile;
use spurlab::fe::ComplianceCache;
use spurlab::gear::Relief;
use spurlab::optimize::{Bounds, FnObjective, GaSettings, Method, minimize};
use spurlab::run::Engine;
use spurlab::study::{CaseProfile, Objective, Quantile, Study};
use spurlab::tolerance::{KChart, perturbed_mesh, robust};

fn quick() -> Study {
    spurlab::study::load(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/paper-quick.yaml").as_ref())
        .unwrap()
}

fn fixed(study: &Study, case: &str) -> [Relief; 2] {
    match &study.case(case).unwrap().profile {
        CaseProfile::Fixed(r) => *r,
        _ => unreachable!(),
    }
}

/// The type-7 quantile, written out: sort, interpolate between neighbours.
fn quantile_by_hand(mut v: Vec<f64>, q: f64) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let h = (v.len() - 1) as f64 * q;
    let i = h.floor() as usize;
    let j = (i + 1).min(v.len() - 1);
    v[i] + (h - i as f64) * (v[j] - v[i])
}

/// Sample k's perturbed profiles of objective `name`, built from the k-chart and the draw.
fn sample_profiles(study: &Study, name: &str, relief: &[Relief; 2], k: usize) -> [FlankProfile; 2] {
    let tolerance = study.tolerance.unwrap();
    let chart = KChart::new(&study.pair, relief, &tolerance);
    let [dp, dg] = chart.deviations(&robust::draw(study.seed, name, tolerance.profile_points, k));
    [
        FlankProfile {
            relief: relief[0],
            deviation: Some(dp),
        },
        FlankProfile {
            relief: relief[1],
            deviation: Some(dg),
        },
    ]
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn the_static_quantile_is_the_quantile_of_k_separate_evaluations_bit_for_bit() {
    let mut study = quick();
    let compliance = ComplianceCache::new(None)
        .pair(&study.pair, &study.ste.fe)
        .unwrap();
    // K = 16 at q = 0.9 interpolates between order statistics 13 and 14 (h = 13.5).
    let name = "ste_h7_loads_p90";
    study.objectives.get_mut(name).unwrap().quantile = Some(Quantile {
        q: 0.9,
        samples: 16,
    });
    let engine = Engine::new(&study, &compliance).unwrap();
    let robust = &study.objectives[name];
    let base = Objective {
        quantile: None,
        ..robust.clone()
    };
    for case in ["D_paper", "E_paper"] {
        let relief = fixed(&study, case);
        let value = engine.objective(robust, &relief).unwrap();
        // K separate evaluations, one after another on this thread.
        let separate: Vec<f64> = (0..16)
            .map(|k| {
                let [p, g] = sample_profiles(&study, name, &relief, k);
                engine.static_value(&base, [&p, &g]).unwrap()
            })
            .collect();
        assert_eq!(
            value.to_bits(),
            quantile_by_hand(separate.clone(), 0.9).to_bits(),
            "{case}"
        );
        // The same samples through the full STE result (its own DFT of each load's STE).
        let full: Vec<f64> = (0..16)
            .map(|k| {
                let [p, g] = sample_profiles(&study, name, &relief, k);
                base.loads
                    .iter()
                    .map(|&i| {
                        let ste = engine
                            .evaluator
                            .evaluate([&p, &g], study.loads[i].torque)
                            .unwrap();
                        ste.ste_harmonics[..7]
                            .iter()
                            .map(|h| h.amplitude_um)
                            .sum::<f64>()
                            / 7.0
                    })
                    .sum::<f64>()
                    / 3.0
            })
            .collect();
        for (a, b) in separate.iter().zip(&full) {
            assert!((a - b).abs() < 1e-9 * b, "{case}: {a} against {b}");
        }
        // The errors matter: the quantile lies above the design without errors, and the
        // samples differ from one another.
        let nominal = engine.objective(&base, &relief).unwrap();
        assert!(
            value > nominal,
            "{case}: P90 {value} against nominal {nominal}"
        );
        assert!(separate.windows(2).all(|w| w[0] != w[1]));
    }
}

#[test]
fn the_dynamic_quantile_is_the_quantile_of_its_separate_monte_carlo_samples() {
    let mut study = quick();
    let compliance = ComplianceCache::new(None)
        .pair(&study.pair, &study.ste.fe)
        .unwrap();
    let mut objective = study.objectives["dte_rms_loads"].clone();
    objective.name = "dte_rms_loads_p75".into();
    objective.loads = vec![0];
    objective.sweep.speeds = 6;
    objective.quantile = Some(Quantile {
        q: 0.75,
        samples: 3,
    });
    study
        .objectives
        .insert(objective.name.clone(), objective.clone());
    let engine = Engine::new(&study, &compliance).unwrap();
    let relief = fixed(&study, "D_paper");
    let value = engine.objective(&objective, &relief).unwrap();
    let torque = study.loads[0].torque;
    let nominal = engine.ste(&relief, torque).unwrap();
    let separate: Vec<f64> = (0..3)
        .map(|k| {
            let [p, g] = sample_profiles(&study, &objective.name, &relief, k);
            let perturbed = engine.evaluator.evaluate([&p, &g], torque).unwrap();
            let (params, _) = perturbed_mesh(
                &study.pair,
                &nominal,
                &perturbed,
                &study.tolerance.unwrap(),
                (study.dynamics.damping_ratio, study.dynamics.lambda),
            );
            let mesh = spurlab::dynamics::GearMesh::new(&params).unwrap();
            spurlab::dynamics::sweep(&mesh, &objective.sweep)
                .unwrap()
                .mean_rms()
                .unwrap()
        })
        .collect();
    assert_eq!(value.to_bits(), quantile_by_hand(separate, 0.75).to_bits());
}

#[test]
fn draws_do_not_depend_on_the_thread_count_or_the_order_of_designs() {
    let study = quick();
    let compliance = ComplianceCache::new(None)
        .pair(&study.pair, &study.ste.fe)
        .unwrap();
    let engine = Engine::new(&study, &compliance).unwrap();
    let robust = &study.objectives["ste_h7_loads_p90"];
    let designs = [
        fixed(&study, "D_paper"),
        fixed(&study, "E_paper"),
        study.relief_box.unmodified(),
    ];
    let forward: Vec<u64> = in_pool(1, || {
        designs
            .iter()
            .map(|r| engine.objective(robust, r).unwrap().to_bits())
            .collect()
    });
    let backward: Vec<u64> = in_pool(2, || {
        let mut v: Vec<u64> = designs
            .iter()
            .rev()
            .map(|r| engine.objective(robust, r).unwrap().to_bits())
            .collect();
        v.reverse();
        v
    });
    assert_eq!(forward, backward);
    // A whole optimization on the robust objective: the same result for 1 and 2 threads.
    let bounds = study.relief_box.bounds();
    let bounds = Bounds::new(
        bounds.iter().map(|b| b.lo).collect(),
        bounds.iter().map(|b| b.hi).collect(),
    )
    .unwrap();
    let f = FnObjective {
        dim: 8,
        f: |x: &[f64]| {
            let p: [f64; 8] = x.try_into().unwrap();
            engine.objective(robust, &study.relief_box.relief(&p))
        },
    };
    let ga = Method::Ga(GaSettings {
        n_pop: 10,
        n_iter: 2,
        ..GaSettings::DEFAULT
    });
    let run = || minimize(&f, &bounds, &ga, study.seed, 7).unwrap();
    assert_eq!(in_pool(1, run), in_pool(2, run));
}

/// With tolerances of f_Hβ and f_ma each sample is tilted across the face: the static quantile
/// is the quantile of the K slice-model solves at the drawn tilts, done here one by one, and
/// the tilts load one end of the face (K_Hβ > 1).
#[test]
fn drawn_tilts_reach_the_slice_model_of_every_sample() {
    use spurlab::contact::FaceAlignment;
    let mut study = quick();
    let compliance = ComplianceCache::new(None)
        .pair(&study.pair, &study.ste.fe)
        .unwrap();
    let name = "ste_h7_loads_p90";
    let tolerance = study.tolerance.as_mut().unwrap();
    tolerance.f_hb = 15e-6;
    tolerance.f_ma = 15e-6;
    let tolerance = *tolerance;
    let engine = Engine::new(&study, &compliance).unwrap();
    let robust = &study.objectives[name];
    let samples = robust.quantile.unwrap().samples;
    let base = Objective {
        quantile: None,
        ..robust.clone()
    };
    let relief = fixed(&study, "D_paper");
    let value = engine.objective(robust, &relief).unwrap();
    let chart = KChart::new(&study.pair, &relief, &tolerance);
    let mut largest_k_h_beta: f64 = 0.0;
    let separate: Vec<f64> = (0..samples)
        .map(|k| {
            let tilt = chart.tilt(&robust::draw(study.seed, name, tolerance.profile_points, k));
            assert!(tilt.misalignment != 0.0 && tilt.slope_deviation[0] != 0.0);
            let [p, g] = sample_profiles(&study, name, &relief, k);
            base.loads
                .iter()
                .map(|&i| {
                    let load = &study.loads[i];
                    let (leads, misalignment) = tilt.apply(&study.leads, load.misalignment);
                    let face = engine
                        .face
                        .evaluate(
                            [&p, &g],
                            &FaceAlignment {
                                leads,
                                misalignment,
                            },
                            load.torque,
                        )
                        .unwrap();
                    largest_k_h_beta = largest_k_h_beta.max(face.k_h_beta_max);
                    face.ste.ste_harmonics[..7]
                        .iter()
                        .map(|h| h.amplitude_um)
                        .sum::<f64>()
                        / 7.0
                })
                .sum::<f64>()
                / base.loads.len() as f64
        })
        .collect();
    let by_hand = quantile_by_hand(separate, 0.9);
    assert!(
        (value - by_hand).abs() < 1e-9 * by_hand,
        "{value} against {by_hand}"
    );
    assert!(largest_k_h_beta > 1.1, "K_Hβ {largest_k_h_beta}");
    // Without the tilt tolerances the same draws give the plane model's quantile.
    let mut plain = study.clone();
    let t = plain.tolerance.as_mut().unwrap();
    t.f_hb = 0.0;
    t.f_ma = 0.0;
    let flat = Engine::new(&plain, &compliance)
        .unwrap()
        .objective(&plain.objectives[name], &relief)
        .unwrap();
    assert!(flat != value, "the tilts changed nothing: {flat}");
}
