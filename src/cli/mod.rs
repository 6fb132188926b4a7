//! The commands behind `spurlab`'s subcommands. `main.rs` parses the arguments and calls these;
//! they return text or JSON for it to print.

use std::path::Path;

use crate::error::{Error, Result};
use crate::gear::PairSummary;
use crate::report::{Diff, Tolerance, diff_archives};
use crate::study::{self, CaseProfile, ObjectiveKind, Optimizer, Study};

/// `spurlab check`: validates a study and describes it; the warnings also separately, for
/// standard error.
pub fn check(path: &Path) -> Result<(String, Vec<study::Warning>)> {
    let study = study::load(path)?;
    crate::run::check_contact(&study, None)?;
    crate::run::check_meshes(&study)?;
    Ok((describe(&study), study.warnings.clone()))
}

/// `spurlab init`: writes the starter study of `pair` to `path` (not over an existing file
/// unless `force`).
pub fn init(path: &Path, pair: &study::StarterPair, force: bool) -> Result<()> {
    if path.exists() && !force {
        return Err(Error::Usage(format!(
            "{} exists; pass --force to overwrite it",
            path.display()
        )));
    }
    let text = study::starter_study(pair)?;
    std::fs::write(path, text).map_err(|e| Error::io(format!("writing {}", path.display()), e))
}

/// `spurlab geometry --json`: the derived geometry and kinematics.
pub fn geometry_json(path: &Path) -> Result<serde_json::Value> {
    let study = study::load(path)?;
    Ok(serde_json::to_value(PairSummary::new(&study.pair)).expect("summary serializes"))
}

/// `spurlab geometry`: the same as readable text.
pub fn geometry_text(path: &Path) -> Result<String> {
    let study = study::load(path)?;
    let s = PairSummary::new(&study.pair);
    let p = &s.pair;
    let mut out = format!(
        "center distance {:.4} mm (zero backlash at {:.4} mm)\n\
         operating pressure angle {:.4}°, transmission ratio {:.6}, contact ratio {:.5}\n\
         base pitch {:.4} mm, path of contact {:.4} mm\n\
         backlash {:.4} mm, on the line of action {:.4} mm, backside phase {:.6} rad\n\
         equivalent mass {:.5} kg\n",
        p.center_distance_mm,
        p.zero_backlash_center_distance_mm,
        p.operating_pressure_angle_deg,
        p.transmission_ratio,
        p.contact_ratio,
        p.base_pitch_mm,
        p.path_of_contact_mm,
        p.backlash_mm,
        p.backlash_loa_mm,
        p.backside_phase_rad,
        p.equivalent_mass_kg
    );
    for (name, g) in [("pinion", &s.pinion), ("gear", &s.gear)] {
        out += &format!(
            "{name}: z {}, r_b {:.4} mm, r_w {:.4} mm, TIF {:.4} mm, SAP {:.4} mm, s {:.4} mm, \
             tip clearance {:.4} mm, roll angles tip {:.3}° pitch {:.3}° SAP {:.3}° TIF {:.3}°\n",
            g.teeth,
            g.base_radius_mm,
            g.operating_pitch_radius_mm,
            g.tif_radius_mm,
            g.sap_radius_mm,
            g.tooth_thickness_mm,
            g.tip_clearance_mm,
            g.roll_angle_deg.tip,
            g.roll_angle_deg.operating_pitch,
            g.roll_angle_deg.sap,
            g.roll_angle_deg.tif
        );
    }
    Ok(out)
}

/// `base` with the command line's tolerances.
pub fn tolerance(base: Tolerance, rtol: Option<f64>, atol: Option<f64>) -> Tolerance {
    Tolerance {
        rtol: rtol.unwrap_or(base.rtol),
        atol: atol.unwrap_or(base.atol),
        ..base
    }
}

