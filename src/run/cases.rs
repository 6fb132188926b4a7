//! Running the cases: for every selected case, in the study's execution order,
//! 1. its modifications: none, fixed, another case's, or optimized (the case's optimizer, plus
//!    the `compare` optimizers on the same objective, budget and seed);
//! 2. every objective of the study on those modifications (one scale for all cases);
//! 3. at each of its loads the STE and, if asked, the speed sweep;
//! 4. if asked, the Monte-Carlo of manufacturing errors at its first load, against the study's
//!    unmodified case at the same load.
//!
//! A [`Role`] says which of these units (a case without its Monte-Carlo, one sample) the run
//! computes: all of them, one shard's, or none, taking them from the shards (the merge); see
//! `crate::archive`.
//!
//! A failure of a whole stage (the FE model, an optimizer without one successful evaluation, a
//! contact analysis of a final design) stops the run with the case named; a failure at one
//! speed or one sample is recorded in the results and the run goes on.

use std::collections::BTreeMap;

use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::fe::ComplianceCache;
use crate::optimize::{ConstrainedObjective, minimize_observed};
use crate::report::Progress;
use crate::seeds::name_word;
use crate::study::{Case, CaseProfile, Study};
use crate::tolerance::{MonteCarlo, SampleMeasures};

use crate::results::{
    CaseResult, CaseRun, DynamicFactors, InfeasibleDesign, LeadTable, LoadResult, Modifications,
    Optimization, ReferenceSte, RunData,
};

use super::constraints::{self, Bound};
use super::design::{Design, DesignSpace};
use super::engine::Engine;
use super::units::{Role, Unit};

fn stage_error(stage: &'static str, e: impl std::fmt::Display) -> Error {
    Error::Stage {
        stage,
        message: e.to_string(),
    }
}

/// Runs the `selected` cases of `study`, in its execution order: the units `role` computes.
pub fn run(
    study: &Study,
    selected: &[String],
    cache: &ComplianceCache,
    progress: &Progress,
    role: &mut Role,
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
    let root_stress = cache
        .pair_root_stress(&study.pair, &study.ste.fe)
        .map_err(|e| stage_error("finite elements", e))?;
    let engine = Engine::new(study, &compliance)
        .map_err(|e| stage_error("contact", e))?
        .with_root_stress(root_stress);
    let reference = reference_compliance
        .as_ref()
        .map(|c| Engine::new(study, c))
        .transpose()
        .map_err(|e| stage_error("contact", e))?;
    let mut done: Vec<CaseRun> = Vec::new();
    let mut designs = Designs::default();
    for case in study.cases.iter().filter(|c| selected.contains(&c.name)) {
        let engines = (&engine, reference.as_ref());
        let stream = name_word(&case.name);
        let mut run = if role.computes(&Unit::Case(case.name.clone())) {
            Some(run_case(
                engines,
                case,
                stream,
                (&done, &mut designs),
                progress,
            )?)
        } else {
            role.take_case(&case.name)
        };
        if case.monte_carlo {
            let mc = monte_carlo(
                &engine,
                case,
                stream,
                run.as_ref(),
                (&done, &mut designs),
                role,
                progress,
            )?;
            if let Some(run) = run.as_mut() {
                run.result.monte_carlo = mc;
            }
        }
        done.extend(run);
    }
    let mut benchmark = Vec::new();
    if let Some(settings) = &study.benchmark {
        for name in settings.cases.iter().filter(|c| selected.contains(c)) {
            if role.computes(&Unit::Benchmark(name.clone())) {
                benchmark.push(super::benchmark::run_case(
                    &engine, settings, name, progress,
                )?);
            } else {
                benchmark.extend(role.take_benchmark(name));
            }
        }
    }
    Ok(RunData {
        study: study.name.clone(),
        title: study.title.clone(),
        seed: study.seed,
        cases: done,
        benchmark,
    })
}

/// The modifications of cases that are not among the finished ones, computed because a unit
/// here needs them (in a shard: F's samples need D's optimum), by case name.
#[derive(Default)]
struct Designs(BTreeMap<String, Design>);

/// The finished cases and the designs computed so far.
type Known<'a> = (&'a [CaseRun], &'a mut Designs);

