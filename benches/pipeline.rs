//! Benchmarks of the stages as the pipeline calls them on the paper's study (default mesh):
//! one GA generation of case D (50 designs × 3 loads × 15 positions), one design of case E's
//! objective (3 loads × a 50-speed sweep), one 200-speed sweep of case A, one Monte-Carlo sample
//! of case F; the frequency response of case A at the nominal load on one core (given its
//! sweeps, and with them) and one design of case E_worst's objective. Run:
//! `cargo bench --bench pipeline` (the frequency responses alone: `cargo bench --bench pipeline
//! -- frf`).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rayon::prelude::*;
use spurlab::fe::ComplianceCache;
use spurlab::run::Engine;
use spurlab::study::{CaseProfile, Study, ToleranceSettings};
use spurlab::tolerance::MonteCarlo;

fn study() -> Study {
    spurlab::study::load(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/paper.yaml").as_ref())
        .unwrap()
}

fn fixed(study: &Study, case: &str) -> [spurlab::gear::Relief; 2] {
    match &study.case(case).unwrap().profile {
        CaseProfile::Fixed(r) => *r,
        _ => unreachable!(),
    }
}

fn bench(c: &mut Criterion) {
    let study = study();
    let compliance = ComplianceCache::new(None)
        .pair(&study.pair, &study.ste.fe)
        .unwrap();
    let engine = Engine::new(&study, &compliance).unwrap();
    let bounds = study.relief_box.bounds();
    // 50 designs spread over the box, as a GA generation would hold.
    let designs: Vec<[f64; 8]> = (0..50)
        .map(|i| {
            let mut p = [0.0; 8];
            for (k, b) in bounds.iter().enumerate() {
                let t = ((i * 7 + k * 13) % 50) as f64 / 49.0;
                p[k] = b.lo + t * (b.hi - b.lo);
            }
            p
        })
        .collect();
    let mut g = c.benchmark_group("pipeline");
    g.sample_size(10);
    let d = &study.objectives["ste_h7_loads"];
    g.bench_function("ga_generation_case_d_50_designs", |b| {
        b.iter(|| {
            let v: Vec<f64> = designs
                .par_iter()
                .map(|p| engine.objective(d, &study.relief_box.relief(p)).unwrap())
                .collect();
            black_box(v)
        })
    });
    let e = &study.objectives["dte_rms_loads"];
    let paper_e = fixed(&study, "E_paper");
    g.bench_function("objective_case_e_one_design", |b| {
        b.iter(|| black_box(engine.objective(e, &paper_e).unwrap()))
    });
    let a = study.relief_box.unmodified();
    let torque = study.loads[0].torque;
    let ste_a = engine.ste(&a, torque).unwrap();
    g.bench_function("sweep_case_a_nominal_200_speeds", |b| {
        b.iter(|| black_box(engine.sweep(&ste_a, &study.dynamics.sweep).unwrap()))
    });
    let paper_d = fixed(&study, "D_paper");
    let ste_d = engine.ste(&paper_d, torque).unwrap();
    let tolerance = ToleranceSettings {
        samples: 1,
        ..study.tolerance.unwrap()
    };
    let perturbed = |[p, g]: &[spurlab::contact::FlankProfile; 2],
                     _: &spurlab::tolerance::DrawnTilt| {
        engine
            .evaluator
            .evaluate([p, g], torque)
            .map_err(|e| e.to_string())
    };
    let mc = MonteCarlo {
        pair: &study.pair,
        ste: &perturbed,
        relief: paper_d,
        nominal: &ste_d,
        tolerance,
        sweep: study.dynamics.sweep,
        damping_ratio: study.dynamics.damping_ratio,
        smoothing: study.dynamics.lambda,
        seed: study.seed,
        case_word: spurlab::seeds::name_word("F"),
        measures: None,
    };
    g.bench_function("monte_carlo_one_sample", |b| {
        b.iter(|| black_box(mc.run("nominal", None, &|| ())))
    });
    g.finish();
    frf(c, &study, &engine);
}

/// The frequency response of case A at 470 N m over 500–25 000 rpm with every branch the
/// procedure finds, on one core: from the study's perturbed-start and up/down sweeps (as
/// `spurlab run` has them), and including those sweeps (as `spurlab frf` runs them); one design
/// of case E_worst's objective (3 loads, 2 cores).
fn frf(c: &mut Criterion, study: &Study, engine: &Engine) {
    use spurlab::dynamics::continuation::gear_frf;
    use spurlab::dynamics::{Initial, SweepSettings};
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let a = study.relief_box.unmodified();
    let ste = engine.ste(&a, study.loads[0].torque).unwrap();
    let mesh = engine.mesh(&ste, Vec::new()).unwrap();
    let s = study.dynamics.sweep;
    let cont = SweepSettings {
        initial: Initial::Continuation,
        ..s
    };
    let (perturbed, continuation) = (
        engine.sweep(&ste, &s).unwrap(),
        engine.sweep(&ste, &cont).unwrap(),
    );
    let mut g = c.benchmark_group("frf");
    g.sample_size(10);
    g.bench_function("case_a_nominal_from_its_sweeps_1_core", |b| {
        b.iter(|| {
            one.install(|| {
                black_box(
                    gear_frf(
                        &mesh,
                        &study.dynamics.frf,
                        &[&perturbed, &continuation],
                        &[],
                    )
                    .unwrap(),
                )
            })
        })
    });
    g.bench_function("case_a_nominal_with_its_sweeps_1_core", |b| {
        b.iter(|| {
            one.install(|| black_box(engine.frf(&ste, &study.dynamics.frf, &s, &[], &[]).unwrap()))
        })
    });
    let worst = &study.objectives["dte_worst_loads"];
    let paper_e = fixed(study, "E_paper");
    g.bench_function("objective_case_e_worst_one_design", |b| {
        b.iter(|| black_box(engine.objective(worst, &paper_e).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
