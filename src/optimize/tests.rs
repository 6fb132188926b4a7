//! Properties of the optimizers as a whole: convergence on the zoo at stated budgets,
//! determinism across thread counts, memoization, failure handling, settings validation and
//! the results.json shape.

use std::sync::atomic::{AtomicUsize, Ordering};

use super::evaluator::Evaluator;
use super::zoo::{Ellipsoid, Rastrigin, Rosenbrock, ShiftedSphere, Sphere};
use super::*;

fn ga(n_iter: usize) -> Method {
    Method::Ga(GaSettings {
        n_iter,
        ..GaSettings::DEFAULT
    })
}

fn cmaes(max_evaluations: usize) -> Method {
    Method::Cmaes(CmaesSettings {
        max_evaluations,
        ..CmaesSettings::DEFAULT
    })
}

fn de(max_evaluations: usize) -> Method {
    Method::De(DeSettings {
        max_evaluations,
        ..DeSettings::DEFAULT
    })
}

/// Distinct evaluations when the best value first reached `target`.
fn evaluations_to(result: &OptimizationResult, target: f64) -> Option<usize> {
    result
        .history
        .iter()
        .find(|g| g.best.is_some_and(|b| b <= target))
        .map(|g| g.evaluations)
}

/// Half the grid spacing of a 10-bit gene on [−5.12, 5.12]: the grid has no point at 0
/// (2^10 − 1 intervals is odd), its nearest ones are ±h.
const H: f64 = 10.24 / 1023.0 / 2.0;

fn rastrigin_1d(x: f64) -> f64 {
    x * x + 10.0 - 10.0 * (2.0 * std::f64::consts::PI * x).cos()
}

#[test]
fn ga_with_the_papers_settings_brings_the_sphere_close_to_its_optimum() {
    // 3050 requests; a random point of the box has E f = 8 · 5.12²/3 ≈ 70.
    let bounds = Bounds::uniform(8, -5.12, 5.12).unwrap();
    for seed in 0..3 {
        let r = minimize(&Sphere { dim: 8 }, &bounds, &ga(60), seed, 0).unwrap();
        assert_eq!(r.requests, 50 * 61);
        assert!(r.best_objective < 1.0, "seed {seed}: {}", r.best_objective);
    }
}

#[test]
fn ga_finds_the_best_grid_point_of_the_sphere_in_600_generations() {
    // The grid optimum is every coordinate at ±h: f = 8 h² = 2.004e-4.
    let bounds = Bounds::uniform(8, -5.12, 5.12).unwrap();
    for seed in 0..3 {
        let r = minimize(&Sphere { dim: 8 }, &bounds, &ga(600), seed, 0).unwrap();
        assert!(
            (r.best_objective - 8.0 * H * H).abs() < 1e-15,
            "seed {seed}: {}",
            r.best_objective
        );
        assert!(
            r.best_parameters
                .iter()
                .all(|x| (x.abs() - H).abs() < 1e-12)
        );
    }
}

#[test]
fn ga_finds_the_global_basin_of_rastrigin_in_2000_generations() {
    // At the paper's 60 generations it ends between 6 and 15 (local minima ≈ Σ k_i²); with
    // 2000 it reaches the best grid point, every coordinate at ±h: 8 f_1(h) = 0.0397.
    let bounds = Bounds::uniform(8, -5.12, 5.12).unwrap();
    for seed in 0..2 {
        let r = minimize(&Rastrigin { dim: 8 }, &bounds, &ga(2000), seed, 0).unwrap();
        assert!(
            (r.best_objective - 8.0 * rastrigin_1d(H)).abs() < 1e-12,
            "seed {seed}: {}",
            r.best_objective
        );
    }
}