/// The design of case `name`: a finished case's, or computed (an optimization by the case's
/// main optimizer alone) and remembered.
fn design(engine: &Engine, name: &str, (done, memo): Known, progress: &Progress) -> Result<Design> {
    if let Some(c) = done.iter().find(|c| c.name == name) {
        return Ok(Design {
            relief: c.relief,
            leads: c.leads,
        });
    }
    if let Some(r) = memo.0.get(name) {
        return Ok(*r);
    }
    let study = engine.study;
    let case = study.case(name).expect("validation resolves case names");
    let relief = match &case.profile {
        CaseProfile::Unmodified => engine.design(&study.relief_box.unmodified()),
        CaseProfile::Fixed(r) => engine.design(r),
        CaseProfile::FromCase(other) => design(engine, other, (done, &mut *memo), progress)?,
        CaseProfile::Optimize {
            objective,
            optimizer,
            tip_only,
            lead,
            ..
        } => {
            let stream = name_word(name);
            let bounds = constraints::bounds(engine, case, |other| {
                design(engine, other, (done, &mut *memo), progress)
            })?;
            // Not named "optimize …": the merged manifest keeps the unit's own stage for that.
            let stage = format!("recompute design of {name} ({optimizer})");
            optimize(
                engine,
                case,
                (stream, &bounds),
                (objective, optimizer),
                (*tip_only, *lead),
                (&stage, progress),
            )?
            .0
        }
    };
    memo.0.insert(name.to_string(), relief);
    Ok(relief)
}

/// A case without its Monte-Carlo.
fn run_case(
    (engine, reference): (&Engine, Option<&Engine>),
    case: &Case,
    stream: u64,
    (done, memo): Known,
    progress: &Progress,
) -> Result<CaseRun> {
    let study = engine.study;
    let mut optimization = None;
    let mut comparison = Vec::new();
    let design = match &case.profile {
        CaseProfile::Unmodified => engine.design(&study.relief_box.unmodified()),
        CaseProfile::Fixed(r) => engine.design(r),
        CaseProfile::FromCase(other) => design(engine, other, (done, memo), progress)?,
        CaseProfile::Optimize {
            objective,
            optimizer,
            compare,
            tip_only,
            lead,
            ..
        } => {
            let bounds = constraints::bounds(engine, case, |other| {
                design(engine, other, (done, &mut *memo), progress)
            })?;
            let run = |name: &str| {
                let stage = format!("optimize {} ({name})", case.name);
                let method = (objective.as_str(), name);
                let space = (*tip_only, *lead);
                optimize(
                    engine,
                    case,
                    (stream, &bounds),
                    method,
                    space,
                    (&stage, progress),
                )
            };
            let main = run(optimizer)?;
            for other in compare {
                comparison.push(run(other)?.1);
            }
            optimization = Some(main.1);
            main.0
        }
    };
    let objectives = evaluate_objectives(engine, case, &design, progress)?;
    let loads = analyse_loads(engine, reference, case, &design, progress)?;
    Ok(CaseRun {
        name: case.name.clone(),
        relief: design.relief,
        leads: design.leads,
        result: CaseResult {
            title: case.title.clone(),
            modifications: (&design.relief).into(),
            lead: LeadTable::of(&design.leads),
            objectives,
            optimization,
            comparison,
            loads,
            monte_carlo: None,
        },
    })
}

/// Optimizes the relief parameters of `case` (all 8, or the 6 without the root magnitudes when
/// `tip_only`; with `lead`, the free lead crownings too) for `objective` with the optimizer
/// named `optimizer` under the constraint bounds `bounds`, shown as progress stage `stage`;
/// returns the best design.
fn optimize(
    engine: &Engine,
    case: &Case,
    (stream, bounds_of_constraints): (u64, &[Bound]),
    (objective, optimizer): (&str, &str),
    (tip_only, lead): (bool, bool),
    (stage, progress): (&str, &Progress),
) -> Result<(Design, Optimization)> {
    let study = engine.study;
    let objective = &study.objectives[objective];
    let method = &study.optimizers[optimizer];
    let space = DesignSpace::new(study, tip_only, lead);
    let bounds = space.bounds().map_err(|e| stage_error("optimize", e))?;
    let f = ConstrainedObjective {
        dim: space.dim(),
        f: |x: &[f64]| {
            let design = space.design(x);
            let value = engine.objective_of(objective, &design)?;
            let measured = constraints::values(engine, bounds_of_constraints, &design)?;
            Ok((
                value,
                constraints::normalized(bounds_of_constraints, &measured),
            ))
        },
    };
    // Progress in requested points; the GA's generations are counted in strings.
    let budget = method.budget() as u64;
    let stage = progress.stage(stage, budget);
    let mut seen = 0;
    let result = minimize_observed(&f, &bounds, method, study.seed, stream, &mut |g| {
        let now = match method {
            crate::optimize::Method::Ga(s) => (g.generation + 1) * s.n_pop,
            _ => g.evaluations,
        }
        .min(budget as usize);
        stage.inc(now.saturating_sub(seen) as u64);
        seen = now;
    })
    .map_err(|e| stage_error("optimize", format!("case {}: {e}", case.name)))?;
    stage.finish();
    let design = space.design(&result.best_parameters);
    let relief = design.relief;
    let at_optimum = constraints::values(engine, bounds_of_constraints, &design)
        .map_err(|e| stage_error("optimize", format!("case {}: constraints: {e}", case.name)))?;
    let first_generation_infeasible = result.first_generation_infeasible.as_ref().map(|i| {
        let d = space.design(&i.parameters);
        InfeasibleDesign {
            design: Modifications::from(&d.relief),
            lead: LeadTable::of(&d.leads),
            objective: i.objective,
            violation: i.violation,
        }
    });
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
        best_lead: LeadTable::of(&design.leads),
        history: result.history,
        failures: result.failures.len(),
        constraints: constraints::record(engine, bounds_of_constraints, &at_optimum),
        first_generation_infeasible,
    };
    Ok((design, out))
}

