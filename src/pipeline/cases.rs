//! Running the cases: for every selected case, in the study's execution order,
//! 1. its modifications: none, fixed, another case's, or optimized (the case's optimizer, plus
//!    the `compare` optimizers on the same objective, budget and seed);
//! 2. every objective of the study on those modifications (one scale for all cases);
//! 3. at each of its loads the STE and, if asked, the speed sweep;
//! 4. if asked, the Monte-Carlo of manufacturing errors at its first load, against the study's
//!    unmodified case at the same load.
//!
//! A failure of a whole stage (the FE model, an optimizer without one successful evaluation, a
//! contact analysis of a final design) stops the run with the case named; a failure at one
//! speed or one sample is recorded in the results and the run goes on.

use std::collections::BTreeMap;

use crate::error::{Error, Result};
use crate::fe::ComplianceCache;
use crate::gear::{PairSummary, Relief};
use crate::optimize::{Bounds, FnObjective, minimize_observed};
use crate::report::Progress;
use crate::seeds::name_word;
use crate::study::{Case, CaseProfile, ROOT_MAGNITUDES, Study};
use crate::tolerance::MonteCarlo;

use super::engine::Engine;
use super::results::{CaseResult, LoadResult, Modifications, Optimization, ReferenceSte, Results};

/// One finished case.
pub struct CaseRun {
    pub name: String,
    pub relief: [Relief; 2],
    pub result: CaseResult,
}

/// Everything a run computed; [`RunData::results_with`] is what goes into `results.json`.
pub struct RunData {
    pub study: String,
    pub title: String,
    pub seed: u64,
    pub cases: Vec<CaseRun>,
}

impl RunData {
    /// The `results.json` view.
    pub fn results_with(&self, geometry: PairSummary) -> Results {
        Results {
            study: self.study.clone(),
            title: self.title.clone(),
            seed: self.seed,
            geometry,
            cases: self
                .cases
                .iter()
                .map(|c| (c.name.clone(), c.result.clone()))
                .collect(),
        }
    }

    /// The finished case named `name`.
    pub fn case(&self, name: &str) -> Option<&CaseRun> {
        self.cases.iter().find(|c| c.name == name)
    }
}

fn stage_error(stage: &'static str, e: impl std::fmt::Display) -> Error {
    Error::Stage {
        stage,
        message: e.to_string(),
    }
}

/// Runs the `selected` cases of `study`, in its execution order.
pub fn run(
    study: &Study,
    selected: &[String],
    cache: &ComplianceCache,
    progress: &Progress,
) -> Result<RunData> {
    let fe = progress.stage("finite elements", 2);
    let compliance = cache
        .pair(&study.pair, &study.ste.fe)
        .map_err(|e| stage_error("finite elements", e))?;
    let reference_compliance = study
        .ste
        .reference
        .map(|settings| cache.pair(&study.pair, &settings))
        .transpose()
        .map_err(|e| stage_error("finite elements", format!("reference compliance: {e}")))?;
    fe.inc(2);
    fe.finish();
    let engine = Engine::new(study, &compliance).map_err(|e| stage_error("contact", e))?;
    let reference = reference_compliance
        .as_ref()
        .map(|c| Engine::new(study, c))
        .transpose()
        .map_err(|e| stage_error("contact", e))?;
    let mut done: Vec<CaseRun> = Vec::new();
    for case in study.cases.iter().filter(|c| selected.contains(&c.name)) {
        let engines = (&engine, reference.as_ref());
        let run = run_case(engines, case, name_word(&case.name), &done, progress)?;
        done.push(run);
    }
    Ok(RunData {
        study: study.name.clone(),
        title: study.title.clone(),
        seed: study.seed,
        cases: done,
    })
}

fn run_case(
    (engine, reference): (&Engine, Option<&Engine>),
    case: &Case,
    stream: u64,
    done: &[CaseRun],
    progress: &Progress,
) -> Result<CaseRun> {
    let study = engine.study;
    let mut optimization = None;
    let mut comparison = Vec::new();
    let relief = match &case.profile {
        CaseProfile::Unmodified => study.relief_box.unmodified(),
        CaseProfile::Fixed(r) => *r,
        CaseProfile::FromCase(other) => {
            done.iter()
                .find(|c| &c.name == other)
                .expect("execution order puts the source case first")
                .relief
        }
        CaseProfile::Optimize {
            objective,
            optimizer,
            compare,
            tip_only,
        } => {
            let run =
                |name: &str| optimize(engine, case, stream, objective, name, *tip_only, progress);
            let main = run(optimizer)?;
            for other in compare {
                comparison.push(run(other)?.1);
            }
            optimization = Some(main.1);
            main.0
        }
    };
    let objectives = evaluate_objectives(engine, case, &relief, progress)?;
    let loads = analyse_loads(engine, reference, case, &relief, progress)?;
    let monte_carlo = if case.monte_carlo {
        Some(monte_carlo(
            engine, case, stream, &relief, &loads[0], done, progress,
        )?)
    } else {
        None
    };
    Ok(CaseRun {
        name: case.name.clone(),
        relief,
        result: CaseResult {
            title: case.title.clone(),
            modifications: (&relief).into(),
            objectives,
            optimization,
            comparison,
            loads,
            monte_carlo,
        },
    })
}