#[test]
fn ga_reduces_the_rotated_ellipsoid_by_three_orders_in_600_generations() {
    // A coordinate-wise string code meets a rotated, 1e4-conditioned valley: the GA gets to
    // 8–61 (5 seeds) at 600 generations from about 1e5 in the initial population.
    let f = Ellipsoid::new(8, 1e4);
    let bounds = Bounds::uniform(8, -5.0, 5.0).unwrap();
    for seed in 0..2 {
        let r = minimize(&f, &bounds, &ga(600), seed, 0).unwrap();
        let initial = r.history[0].mean.unwrap();
        assert!(initial > 1e4, "{initial}");
        assert!(
            r.best_objective < 100.0,
            "seed {seed}: {}",
            r.best_objective
        );
    }
}

#[test]
fn cmaes_solves_the_sphere_to_1e_minus_8_within_2500_evaluations() {
    let bounds = Bounds::uniform(8, -5.12, 5.12).unwrap();
    for seed in 0..4 {
        let r = minimize(&Sphere { dim: 8 }, &bounds, &cmaes(3050), seed, 0).unwrap();
        let at = evaluations_to(&r, 1e-8).expect("reached 1e-8");
        assert!(at <= 2500, "seed {seed}: 1e-8 after {at}");
        assert!(r.best_objective < 1e-12);
        assert!(r.evaluations <= 3050);
    }
}