/// Every objective of the study on `design`.
fn evaluate_objectives(
    engine: &Engine,
    case: &Case,
    design: &Design,
    progress: &Progress,
) -> Result<BTreeMap<String, f64>> {
    let study = engine.study;
    let stage = progress.stage(
        format!("objectives {}", case.name),
        study.objectives.len() as u64,
    );
    // In parallel: one objective may cost a frequency response per load while another costs
    // microseconds. Collected in the map's order, the first failure in that order reported.
    let values: Vec<(&String, std::result::Result<f64, String>)> = study
        .objectives
        .par_iter()
        .map(|(name, objective)| {
            let value = engine.objective_of(objective, design);
            stage.inc(1);
            (name, value)
        })
        .collect();
    stage.finish();
    let mut out = BTreeMap::new();
    for (name, value) in values {
        let value = value.map_err(|e| {
            stage_error(
                "objectives",
                format!("case {}, objective {name}: {e}", case.name),
            )
        })?;
        out.insert(name.clone(), value);
    }
    Ok(out)
}

/// STE and sweep at each load of the case.
fn analyse_loads(
    engine: &Engine,
    reference: Option<&Engine>,
    case: &Case,
    design: &Design,
    progress: &Progress,
) -> Result<Vec<LoadResult>> {
    let study = engine.study;
    let stage = progress.stage(
        format!("STE and sweeps {}", case.name),
        case.loads.len() as u64,
    );
    // The loads in parallel (a continuation sweep is two sequential chains of speeds), the
    // results in load order and the first failure in load order reported.
    let loads: Vec<Result<LoadResult>> = case
        .loads
        .par_iter()
        .map(|&i| {
            let load = analyse_load(engine, reference, case, design, &study.loads[i]);
            stage.inc(1);
            load
        })
        .collect();
    stage.finish();
    let mut out = loads.into_iter().collect::<Result<Vec<_>>>()?;
    if case.frf {
        frequency_responses(engine, case, &mut out, progress)?;
    }
    Ok(out)
}