/// Optimizes the relief parameters of `case` (all 8, or the 6 without the root magnitudes when
/// `tip_only`) for `objective` with the optimizer named `optimizer`; returns the best design.
fn optimize(
    engine: &Engine,
    case: &Case,
    stream: u64,
    objective: &str,
    optimizer: &str,
    tip_only: bool,
    progress: &Progress,
) -> Result<([Relief; 2], Optimization)> {
    let study = engine.study;
    let objective = &study.objectives[objective];
    let method = &study.optimizers[optimizer];
    let all = study.relief_box.bounds();
    let free: Vec<usize> = (0..8)
        .filter(|i| !(tip_only && ROOT_MAGNITUDES.contains(i)))
        .collect();
    // Fixed parameters sit at their lower bound (0 for a magnitude).
    let design = |x: &[f64]| -> [f64; 8] {
        let mut p = all.map(|b| b.lo);
        for (&i, &v) in free.iter().zip(x) {
            p[i] = v;
        }
        p
    };
    let bounds = Bounds::new(
        free.iter().map(|&i| all[i].lo).collect(),
        free.iter().map(|&i| all[i].hi).collect(),
    )
    .map_err(|e| stage_error("optimize", e))?;
    let f = FnObjective {
        dim: free.len(),
        f: |x: &[f64]| engine.objective(objective, &study.relief_box.relief(&design(x))),
    };
    let budget = match method {
        crate::optimize::Method::Ga(g) => (g.n_iter + 1) as u64,
        crate::optimize::Method::Cmaes(c) => c.max_evaluations as u64,
    };
    let stage = progress.stage(format!("optimize {} ({optimizer})", case.name), budget);
    let mut seen = 0;
    let result = minimize_observed(
        &f,
        &bounds,
        method,
        study.seed,
        stream,
        &mut |g| match method {
            crate::optimize::Method::Ga(_) => stage.inc(1),
            crate::optimize::Method::Cmaes(_) => {
                let now = g.evaluations.min(budget as usize);
                stage.inc(now.saturating_sub(seen) as u64);
                seen = now;
            }
        },
    )
    .map_err(|e| stage_error("optimize", format!("case {}: {e}", case.name)))?;
    stage.finish();
    let relief = study.relief_box.relief(&design(&result.best_parameters));
    let out = Optimization {
        optimizer: optimizer.to_string(),
        method: serde_json::to_value(result.method)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default(),
        objective: objective.name.clone(),
        evaluations: result.evaluations,
        requests: result.requests,
        best_objective: result.best_objective,
        best_parameters: Modifications::from(&relief),
        history: result.history,
        failures: result.failures.len(),
    };
    Ok((relief, out))
}

/// Every objective of the study on `relief`.
fn evaluate_objectives(
    engine: &Engine,
    case: &Case,
    relief: &[Relief; 2],
    progress: &Progress,
) -> Result<BTreeMap<String, f64>> {
    let study = engine.study;
    let stage = progress.stage(
        format!("objectives {}", case.name),
        study.objectives.len() as u64,
    );
    let mut out = BTreeMap::new();
    for (name, objective) in &study.objectives {
        let value = engine.objective(objective, relief).map_err(|e| {
            stage_error(
                "objectives",
                format!("case {}, objective {name}: {e}", case.name),
            )
        })?;
        out.insert(name.clone(), value);
        stage.inc(1);
    }
    stage.finish();
    Ok(out)
}