#[test]
fn cmaes_solves_the_shifted_rotated_ellipsoid_to_1e_minus_8_within_4000_evaluations() {
    let f = Ellipsoid::new(8, 1e4);
    let bounds = Bounds::uniform(8, -5.0, 5.0).unwrap();
    for seed in 0..4 {
        let r = minimize(&f, &bounds, &cmaes(5000), seed, 0).unwrap();
        let at = evaluations_to(&r, 1e-8).expect("reached 1e-8");
        assert!(at <= 4000, "seed {seed}: 1e-8 after {at}");
        let distance = r
            .best_parameters
            .iter()
            .zip(f.optimum())
            .map(|(x, s)| (x - s).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(distance < 1e-4, "seed {seed}: {distance}");
    }
}

#[test]
fn cmaes_with_ipop_restarts_finds_rastrigins_global_optimum() {
    // 5 seeds reached 1e-8 after 23k–70k evaluations (population 320–640); a single run of
    // λ = 10 ends in a local minimum (8–30 at 3050 evaluations).
    let bounds = Bounds::uniform(8, -5.12, 5.12).unwrap();
    for seed in 0..2 {
        let r = minimize(&Rastrigin { dim: 8 }, &bounds, &cmaes(100_000), seed, 0).unwrap();
        assert!(r.best_objective < 1e-8, "seed {seed}: {}", r.best_objective);
        assert!(r.runs.len() > 3, "restarts with growing populations");
        assert!(
            r.runs
                .windows(2)
                .all(|w| w[1].population == 2 * w[0].population)
        );
        assert_eq!(r.runs.last().unwrap().stop, StopReason::Budget);
    }
}

#[test]
fn cmaes_reaches_an_optimum_on_the_bound() {
    // f = Σ (x_i − 2)² on [−1, 1]⁸: the minimum 8 is at the corner x = 1.
    let f = FnObjective {
        dim: 8,
        f: |x: &[f64]| Ok(x.iter().map(|v| (v - 2.0).powi(2)).sum()),
    };
    let bounds = Bounds::uniform(8, -1.0, 1.0).unwrap();
    let r = minimize(&f, &bounds, &cmaes(3050), 0, 0).unwrap();
    assert!(r.best_objective - 8.0 < 1e-10, "{}", r.best_objective);
    assert!(
        r.best_parameters
            .iter()
            .all(|&x| x <= 1.0 && x > 1.0 - 1e-10)
    );
}

#[test]
fn de_solves_the_shifted_sphere_to_1e_minus_6_within_2500_evaluations() {
    // Default settings (current-to-best/1, NP = 20): 1e-6 after 1580–1900 evaluations over
    // seeds 0–7, every coordinate of the shift at a non-grid, off-centre point.
    let f = ShiftedSphere::new(8);
    let bounds = Bounds::uniform(8, -5.0, 5.0).unwrap();
    for seed in 0..4 {
        let r = minimize(&f, &bounds, &de(3050), seed, 0).unwrap();
        let at = evaluations_to(&r, 1e-6).expect("reached 1e-6");
        assert!(at <= 2500, "seed {seed}: 1e-6 after {at}");
        let distance = r
            .best_parameters
            .iter()
            .zip(f.optimum())
            .map(|(x, s)| (x - s).abs())
            .fold(0.0, f64::max);
        assert!(distance < 1e-3, "seed {seed}: {distance}");
        assert_eq!(r.runs.len(), 1);
    }
}

#[test]
fn de_solves_rosenbrock_in_a_box_to_1e_minus_6_within_30000_evaluations() {
    // The classic DE/rand/1/bin with NP = 40 reached 1e-6 after 24 000–27 700 evaluations on
    // each of seeds 0–11. (Current-to-best/1, the default, gets there in 3000–12 000 but
    // settles in one of 12 seeds in Rosenbrock's second minimum near (−1, 1, …, 1), f ≈ 3.99.)
    let bounds = Bounds::uniform(8, -5.0, 10.0).unwrap();
    let method = Method::De(DeSettings {
        max_evaluations: 30_000,
        population: 40,
        strategy: de::Strategy::Rand1,
        ..DeSettings::DEFAULT
    });
    for seed in 0..4 {
        let r = minimize(&Rosenbrock { dim: 8 }, &bounds, &method, seed, 0).unwrap();
        let at = evaluations_to(&r, 1e-6).expect("reached 1e-6");
        assert!(at <= 30_000, "seed {seed}: 1e-6 after {at}");
        assert!(
            r.best_parameters.iter().all(|x| (x - 1.0).abs() < 1e-2),
            "seed {seed}: {:?}",
            r.best_parameters
        );
    }
}

#[test]
fn de_approaches_an_optimum_on_the_bound() {
    // f = Σ (x_i − 2)² on [−1, 1]⁸: the minimum 8 is at the corner x = 1; bounce-back trials
    // land between the base and the bound, so they close in on it geometrically.
    let f = FnObjective {
        dim: 8,
        f: |x: &[f64]| Ok(x.iter().map(|v| (v - 2.0).powi(2)).sum()),
    };
    let bounds = Bounds::uniform(8, -1.0, 1.0).unwrap();
    let r = minimize(&f, &bounds, &de(3050), 0, 0).unwrap();
    assert!(r.best_objective - 8.0 < 1e-6, "{}", r.best_objective);
    assert!(
        r.best_parameters
            .iter()
            .all(|&x| x <= 1.0 && x > 1.0 - 1e-6)
    );
}

/// Rastrigin that fails left of x_0 = −4 and returns NaN above x_1 = 4.5.
struct Flaky;

impl Objective for Flaky {
    fn dim(&self) -> usize {
        8
    }
    fn evaluate(&self, x: &[f64]) -> Result<f64, String> {
        if x[0] < -4.0 {
            return Err(format!("contact solve failed at x0 = {}", x[0]));
        }
        if x[1] > 4.5 {
            return Ok(f64::NAN);
        }
        Rastrigin { dim: 8 }.evaluate(x)
    }
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn results_are_bit_identical_for_1_and_2_threads() {
    let bounds = Bounds::uniform(8, -5.12, 5.12).unwrap();
    for method in [ga(20), cmaes(2000), de(2000)] {
        let run = || minimize(&Flaky, &bounds, &method, 42, 3).unwrap();
        let one = in_pool(1, run);
        let two = in_pool(2, run);
        assert!(!one.failures.is_empty(), "the test covers failures");
        assert_eq!(
            serde_json::to_string(&one).unwrap(),
            serde_json::to_string(&two).unwrap()
        );
        assert_eq!(one, two);
    }
}

#[test]
fn seed_and_case_select_the_streams() {
    let bounds = Bounds::uniform(8, -5.12, 5.12).unwrap();
    let f = Rastrigin { dim: 8 };
    for method in [ga(5), cmaes(200), de(200)] {
        let r = |seed, case| minimize(&f, &bounds, &method, seed, case).unwrap();
        assert_eq!(r(1, 0), r(1, 0));
        assert_ne!(r(1, 0).best_parameters, r(2, 0).best_parameters);
        assert_ne!(r(1, 0).best_parameters, r(1, 1).best_parameters);
    }
}

/// Sphere that counts its calls.
struct Counting(AtomicUsize);

impl Objective for Counting {
    fn dim(&self) -> usize {
        8
    }
    fn evaluate(&self, x: &[f64]) -> Result<f64, String> {
        self.0.fetch_add(1, Ordering::Relaxed);
        Sphere { dim: 8 }.evaluate(x)
    }
}

#[test]
fn repeated_points_are_not_re_evaluated() {
    let f = Counting(AtomicUsize::new(0));
    let mut e = Evaluator::new(&f);
    let (a, b, c) = (vec![0.5; 8], vec![1.0; 8], vec![2.0; 8]);
    let values: Vec<f64> = e
        .evaluate(&[a.clone(), b.clone(), a.clone()])
        .iter()
        .map(|s| s.objective)
        .collect();
    assert_eq!(values, vec![2.0, 8.0, 2.0]);
    assert_eq!(
        f.0.load(Ordering::Relaxed),
        2,
        "a repeat within a batch is free"
    );
    e.evaluate(&[b, c, a]);
    assert_eq!(f.0.load(Ordering::Relaxed), 3, "so is one across batches");
    assert_eq!(e.requests(), 6);
    assert_eq!(e.history()[1].evaluations, 3);

    // The GA meets its elite again every generation, and duplicate strings besides.
    let f = Counting(AtomicUsize::new(0));
    let bounds = Bounds::uniform(8, -5.12, 5.12).unwrap();
    let r = minimize(&f, &bounds, &ga(60), 0, 0).unwrap();
    assert_eq!(r.evaluations, f.0.load(Ordering::Relaxed));
    assert_eq!(r.requests, 3050);
    assert!(r.evaluations <= 3050 - 60, "{} distinct", r.evaluations);
    assert_eq!(r.history.last().unwrap().evaluations, r.evaluations);
}

#[test]
fn failed_and_non_finite_evaluations_count_as_worst_and_are_recorded() {
    let bounds = Bounds::uniform(8, -5.12, 5.12).unwrap();
    for method in [ga(30), cmaes(1500)] {
        let r = minimize(&Flaky, &bounds, &method, 7, 0).unwrap();
        assert!(
            r.failures
                .iter()
                .any(|f| f.message.contains("contact solve failed"))
        );
        assert!(r.failures.iter().any(|f| f.message.contains("NaN")));
        assert!(r.best_objective.is_finite());
        assert!(r.best_parameters[0] >= -4.0 && r.best_parameters[1] <= 4.5);
        assert!(r.history.iter().all(|g| g.mean.is_some_and(f64::is_finite)));
        for failure in &r.failures {
            assert!(failure.parameters[0] < -4.0 || failure.parameters[1] > 4.5);
        }
    }
    let never = FnObjective {
        dim: 2,
        f: |_: &[f64]| Err("no".to_string()),
    };
    let bounds = Bounds::uniform(2, 0.0, 1.0).unwrap();
    let e = minimize(&never, &bounds, &ga(2), 0, 0).unwrap_err();
    assert!(
        matches!(e, OptimizeError::AllEvaluationsFailed { ref message, .. } if message == "no")
    );
}

#[test]
fn bad_settings_are_rejected_naming_the_field() {
    let field_of = |method: Method| match method.validate(8) {
        Err(OptimizeError::Setting { field, .. }) => field,
        other => panic!("expected a setting error, got {other:?}"),
    };
    let g = GaSettings::DEFAULT;
    let cases = [
        (
            GaSettings {
                n_pop: 1,
                ..g.clone()
            },
            "n_pop",
        ),
        (
            GaSettings {
                n_iter: 0,
                ..g.clone()
            },
            "n_iter",
        ),
        (
            GaSettings {
                p_c: 1.01,
                ..g.clone()
            },
            "p_c",
        ),
        (
            GaSettings {
                p_m: -0.1,
                ..g.clone()
            },
            "p_m",
        ),
        (
            GaSettings {
                p_m: f64::NAN,
                ..g.clone()
            },
            "p_m",
        ),
        (
            GaSettings {
                c_mult: 1.0,
                ..g.clone()
            },
            "c_mult",
        ),
        (
            GaSettings {
                bits: 0,
                ..g.clone()
            },
            "bits",
        ),
        (
            GaSettings {
                bits: 31,
                ..g.clone()
            },
            "bits",
        ),
        (
            GaSettings {
                elitism: 50,
                ..g.clone()
            },
            "elitism",
        ),
    ];
    for (settings, field) in cases {
        assert_eq!(field_of(Method::Ga(settings)), field);
    }
    let c = CmaesSettings::DEFAULT;
    let cases = [
        (
            CmaesSettings {
                max_evaluations: 0,
                ..c.clone()
            },
            "max_evaluations",
        ),
        (
            CmaesSettings {
                max_evaluations: 9,
                ..c.clone()
            },
            "max_evaluations",
        ),
        (
            CmaesSettings {
                lambda: Some(1),
                ..c.clone()
            },
            "lambda",
        ),
        (
            CmaesSettings {
                sigma0: 0.0,
                ..c.clone()
            },
            "sigma0",
        ),
        (
            CmaesSettings {
                ipop_factor: 0.5,
                ..c.clone()
            },
            "ipop_factor",
        ),
        (
            CmaesSettings {
                tol_fun: -1.0,
                ..c.clone()
            },
            "tol_fun",
        ),
    ];
    for (settings, field) in cases {
        assert_eq!(field_of(Method::Cmaes(settings)), field);
    }
    let d = DeSettings::DEFAULT;
    let cases = [
        (
            DeSettings {
                population: 3,
                ..d.clone()
            },
            "population",
        ),
        (
            DeSettings {
                max_evaluations: 19,
                ..d.clone()
            },
            "max_evaluations",
        ),
        (
            DeSettings {
                f_min: 0.0,
                ..d.clone()
            },
            "f_min",
        ),
        (
            DeSettings {
                f_max: 0.4,
                ..d.clone()
            },
            "f_max",
        ),
        (
            DeSettings {
                f_max: 2.5,
                ..d.clone()
            },
            "f_max",
        ),
        (
            DeSettings {
                cr: 1.5,
                ..d.clone()
            },
            "cr",
        ),
        (
            DeSettings {
                tol_fun: f64::NAN,
                ..d.clone()
            },
            "tol_fun",
        ),
    ];
    for (settings, field) in cases {
        assert_eq!(field_of(Method::De(settings)), field);
    }
    assert!(Method::Ga(g).validate(8).is_ok());
    assert!(Method::Cmaes(c).validate(8).is_ok());
    assert!(Method::De(d).validate(8).is_ok());
    let message = Method::Ga(GaSettings {
        n_pop: 1,
        ..GaSettings::DEFAULT
    })
    .validate(8)
    .unwrap_err()
    .to_string();
    assert!(
        message.contains("n_pop") && message.contains('1'),
        "{message}"
    );

    // Settings are validated by `minimize` too, and the box must match the objective.
    let bounds = Bounds::uniform(8, -1.0, 1.0).unwrap();
    let bad = Method::Ga(GaSettings {
        p_c: 2.0,
        ..GaSettings::DEFAULT
    });
    assert!(minimize(&Sphere { dim: 8 }, &bounds, &bad, 0, 0).is_err());
    assert_eq!(
        minimize(&Sphere { dim: 3 }, &bounds, &ga(5), 0, 0),
        Err(OptimizeError::DimensionMismatch {
            objective: 3,
            bounds: 8
        })
    );
}

#[test]
fn result_serializes_with_the_results_json_keys() {
    let bounds = Bounds::uniform(2, -1.0, 1.0).unwrap();
    let r = minimize(&Sphere { dim: 2 }, &bounds, &ga(3), 0, 0).unwrap();
    let json = serde_json::to_value(&r).unwrap();
    assert_eq!(json["method"], "ga");
    assert_eq!(json["evaluations"], r.evaluations);
    assert_eq!(json["best_objective"], r.best_objective);
    assert_eq!(json["best_parameters"].as_array().unwrap().len(), 2);
    let history = json["history"].as_array().unwrap();
    assert_eq!(history.len(), 4, "generation 0 and 3 more");
    let mut keys: Vec<&str> = history[3]
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    keys.sort();
    assert_eq!(keys, ["best", "evaluations", "generation", "mean"]);
    assert_eq!(history[3]["generation"], 3);
    let back: OptimizationResult = serde_json::from_value(json).unwrap();
    assert_eq!(back, r);
}

#[test]
fn methods_deserialize_with_defaults_and_reject_unknown_fields() {
    let m: Method = serde_yaml::from_str("method: ga\nn_pop: 40\nselection: roulette\n").unwrap();
    let expected = GaSettings {
        n_pop: 40,
        selection: ga::Selection::Roulette,
        ..GaSettings::DEFAULT
    };
    assert_eq!(m, Method::Ga(expected));
    let m: Method = serde_yaml::from_str("{method: cmaes, max_evaluations: 500}").unwrap();
    assert_eq!(m, cmaes(500));
    assert!(serde_yaml::from_str::<Method>("{method: ga, n_pops: 40}").is_err());
    assert!(serde_yaml::from_str::<Method>("{method: pso}").is_err());
    let m: Method =
        serde_yaml::from_str("{method: de, population: 30, strategy: rand1, cr: 0.5}").unwrap();
    let expected = DeSettings {
        population: 30,
        strategy: de::Strategy::Rand1,
        cr: 0.5,
        ..DeSettings::DEFAULT
    };
    assert_eq!(m, Method::De(expected));
    let json = serde_json::to_value(cmaes(500)).unwrap();
    assert_eq!(json["method"], "cmaes");
    assert_eq!(json["max_evaluations"], 500);
}

#[test]
fn the_observer_sees_every_generation_in_order() {
    let bounds = Bounds::uniform(8, -1.0, 1.0).unwrap();
    let mut seen = Vec::new();
    let r = minimize_observed(&Sphere { dim: 8 }, &bounds, &ga(7), 0, 0, &mut |g| {
        seen.push(g.clone())
    })
    .unwrap();
    assert_eq!(seen, r.history);
    assert!(seen.iter().enumerate().all(|(i, g)| g.generation == i));
    // Best so far never increases.
    assert!(seen.windows(2).all(|w| w[1].best <= w[0].best));
}

#[test]
fn on_the_papers_budget_cmaes_beats_the_ga_by_orders_of_magnitude() {
    // The report's comparison on the zoo: 3050 requests each, same seed.
    let f = Ellipsoid::new(8, 1e4);
    let bounds = Bounds::uniform(8, -5.0, 5.0).unwrap();
    let by_ga = minimize(&f, &bounds, &ga(60), 5, 0).unwrap();
    let by_cmaes = minimize(&f, &bounds, &cmaes(3050), 5, 0).unwrap();
    assert_eq!(by_ga.requests, 3050);
    assert!(by_cmaes.requests <= 3050);
    assert!(
        by_cmaes.best_objective < 1e-6 * by_ga.best_objective,
        "CMA-ES {} vs GA {}",
        by_cmaes.best_objective,
        by_ga.best_objective
    );
}

#[test]
fn budgets_scale_every_method_and_the_ga_keeps_its_population() {
    assert_eq!(ga(60).budget(), 3050);
    assert_eq!(ga(60).with_budget(305), ga(5));
    assert_eq!(ga(60).with_budget(305).budget(), 300);
    assert_eq!(ga(60).with_budget(10), ga(1), "at least one generation");
    assert_eq!(cmaes(3050).with_budget(305), cmaes(305));
    assert_eq!(de(3050).with_budget(305), de(305));
    assert_eq!(de(3050).name(), MethodName::De);
}

#[test]
fn benchmark_targets_ecdfs_and_tests_follow_from_the_runs() {
    let f = Ellipsoid::new(8, 1e3);
    let bounds = Bounds::uniform(8, -5.0, 5.0).unwrap();
    let (g, c, d) = (ga(20), cmaes(1050), de(1050));
    let contestants = [
        benchmark::Contestant {
            name: "ga",
            method: &g,
        },
        benchmark::Contestant {
            name: "cmaes",
            method: &c,
        },
        benchmark::Contestant {
            name: "de",
            method: &d,
        },
    ];
    let seeds: Vec<u64> = (0..6).collect();
    let run =
        || benchmark::compare(&f, &bounds, &contestants, &[1050, 105], &seeds, 7, &|| {}).unwrap();
    let one = in_pool(1, run);
    assert_eq!(one, in_pool(2, run), "same for any thread count");
    assert_eq!(one.runs.len(), 6);
    // Each run is the plain optimization of that method, budget and seed.
    let r = minimize(&f, &bounds, &d.with_budget(105), 3, 7).unwrap();
    let runs = one.runs_of("de", 105).unwrap();
    assert_eq!(runs.finals[3], r.best_objective);
    assert_eq!(runs.evaluations[3], r.evaluations);
    // Targets: the GA's median at the first budget, and 1 % / 5 % above the best of all runs.
    let ga_runs = one.runs_of("ga", 1050).unwrap();
    let mut finals = ga_runs.finals.clone();
    finals.sort_by(f64::total_cmp);
    assert_eq!(one.targets[0].value, (finals[2] + finals[3]) / 2.0);
    assert_eq!(ga_runs.quartiles[1], one.targets[0].value);
    let best = one
        .runs
        .iter()
        .flat_map(|r| r.finals.iter().copied())
        .fold(f64::INFINITY, f64::min);
    assert_eq!(one.targets[1].value, best * 1.01);
    // Half the GA runs end at or below their own median: they hit the first target.
    assert!(ga_runs.success(0) >= 0.5);
    for r in &one.runs {
        for t in 0..3 {
            let ecdf = r.ecdf(t);
            assert!(ecdf.windows(2).all(|w| w[0].0 <= w[1].0 && w[0].1 < w[1].1));
            assert_eq!(ecdf.last().map_or(0.0, |p| p.1), r.success(t));
            // A run hits a target exactly when it ends at or below it.
            for (k, hit) in r.hits[t].iter().enumerate() {
                assert_eq!(hit.is_some(), r.finals[k] <= one.targets[t].value);
                assert!(hit.is_none_or(|e| e <= r.evaluations[k]));
            }
        }
    }
    // Three pairs at each budget; CMA-ES beats the GA on the ellipsoid in every seed: the
    // smallest exact p of 6 against 6, 2/924.
    assert_eq!(one.tests.len(), 6);
    let t = &one.tests[0];
    assert_eq!(
        (t.a.as_str(), t.b.as_str(), t.budget),
        ("ga", "cmaes", 1050)
    );
    assert_eq!(t.test.u, 36.0);
    assert!((t.test.p - 2.0 / 924.0).abs() < 1e-15);
}

/// The sphere Σ x_i² on [−1, 1]⁴ under `x_0 + x_1 ≥ sum` (as `g = sum − x_0 − x_1 ≤ 0`). For
/// `sum = 1` the optimum is x_0 = x_1 = 1/2 with f = 1/2 on the constraint; for `sum > 2` no
/// point is feasible and the least violation, `sum − 2`, is at x_0 = x_1 = 1.
fn constrained_sphere(sum: f64) -> impl Objective {
    ConstrainedObjective {
        dim: 4,
        f: move |x: &[f64]| {
            let f = x.iter().map(|v| v * v).sum::<f64>();
            Ok((f, vec![sum - x[0] - x[1]]))
        },
    }
}

#[test]
fn every_method_finds_the_constrained_optimum_on_its_active_constraint() {
    let bounds = Bounds::uniform(4, -1.0, 1.0).unwrap();
    let f = constrained_sphere(1.0);
    // Without the constraint each method reaches f < 1e-3 (see the sphere tests above).
    for (method, tolerance) in [(ga(60), 0.05), (cmaes(3000), 1e-3), (de(3000), 1e-3)] {
        let r = minimize(&f, &bounds, &method, 7, 0).unwrap();
        let name = method.name().label();
        assert_eq!(r.best_constraints.len(), 1, "{name}");
        let g = r.best_constraints[0];
        assert!(g <= 0.0, "{name}: the best point is infeasible, g = {g}");
        assert!(g > -0.05, "{name}: the constraint is not active, g = {g}");
        assert!(
            (r.best_objective - 0.5).abs() < tolerance,
            "{name}: f = {} against 0.5",
            r.best_objective
        );
        let last = r.history.last().unwrap();
        assert_eq!(last.best, Some(r.best_objective), "{name}");
        assert_eq!(last.best_violation, None, "{name}");
    }
}

#[test]
fn constrained_results_are_bit_identical_for_1_and_2_threads() {
    let bounds = Bounds::uniform(4, -1.0, 1.0).unwrap();
    for sum in [1.0, 3.0] {
        let f = constrained_sphere(sum);
        for method in [ga(10), cmaes(500), de(500)] {
            let run = || minimize(&f, &bounds, &method, 11, 2).unwrap();
            let (one, two) = (in_pool(1, run), in_pool(2, run));
            assert_eq!(
                serde_json::to_string(&one).unwrap(),
                serde_json::to_string(&two).unwrap()
            );
        }
    }
}

#[test]
fn an_infeasible_first_generation_names_its_least_violating_point_and_the_run_goes_on() {
    let bounds = Bounds::uniform(4, -1.0, 1.0).unwrap();
    let f = constrained_sphere(3.0);
    for method in [ga(30), cmaes(1000), de(1000)] {
        let name = method.name().label();
        let r = minimize(&f, &bounds, &method, 5, 0).unwrap();
        let first = r
            .first_generation_infeasible
            .as_ref()
            .unwrap_or_else(|| panic!("{name}: no warning"));
        let v = 3.0 - first.parameters[0] - first.parameters[1];
        assert!(
            first.violation.is_finite() && first.violation > 1.0,
            "{name}"
        );
        assert!((first.violation - v).abs() < 1e-12, "{name}");
        assert!(first.objective.is_finite(), "{name}");
        // The least violation is 1, at x_0 = x_1 = 1: the run moves towards it.
        let g = r.best_constraints[0];
        assert!(
            g.is_finite() && g >= 1.0 && g < first.violation,
            "{name}: g = {g}"
        );
        assert!(r.best_objective.is_finite(), "{name}");
        assert!(
            r.history.iter().all(|h| h.best_violation.is_some()),
            "{name}"
        );
    }
    // Feasible from the start: no warning.
    let r = minimize(&constrained_sphere(-3.0), &bounds, &ga(2), 5, 0).unwrap();
    assert_eq!(r.first_generation_infeasible, None);
}