/// STE and, if the case asks, its sweeps at one load; the slice model's load across the face
/// at the load's own misalignment (where the design or the load departs from a straight,
/// aligned face) and at each of the case's misalignments.
fn analyse_load(
    engine: &Engine,
    reference: Option<&Engine>,
    case: &Case,
    design: &Design,
    load: &crate::study::Load,
) -> Result<LoadResult> {
    let study = engine.study;
    let contact = |e: String| {
        stage_error(
            "contact",
            format!("case {}, load {}: {e}", case.name, load.name),
        )
    };
    let (ste, face) = engine.design_ste(design, load).map_err(contact)?;
    let misaligned = case
        .misalignments
        .iter()
        .map(|&misalignment| {
            let at = crate::study::Load {
                misalignment,
                ..load.clone()
            };
            engine
                .face_result(design, &at)
                .map_err(|e| contact(format!("misalignment {} µm: {e}", misalignment * 1e6)))
        })
        .collect::<Result<Vec<_>>>()?;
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
            r.design_ste(design, load).map(|(ste, _)| ReferenceSte {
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
    let sweeps: Vec<&crate::dynamics::Sweep> = sweep.iter().chain(continuation.iter()).collect();
    let dynamic_factor = sweeps.first().map(|first| DynamicFactors {
        rpm: first.rpm.clone(),
        sweeps: crate::dynamics::mesh_force::sweep_dynamic_factors(&sweeps),
        worst_stable: None,
        iso_6336: study
            .pair
            .iso_dynamic_factor(load.torque, &design.relief, &first.rpm),
    });
    Ok(LoadResult {
        name: load.name.clone(),
        torque_nm: load.torque,
        stress: engine.stress(&ste),
        ste,
        face,
        misaligned,
        reference_ste,
        sweep,
        continuation,
        frf: None,
        dynamic_factor,
    })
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
        let frf = f.map_err(|e| {
            stage_error(
                "dynamics",
                format!(
                    "case {}, load {} (frequency response): {e}",
                    case.name, l.name
                ),
            )
        })?;
        let sweeps: Vec<&crate::dynamics::Sweep> =
            l.sweep.iter().chain(l.continuation.iter()).collect();
        let worst = crate::dynamics::mesh_force::worst_stable_dynamic_factors(&frf, &sweeps);
        if let Some(d) = &mut l.dynamic_factor {
            d.worst_stable = Some(worst);
        }
        l.frf = Some(frf);
    }
    Ok(())
}

/// The Monte-Carlo of `case` at its first load, against the unmodified case's sweep at that
/// load: the samples `role` computes, and the statistics of all of them when `role` has them.
/// `run` is the finished case, if this run has it; else its design and nominal STE are computed.
fn monte_carlo(
    engine: &Engine,
    case: &Case,
    stream: u64,
    run: Option<&CaseRun>,
    (done, memo): Known,
    role: &mut Role,
    progress: &Progress,
) -> Result<Option<crate::tolerance::MonteCarloResult>> {
    let study = engine.study;
    let tolerance = study
        .tolerance
        .expect("validation requires tolerances for a Monte-Carlo case");
    let here: Vec<usize> = (0..tolerance.samples)
        .filter(|&s| role.computes(&Unit::Sample(case.name.clone(), s)))
        .collect();
    if run.is_none() && here.is_empty() {
        return Ok(None);
    }
    let load = &study.loads[case.loads[0]];
    let (relief, leads, nominal) = match run {
        Some(r) => (r.relief, r.leads, r.result.loads[0].ste.clone()),
        None => {
            let design = design(engine, &case.name, (done, &mut *memo), progress)?;
            let (ste, _) = engine.design_ste(&design, load).map_err(|e| {
                stage_error(
                    "contact",
                    format!("case {}, load {}: {e}", case.name, load.name),
                )
            })?;
            (design.relief, design.leads, ste)
        }
    };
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
    // Every static objective of the study on each sample (a robust one as its measure on that
    // sample), so that the report can set their distributions beside robust optima.
    let statics: Vec<&crate::study::Objective> = study
        .objectives
        .values()
        .filter(|o| o.kind != crate::study::ObjectiveKind::DteRmsMean)
        .collect();
    let measure = |[p, g]: &[crate::contact::FlankProfile; 2],
                   tilt: &crate::tolerance::DrawnTilt|
     -> Vec<Option<f64>> {
        statics
            .iter()
            .map(|o| engine.static_value_tilted(o, [p, g], &leads, tilt).ok())
            .collect()
    };
    // The perturbed pair on the plane model where nothing departs from a straight, aligned
    // face, else across it: the design's leads and the load's misalignment with the sample's
    // tilt.
    let ste = |[p, g]: &[crate::contact::FlankProfile; 2], tilt: &crate::tolerance::DrawnTilt| {
        let (leads, m) = tilt.apply(&leads, load.misalignment);
        engine
            .ste_aligned([p, g], &leads, (load.torque, m))
            .map(|(ste, _)| ste)
    };
    let mc = MonteCarlo {
        pair: &study.pair,
        ste: &ste,
        relief,
        nominal: &nominal,
        tolerance,
        sweep: study.dynamics.sweep,
        damping_ratio: study.dynamics.damping_ratio,
        smoothing: study.dynamics.lambda,
        seed: study.seed,
        case_word: stream,
        measures: Some(SampleMeasures {
            names: statics.iter().map(|o| o.name.clone()).collect(),
            f: &measure,
        }),
    };
    let mut computed = Vec::new();
    if !here.is_empty() {
        let stage = progress.stage(format!("Monte-Carlo {}", case.name), here.len() as u64);
        computed = mc.outcomes(&here, &|| stage.inc(1));
        stage.finish();
    }
    Ok(role
        .all_samples(&case.name, &here, computed)
        .map(|all| mc.summarize(&load.name, all, reference.as_deref())))
}