/// STE and sweep at each load of the case.
fn analyse_loads(
    engine: &Engine,
    reference: Option<&Engine>,
    case: &Case,
    relief: &[Relief; 2],
    progress: &Progress,
) -> Result<Vec<LoadResult>> {
    let study = engine.study;
    let stage = progress.stage(
        format!("STE and sweeps {}", case.name),
        case.loads.len() as u64,
    );
    let mut out = Vec::new();
    for &i in &case.loads {
        let load = &study.loads[i];
        let ste = engine.ste(relief, load.torque).map_err(|e| {
            stage_error(
                "contact",
                format!("case {}, load {}: {e}", case.name, load.name),
            )
        })?;
        let sweep = if case.sweep {
            Some(engine.sweep(&ste, &study.dynamics.sweep).map_err(|e| {
                stage_error(
                    "dynamics",
                    format!("case {}, load {}: {e}", case.name, load.name),
                )
            })?)
        } else {
            None
        };
        let continuation = if case.continuation {
            let settings = crate::dynamics::SweepSettings {
                initial: crate::dynamics::Initial::Continuation,
                ..study.dynamics.sweep
            };
            Some(engine.sweep(&ste, &settings).map_err(|e| {
                stage_error(
                    "dynamics",
                    format!("case {}, load {} (continuation): {e}", case.name, load.name),
                )
            })?)
        } else {
            None
        };
        let reference_ste = reference
            .map(|r| {
                r.ste(relief, load.torque).map(|ste| ReferenceSte {
                    compliance: study.ste.reference.map(|s| s.model).unwrap_or_default(),
                    ste,
                })
            })
            .transpose()
            .map_err(|e| {
                stage_error(
                    "contact",
                    format!(
                        "case {}, load {} (reference compliance): {e}",
                        case.name, load.name
                    ),
                )
            })?;
        out.push(LoadResult {
            name: load.name.clone(),
            torque_nm: load.torque,
            ste,
            reference_ste,
            sweep,
            continuation,
            frf: None,
        });
        stage.inc(1);
    }
    stage.finish();
    if case.frf {
        frequency_responses(engine, case, &mut out, progress)?;
    }
    Ok(out)
}

/// The frequency response at each load of `case`, the loads in parallel (collected in order),
/// seeded by the load's sweeps. A numerical failure stays inside the response (its
/// `failures`); only invalid settings stop the run.
fn frequency_responses(
    engine: &Engine,
    case: &Case,
    loads: &mut [LoadResult],
    progress: &Progress,
) -> Result<()> {
    use rayon::prelude::*;
    let study = engine.study;
    let stage = progress.stage(
        format!("frequency response {}", case.name),
        loads.len() as u64,
    );
    let frfs: Vec<std::result::Result<_, String>> = loads
        .par_iter()
        .map(|l| {
            let given: Vec<&crate::dynamics::Sweep> =
                l.sweep.iter().chain(l.continuation.iter()).collect();
            let r = engine.frf(
                &l.ste,
                &study.dynamics.frf,
                &study.dynamics.sweep,
                &given,
                &[],
            );
            stage.inc(1);
            r
        })
        .collect();
    stage.finish();
    for (l, f) in loads.iter_mut().zip(frfs) {
        l.frf = Some(f.map_err(|e| {
            stage_error(
                "dynamics",
                format!(
                    "case {}, load {} (frequency response): {e}",
                    case.name, l.name
                ),
            )
        })?);
    }
    Ok(())
}

/// The Monte-Carlo of `relief` at `load`, against the unmodified case's sweep at that load.
fn monte_carlo(
    engine: &Engine,
    case: &Case,
    stream: u64,
    relief: &[Relief; 2],
    load: &LoadResult,
    done: &[CaseRun],
    progress: &Progress,
) -> Result<crate::tolerance::MonteCarloResult> {
    let study = engine.study;
    let tolerance = study
        .tolerance
        .expect("validation requires tolerances for a Monte-Carlo case");
    let reference = done
        .iter()
        .filter(|c| {
            study
                .case(&c.name)
                .is_some_and(|s| s.profile == CaseProfile::Unmodified)
        })
        .find_map(|c| {
            c.result
                .loads
                .iter()
                .find(|l| l.name == load.name)
                .and_then(|l| l.sweep.as_ref())
                .filter(|s| s.settings == study.dynamics.sweep)
                .map(|s| s.response.rms.clone())
        });
    let mc = MonteCarlo {
        pair: &study.pair,
        evaluator: &engine.evaluator,
        relief: *relief,
        torque: load.torque_nm,
        nominal: &load.ste,
        tolerance,
        sweep: study.dynamics.sweep,
        damping_ratio: study.dynamics.damping_ratio,
        smoothing: study.dynamics.lambda,
        own_stiffness: tolerance.own_stiffness,
        seed: study.seed,
        case_word: stream,
    };
    let stage = progress.stage(
        format!("Monte-Carlo {}", case.name),
        tolerance.samples as u64,
    );
    let result = mc.run(&load.name, reference.as_deref(), &|| stage.inc(1));
    stage.finish();
    Ok(result)
}