/// `spurlab diff OLD NEW`: compares two archives' `results.json` number by number, grouped by
/// case and stage. Bad input (a missing or invalid file, another schema, a negative tolerance)
/// is [`Error::Usage`] (exit 2).
pub fn diff(old: &Path, new: &Path, rtol: Option<f64>, atol: Option<f64>) -> Result<Diff> {
    let tolerance = tolerance(Tolerance::default(), rtol, atol);
    diff_archives(old, new, tolerance, &crate::results::diff_layout())
        .map_err(|e| Error::Usage(e.to_string()))
}

/// `spurlab diff … --report DIR`: writes the page of a diff, atomically.
pub fn diff_page(diff: &Diff, dir: &Path) -> Result<()> {
    crate::report::write_page(diff, dir).map_err(|e| Error::Stage {
        stage: "report",
        message: e.to_string(),
    })?;
    Ok(())
}

/// A readable summary of a validated study.
pub fn describe(study: &Study) -> String {
    let mut out = format!(
        "study `{}`: {}\nseed {}\n",
        study.name, study.title, study.seed
    );
    let p = &study.pair;
    out += &format!(
        "pair: z {}/{}, m {} mm, a {} mm, contact ratio {:.5}, backlash {:.4} mm (2b = {:.4} mm)\n",
        p.gears[0].teeth(),
        p.gears[1].teeth(),
        p.gears[0].data.module * 1e3,
        p.center_distance * 1e3,
        p.contact_ratio,
        p.backlash * 1e3,
        p.backlash_loa * 1e3
    );
    out += "loads:";
    for l in &study.loads {
        out += &format!(" {} = {} N m;", l.name, l.torque);
    }
    out += "\nrelief box (roll angles in deg, magnitudes in µm):\n";
    for (name, b) in ["pinion", "gear"].iter().zip(&study.relief_box.gears) {
        out += &format!(
            "  {name}: tip start [{:.3}, {:.3}], tip [{:.0}, {:.0}], root start [{:.3}, {:.3}], root [{:.0}, {:.0}], root end {:.3}\n",
            b.tip_start_roll.lo.to_degrees(),
            b.tip_start_roll.hi.to_degrees(),
            b.tip_magnitude.lo * 1e6,
            b.tip_magnitude.hi * 1e6,
            b.root_start_roll.lo.to_degrees(),
            b.root_start_roll.hi.to_degrees(),
            b.root_magnitude.lo * 1e6,
            b.root_magnitude.hi * 1e6,
            b.root_end_roll.to_degrees()
        );
    }
    let fe = &study.ste.fe;
    let loaded = &study.loaded_contact;
    out += &format!(
        "ste: {} positions per mesh cycle, compliance {:?} ({} flank points; FE mesh {:?}, {} teeth; \
         load-extended contact ratio {:.3} at {} N m, {} teeth needed)\n",
        study.ste.positions,
        fe.model,
        fe.flank_points,
        fe.level,
        fe.sector_teeth,
        loaded.ratio,
        loaded.torque,
        loaded.sector_teeth()
    );
    let d = &study.dynamics;
    let w = &d.sweep;
    out += &format!(
        "dynamics: ζ {}, λ {:e} 1/m, {} speeds {}–{} rpm, start {:?}, {:?} at rtol {:e}\n",
        d.damping_ratio, d.lambda, w.speeds, w.rpm_min, w.rpm_max, w.initial, w.method, w.rtol
    );
    out += "objectives:\n";
    for o in study.objectives.values() {
        let loads: Vec<_> = o
            .loads
            .iter()
            .map(|&i| study.loads[i].name.as_str())
            .collect();
        let kind = match o.kind {
            ObjectiveKind::StePeakToPeak => "STE peak-to-peak".to_string(),
            ObjectiveKind::SteHarmonicMean => format!("mean of {} STE harmonics", o.harmonics),
            ObjectiveKind::DteRmsMean => "speed-averaged DTE RMS".to_string(),
            ObjectiveKind::DteRmsWorstStable => {
                "speed-averaged largest DTE RMS of the stable responses".to_string()
            }
            ObjectiveKind::RootStressMax => "largest root stress of both gears".to_string(),
            ObjectiveKind::ContactStressMax => "largest contact stress".to_string(),
            ObjectiveKind::DynamicFactorMean => "speed-averaged dynamic factor".to_string(),
        };
        let kind = match &o.quantile {
            Some(q) => format!("{} of the {kind}", q.label()),
            None => kind,
        };
        out += &format!("  {}: {kind}, mean over {}\n", o.name, loads.join(", "));
    }
    out += "optimizers:\n";
    for (name, o) in &study.optimizers {
        out += &match o {
            Optimizer::Ga(g) => format!(
                "  {name}: GA, n_pop {}, n_iter {}, p_c {}, p_m {} ({:?}), c_mult {}, {} bits ({:?}), {:?} selection, {:?} crossover, elitism {}\n",
                g.n_pop,
                g.n_iter,
                g.p_c,
                g.p_m,
                g.mutation,
                g.c_mult,
                g.bits,
                g.coding,
                g.selection,
                g.crossover,
                g.elitism
            ),
            Optimizer::Cmaes(c) => format!(
                "  {name}: CMA-ES, {} evaluations, σ0 {} of the box, restarts {}\n",
                c.max_evaluations, c.sigma0, c.restarts
            ),
            Optimizer::De(d) => format!(
                "  {name}: DE, {} evaluations, population {}, {:?}, F ~ U[{}, {}], CR {}\n",
                d.max_evaluations, d.population, d.strategy, d.f_min, d.f_max, d.cr
            ),
        };
    }
    if let Some(b) = &study.benchmark {
        out += &format!(
            "benchmark: {} on the objectives of {}, {} seeds, budgets {}\n",
            b.optimizers.join(", "),
            b.cases.join(", "),
            b.seeds,
            b.budgets
                .iter()
                .map(|v| v.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    out += "cases (in execution order):\n";
    for c in &study.cases {
        let loads: Vec<_> = c
            .loads
            .iter()
            .map(|&i| study.loads[i].name.as_str())
            .collect();
        let what = match &c.profile {
            CaseProfile::Unmodified => "no modifications".to_string(),
            CaseProfile::Fixed(_) => "fixed modifications".to_string(),
            CaseProfile::FromCase(o) => format!("modifications of case {o}"),
            CaseProfile::Optimize {
                objective,
                optimizer,
                compare,
                ..
            } => {
                let mut s = format!("optimize {objective} with {optimizer}");
                s += c.profile.optimization_qualifiers();
                if !compare.is_empty() {
                    s += &format!(" (compared with {})", compare.join(", "));
                }
                s
            }
        };
        out += &format!(
            "  {}: {}; {what}; loads {}{}{}{}\n",
            c.name,
            c.title,
            loads.join(", "),
            if c.sweep { "; sweep" } else { "" },
            if c.frf { "; frequency response" } else { "" },
            if c.monte_carlo { "; Monte-Carlo" } else { "" }
        );
    }
    for (which, estimate) in ["pinion", "gear"].iter().zip(&study.mass_estimates) {
        if let Some(e) = estimate {
            let g = &study.pair.gears[if *which == "pinion" { 0 } else { 1 }].data;
            out += &format!(
                "{which}: mass {:.4} kg{}, inertia {:.4e} kg m²{} (solid disc bore to pitch circle, {} kg/m³)\n",
                g.mass,
                if e.mass { " computed" } else { "" },
                g.inertia,
                if e.inertia { " computed" } else { "" },
                e.density
            );
        }
    }
    if !study.warnings.is_empty() {
        out += "warnings:\n";
        for w in &study.warnings {
            out += &format!("  {w}\n");
        }
    }
    out
}

/// Which case and load `spurlab ste` and `spurlab sweep` analyse, and how.
#[derive(Debug, Clone, Default)]
pub struct AnalysisOptions {
    pub case: String,
    pub load: String,
    /// Positions per mesh cycle instead of the study's.
    pub positions: Option<usize>,
    /// FE mesh density instead of the study's.
    pub mesh: Option<crate::fe::MeshLevel>,
    /// FE cache folder (default: the user's cache dir).
    pub cache: Option<std::path::PathBuf>,
    /// Speeds of the sweep instead of the study's.
    pub speeds: Option<usize>,
    /// Continuation (up and down) instead of the study's start.
    pub continuation: bool,
    /// The archive whose design of the (optimized) case to use, with its study.
    pub from: Option<std::path::PathBuf>,
}

/// The relief that the study fixes for `case` (directly, or through the case it takes its
/// modifications from).
fn fixed_relief(study: &Study, case: &str) -> Result<[crate::gear::Relief; 2]> {
    let names = |v: Vec<&str>| v.join(", ");
    let mut name = case.to_string();
    loop {
        let found = study.case(&name).ok_or_else(|| {
            Error::Usage(format!(
                "--case: the study has no case `{name}` (it has {})",
                names(study.cases.iter().map(|c| c.name.as_str()).collect())
            ))
        })?;
        match &found.profile {
            CaseProfile::Unmodified => return Ok(study.relief_box.unmodified()),
            CaseProfile::Fixed(r) => return Ok(*r),
            CaseProfile::FromCase(other) => name = other.clone(),
            CaseProfile::Optimize { .. } => {
                return Err(Error::Usage(format!(
                    "--case {case}: its modifications come from an optimization; `spurlab run` \
                     computes them (results.json), and --from ARCHIVE uses the archive's"
                )));
            }
        }
    }
}

/// The study, with the command line's changes, the case's design (fixed in the study with the
/// gears' leads, or with `--from` the design the archive holds) and the load.
fn analysis_inputs(
    path: Option<&Path>,
    o: &AnalysisOptions,
) -> Result<(Study, crate::run::Design, crate::study::Load)> {
    let (mut study, archived) = match (&o.from, path) {
        (Some(archive), _) => {
            let d = crate::archive::archived_design(archive, &o.case, path)?;
            let design = crate::run::Design {
                relief: d.relief,
                leads: d.leads,
            };
            (d.study, Some(design))
        }
        (None, Some(path)) => (study::load(path)?, None),
        (None, None) => {
            return Err(Error::Usage(
                "no study: give the study file, or --from an archive".into(),
            ));
        }
    };
    if let Some(n) = o.positions {
        if !(3..=study::MAX_POSITIONS).contains(&n) {
            return Err(Error::Usage(format!(
                "--positions {n}: must lie in 3..={} (as ste.positions)",
                study::MAX_POSITIONS
            )));
        }
        study.ste.positions = n;
    }
    if let Some(level) = o.mesh {
        study.ste.fe.level = level;
    }
    if let Some(n) = o.speeds {
        if !(1..=study::MAX_SPEEDS).contains(&n) {
            return Err(Error::Usage(format!(
                "--speeds {n}: must lie in 1..={} (as dynamics.sweep.speeds)",
                study::MAX_SPEEDS
            )));
        }
        study.dynamics.sweep.speeds = n;
    }
    if o.continuation {
        study.dynamics.sweep.initial = crate::dynamics::Initial::Continuation;
    }
    let names = |v: Vec<&str>| v.join(", ");
    let load = study
        .loads
        .iter()
        .find(|l| l.name == o.load)
        .ok_or_else(|| {
            Error::Usage(format!(
                "--load: the study has no load `{}` (it has {})",
                o.load,
                names(study.loads.iter().map(|l| l.name.as_str()).collect())
            ))
        })?
        .clone();
    let design = match archived {
        Some(design) => design,
        None => crate::run::Design {
            relief: fixed_relief(&study, &o.case)?,
            leads: study.leads,
        },
    };
    crate::run::check_contact(&study, Some(std::slice::from_ref(&o.case)))?;
    crate::run::check_meshes(&study)?;
    Ok((study, design, load))
}

fn stage_error(stage: &'static str, message: impl std::fmt::Display) -> Error {
    Error::Stage {
        stage,
        message: message.to_string(),
    }
}

/// Runs `f` on the contact-and-dynamics engine of the study, with the FE compliance from the
/// cache.
fn with_engine<T>(
    study: &Study,
    cache: Option<std::path::PathBuf>,
    f: impl FnOnce(&crate::run::Engine) -> Result<T>,
) -> Result<T> {
    let cache = crate::fe::ComplianceCache::new(cache.or_else(crate::fe::default_cache_dir));
    let compliance = cache
        .pair(&study.pair, &study.ste.fe)
        .map_err(|e| stage_error("finite elements", e))?;
    let engine =
        crate::run::Engine::new(study, &compliance).map_err(|e| stage_error("contact", e))?;
    f(&engine)
}

/// The STE of `design` at `load`: the slice model's where either departs from a straight,
/// aligned face, as `spurlab run` computes it.
fn design_ste(
    engine: &crate::run::Engine,
    design: &crate::run::Design,
    load: &crate::study::Load,
) -> Result<crate::contact::SteResult> {
    engine
        .design_ste(design, load)
        .map(|(ste, _)| ste)
        .map_err(|e| stage_error("contact", e))
}

/// `spurlab ste`: the loaded contact analysis of a case at a load.
pub fn ste(path: Option<&Path>, o: &AnalysisOptions) -> Result<crate::contact::SteResult> {
    let (study, design, load) = analysis_inputs(path, o)?;
    with_engine(&study, o.cache.clone(), |engine| {
        design_ste(engine, &design, &load)
    })
}

/// `spurlab sweep`: the DTE speed sweep of a case at a load.
pub fn sweep(path: Option<&Path>, o: &AnalysisOptions) -> Result<crate::dynamics::Sweep> {
    let (study, design, load) = analysis_inputs(path, o)?;
    with_engine(&study, o.cache.clone(), |engine| {
        let ste = design_ste(engine, &design, &load)?;
        engine
            .sweep(&ste, &study.dynamics.sweep)
            .map_err(|e| stage_error("dynamics", e))
    })
}

/// What `spurlab frf` prints: the model (as `spurlab sweep` prints it) and its frequency
/// response.
#[derive(Debug, Clone, serde::Serialize)]
pub struct FrfReport {
    pub model: crate::dynamics::GearMesh,
    #[serde(flatten)]
    pub frf: crate::dynamics::continuation::Frf,
}

/// `spurlab frf`: the frequency response of a case at a load (every branch of periodic orbits,
/// their stability and bifurcations), seeded by the study's perturbed-start and up/down sweeps,
/// with the orbits at the speeds `at` (rpm, within the study's speed range).
pub fn frf(path: Option<&Path>, o: &AnalysisOptions, at: &[f64]) -> Result<FrfReport> {
    let (study, design, load) = analysis_inputs(path, o)?;
    let sw = study.dynamics.sweep;
    if let Some(bad) = at
        .iter()
        .find(|r| !(r.is_finite() && **r >= sw.rpm_min && **r <= sw.rpm_max))
    {
        return Err(Error::Usage(format!(
            "--at {bad}: outside the study's speed range {}–{} rpm (dynamics.sweep)",
            sw.rpm_min, sw.rpm_max
        )));
    }
    with_engine(&study, o.cache.clone(), |engine| {
        let ste = design_ste(engine, &design, &load)?;
        let model = engine
            .mesh(&ste, Vec::new())
            .map_err(|e| stage_error("dynamics", e))?;
        let frf = engine
            .frf(&ste, &study.dynamics.frf, &sw, &[], at)
            .map_err(|e| stage_error("dynamics", e))?;
        Ok(FrfReport { model, frf })
    })
}
