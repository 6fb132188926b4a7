//! Raw study → validated SI [`Study`]. Each check names the field it rejects.

use std::collections::{BTreeMap, BTreeSet};

use super::raw::*;
use super::*;
use crate::gear::{GearData, PairError, ToothError};

const MM: f64 = 1e-3;
const UM: f64 = 1e-6;

type Result<T> = std::result::Result<T, StudyError>;

fn check(ok: bool, field: impl Into<String>, message: impl Into<String>) -> Result<()> {
    if ok {
        Ok(())
    } else {
        Err(StudyError::invalid(field, message))
    }
}

fn positive(v: f64, field: &str) -> Result<()> {
    check(
        v.is_finite() && v > 0.0,
        field,
        format!("must be a positive number, got {v}"),
    )
}

fn identifier(name: &str, field: &str) -> Result<()> {
    check(
        !name.is_empty()
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.')
            && !name.starts_with('.'),
        field,
        format!("`{name}` must be a non-empty name of letters, digits, `_`, `-` or `.`"),
    )
}

/// Validates `raw` and converts it to SI.
pub fn from_raw(raw: &RawStudy) -> Result<Study> {
    identifier(&raw.name, "name")?;
    let pair = pair(&raw.pair)?;
    let loads = loads(&raw.loads)?;
    let relief_box = relief_box(&raw.relief_box, &pair)?;
    let ste = ste(&raw.ste)?;
    let dynamics = dynamics(&raw.dynamics)?;
    let max_harmonics = (ste.positions - 1) / 2;
    let objectives = objectives(&raw.objectives, &loads, max_harmonics, &dynamics)?;
    let optimizers = optimizers(&raw.optimizers)?;
    let tolerance = raw
        .tolerance
        .as_ref()
        .map(|t| tolerance(t, max_harmonics))
        .transpose()?;
    let cases = cases(raw, &loads, &relief_box, &objectives, &optimizers)?;
    if let Some(case) = cases.iter().find(|c| c.monte_carlo) {
        check(
            tolerance.is_some(),
            format!("cases.{}.monte_carlo", case.name),
            "needs a `tolerance` section in the study",
        )?;
    }
    let paper = raw
        .paper
        .as_ref()
        .map(|p| paper(p, &pair, &cases))
        .transpose()?;
    Ok(Study {
        name: raw.name.clone(),
        title: raw.title.clone().unwrap_or_else(|| raw.name.clone()),
        seed: raw.seed,
        pair,
        loads,
        relief_box,
        ste,
        dynamics,
        objectives,
        optimizers,
        tolerance,
        templates: raw.report.templates.as_ref().map(PathBuf::from),
        paper,
        cases,
        source_hash: String::new(),
    })
}

fn gear_data(g: &RawGear, which: &str) -> Result<GearData> {
    let f = |name: &str| format!("pair.{which}.{name}");
    check(
        g.teeth >= 6 && g.teeth <= 1000,
        f("teeth"),
        format!("must be between 6 and 1000, got {}", g.teeth),
    )?;
    for (v, name) in [
        (g.module_mm, "module_mm"),
        (g.face_width_mm, "face_width_mm"),
        (g.outer_diameter_mm, "outer_diameter_mm"),
        (g.root_diameter_mm, "root_diameter_mm"),
        (g.bore_diameter_mm, "bore_diameter_mm"),
        (g.mass_kg, "mass_kg"),
        (g.inertia_kg_m2, "inertia_kg_m2"),
        (g.youngs_modulus_mpa, "youngs_modulus_mpa"),
    ] {
        positive(v, &f(name))?;
    }
    check(
        g.hob_tip_radius_mm.is_finite() && g.hob_tip_radius_mm >= 0.0,
        f("hob_tip_radius_mm"),
        format!("must be zero or positive, got {}", g.hob_tip_radius_mm),
    )?;
    check(
        g.pressure_angle_deg > 10.0 && g.pressure_angle_deg < 35.0,
        f("pressure_angle_deg"),
        format!("must lie in (10, 35) degrees, got {}", g.pressure_angle_deg),
    )?;
    check(
        g.profile_shift_mm.is_finite() && g.profile_shift_mm.abs() < 3.0 * g.module_mm,
        f("profile_shift_mm"),
        format!(
            "must be finite and below 3 modules in size, got {}",
            g.profile_shift_mm
        ),
    )?;
    check(
        g.poisson_ratio > 0.0 && g.poisson_ratio < 0.5,
        f("poisson_ratio"),
        format!("must lie in (0, 0.5), got {}", g.poisson_ratio),
    )?;
    check(
        g.root_diameter_mm < g.outer_diameter_mm,
        f("root_diameter_mm"),
        "must be below the outer diameter",
    )?;
    check(
        g.bore_diameter_mm < g.root_diameter_mm,
        f("bore_diameter_mm"),
        "must be below the root diameter",
    )?;
    Ok(GearData {
        teeth: g.teeth,
        module: g.module_mm * MM,
        pressure_angle: g.pressure_angle_deg.to_radians(),
        profile_shift: g.profile_shift_mm * MM,
        face_width: g.face_width_mm * MM,
        hob_tip_radius: g.hob_tip_radius_mm * MM,
        tip_radius: g.outer_diameter_mm * MM / 2.0,
        root_radius: g.root_diameter_mm * MM / 2.0,
        bore_radius: g.bore_diameter_mm * MM / 2.0,
        mass: g.mass_kg,
        inertia: g.inertia_kg_m2,
        youngs_modulus: g.youngs_modulus_mpa * 1e6,
        poisson_ratio: g.poisson_ratio,
    })
}

fn pair(raw: &RawPair) -> Result<Pair> {
    let pinion = gear_data(&raw.pinion, "pinion")?;
    let gear = gear_data(&raw.gear, "gear")?;
    positive(raw.center_distance_mm, "pair.center_distance_mm")?;
    Pair::new(pinion, gear, raw.center_distance_mm * MM).map_err(|e| {
        let field = match &e {
            PairError::Tooth { which, source } => {
                let key = match source {
                    ToothError::CutterTipTooLarge { .. } => "hob_tip_radius_mm",
                    ToothError::Undercut { .. } => "profile_shift_mm",
                    ToothError::TooPointed { .. } | ToothError::TipBelowForm { .. } => {
                        "outer_diameter_mm"
                    }
                    ToothError::RootOutOfRange { .. } => "root_diameter_mm",
                };
                format!("pair.{which}.{key}")
            }
            PairError::Mismatch => "pair.gear.module_mm".into(),
            PairError::CenterDistanceTooSmall { .. }
            | PairError::CenterDistanceBelowBase { .. }
            | PairError::ContactRatioBelowOne { .. } => "pair.center_distance_mm".into(),
            // The mating gear's tip digs into this gear's fillet.
            PairError::Interference { which, .. } => {
                let other = if *which == "pinion" { "gear" } else { "pinion" };
                format!("pair.{other}.outer_diameter_mm")
            }
        };
        StudyError::invalid(field, e.to_string())
    })
}

fn loads(raw: &[RawLoad]) -> Result<Vec<Load>> {
    check(!raw.is_empty(), "loads", "at least one load is needed")?;
    let mut seen = BTreeSet::new();
    raw.iter()
        .enumerate()
        .map(|(i, l)| {
            identifier(&l.name, &format!("loads[{i}].name"))?;
            check(
                seen.insert(l.name.clone()),
                format!("loads[{i}].name"),
                format!("`{}` is given twice", l.name),
            )?;
            positive(l.torque_nm, &format!("loads[{i}].torque_nm"))?;
            Ok(Load {
                name: l.name.clone(),
                torque: l.torque_nm,
            })
        })
        .collect()
}

fn landmark(pair: &Pair, i: usize, b: &RawRollBound) -> f64 {
    match b {
        RawRollBound::Deg(d) => d.to_radians(),
        RawRollBound::Landmark(RawLandmark::Tip) => pair.tip_roll(i),
        RawRollBound::Landmark(RawLandmark::OperatingPitch) => pair.operating_pitch_roll(i),
        RawRollBound::Landmark(RawLandmark::Sap) => pair.sap_roll(i),
        RawRollBound::Landmark(RawLandmark::Tif) => pair.tif_roll(i),
    }
}

fn relief_box(raw: &RawReliefBoxes, pair: &Pair) -> Result<ReliefBox> {
    let one = |i: usize, which: &str, b: &RawReliefBox| -> Result<GearReliefBox> {
        let f = |name: &str| format!("relief_box.{which}.{name}");
        let (tif, tip) = (pair.tif_roll(i), pair.tip_roll(i));
        let roll = |r: &RawRollRange, name: &str| -> Result<Bounds> {
            let (lo, hi) = (landmark(pair, i, &r.min), landmark(pair, i, &r.max));
            check(
                lo.is_finite() && hi.is_finite() && lo < hi,
                f(name),
                format!(
                    "empty box: min {:.3}° must be below max {:.3}°",
                    lo.to_degrees(),
                    hi.to_degrees()
                ),
            )?;
            check(
                lo >= tif - 1e-9 && hi <= tip + 1e-9,
                f(name),
                format!(
                    "must lie on the involute, between the TIF ({:.3}°) and the tip ({:.3}°)",
                    tif.to_degrees(),
                    tip.to_degrees()
                ),
            )?;
            Ok(Bounds { lo, hi })
        };
        let mag = |r: &RawMagRange, name: &str| -> Result<Bounds> {
            check(
                r.min_um.is_finite() && r.min_um >= 0.0,
                f(&format!("{name}.min_um")),
                "must be zero or positive",
            )?;
            check(
                r.max_um.is_finite() && r.max_um > r.min_um && r.max_um <= 1000.0,
                f(&format!("{name}.max_um")),
                "empty box: must exceed min_um (and stay below 1000 µm)",
            )?;
            Ok(Bounds {
                lo: r.min_um * UM,
                hi: r.max_um * UM,
            })
        };
        let tip_start_roll = roll(&b.tip_start_roll_deg, "tip_start_roll_deg")?;
        let root_start_roll = roll(&b.root_start_roll_deg, "root_start_roll_deg")?;
        let root_end_roll = b
            .root_end_roll_deg
            .as_ref()
            .map_or(tif, |e| landmark(pair, i, e));
        check(
            root_end_roll >= tif - 1e-9 && root_end_roll < root_start_roll.lo,
            f("root_end_roll_deg"),
            format!(
                "must lie between the TIF ({:.3}°) and the lowest root-relief start ({:.3}°)",
                tif.to_degrees(),
                root_start_roll.lo.to_degrees()
            ),
        )?;
        Ok(GearReliefBox {
            tip_start_roll,
            tip_magnitude: mag(&b.tip_magnitude, "tip_magnitude")?,
            root_start_roll,
            root_magnitude: mag(&b.root_magnitude, "root_magnitude")?,
            root_end_roll,
            tip_roll: tip,
        })
    };
    Ok(ReliefBox {
        gears: [one(0, "pinion", &raw.pinion)?, one(1, "gear", &raw.gear)?],
    })
}

fn ste(raw: &RawSte) -> Result<SteSettings> {
    check(
        raw.positions >= 3 && raw.positions <= 1001,
        "ste.positions",
        format!("must lie in 3..=1001, got {}", raw.positions),
    )?;
    check(
        (3..=15).contains(&raw.sector_teeth) && raw.sector_teeth % 2 == 1,
        "ste.sector_teeth",
        format!("must be odd, 3 to 15, got {}", raw.sector_teeth),
    )?;
    check(
        (10..=400).contains(&raw.flank_points),
        "ste.flank_points",
        format!("must lie in 10..=400, got {}", raw.flank_points),
    )?;
    check(
        raw.reference_compliance != Some(raw.compliance),
        "ste.reference_compliance",
        "must differ from `ste.compliance`",
    )?;
    let fe = crate::fe::FeSettings {
        model: raw.compliance,
        level: raw.mesh,
        sector_teeth: raw.sector_teeth,
        flank_points: raw.flank_points,
    };
    Ok(SteSettings {
        positions: raw.positions,
        fe,
        reference: raw
            .reference_compliance
            .map(|model| crate::fe::FeSettings { model, ..fe }),
    })
}

fn sweep_settings(
    settings: crate::dynamics::SweepSettings,
    field: &str,
) -> Result<crate::dynamics::SweepSettings> {
    settings.validate().map_err(|e| match e {
        crate::dynamics::DynamicsError::InvalidSettings { field: f, reason } => {
            StudyError::invalid(format!("{field}.{f}"), reason)
        }
        other => StudyError::invalid(field, other.to_string()),
    })?;
    Ok(settings)
}

fn frf_settings(
    settings: crate::dynamics::continuation::FrfSettings,
    field: &str,
) -> Result<crate::dynamics::continuation::FrfSettings> {
    settings.validate().map_err(|e| match e {
        crate::dynamics::DynamicsError::InvalidSettings { field: f, reason } => {
            StudyError::invalid(format!("{field}.{f}"), reason)
        }
        other => StudyError::invalid(field, other.to_string()),
    })?;
    Ok(settings)
}

/// `base` with the keys of `changes` replaced.
fn patched_frf(
    base: &crate::dynamics::continuation::FrfSettings,
    changes: &serde_yaml::Mapping,
    field: &str,
) -> Result<crate::dynamics::continuation::FrfSettings> {
    let mut value = serde_yaml::to_value(base).expect("frf settings serialize");
    let map = value.as_mapping_mut().expect("settings are a mapping");
    for (k, v) in changes {
        map.insert(k.clone(), v.clone());
    }
    let settings =
        serde_yaml::from_value(value).map_err(|e| StudyError::invalid(field, e.to_string()))?;
    frf_settings(settings, field)
}

fn dynamics(raw: &RawDynamics) -> Result<DynamicsSettings> {
    check(
        raw.damping_ratio > 0.0 && raw.damping_ratio < 1.0,
        "dynamics.damping_ratio",
        format!("must lie in (0, 1), got {}", raw.damping_ratio),
    )?;
    positive(raw.lambda_per_m, "dynamics.lambda_per_m")?;
    Ok(DynamicsSettings {
        damping_ratio: raw.damping_ratio,
        lambda: raw.lambda_per_m,
        sweep: sweep_settings(raw.sweep, "dynamics.sweep")?,
        frf: frf_settings(raw.frf, "dynamics.frf")?,
    })
}

/// `base` with the keys of `changes` replaced.
fn patched_sweep(
    base: &crate::dynamics::SweepSettings,
    changes: &serde_yaml::Mapping,
    field: &str,
) -> Result<crate::dynamics::SweepSettings> {
    let mut value = serde_yaml::to_value(base).expect("sweep settings serialize");
    let map = value.as_mapping_mut().expect("settings are a mapping");
    for (k, v) in changes {
        map.insert(k.clone(), v.clone());
    }
    let settings =
        serde_yaml::from_value(value).map_err(|e| StudyError::invalid(field, e.to_string()))?;
    sweep_settings(settings, field)
}

fn load_indices(names: &[String], loads: &[Load], field: &str) -> Result<Vec<usize>> {
    check(!names.is_empty(), field, "at least one load is needed")?;
    names
        .iter()
        .map(|n| {
            loads.iter().position(|l| &l.name == n).ok_or_else(|| {
                StudyError::invalid(
                    field,
                    format!(
                        "unknown load `{n}`; the study's loads are {}",
                        loads
                            .iter()
                            .map(|l| format!("`{}`", l.name))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                )
            })
        })
        .collect()
}

/// Harmonics an objective averages when the study does not say (the paper's N = 7).
pub const DEFAULT_OBJECTIVE_HARMONICS: usize = 7;

fn objectives(
    raw: &BTreeMap<String, RawObjective>,
    loads: &[Load],
    max_harmonics: usize,
    dynamics: &DynamicsSettings,
) -> Result<BTreeMap<String, Objective>> {
    let sweep = &dynamics.sweep;
    raw.iter()
        .map(|(name, o)| {
            let f = |k: &str| format!("objectives.{name}.{k}");
            identifier(name, &format!("objectives.{name}"))?;
            let harmonics = o.harmonics.unwrap_or(DEFAULT_OBJECTIVE_HARMONICS);
            check(
                o.harmonics.is_none() || o.kind == RawObjectiveKind::SteHarmonicMean,
                f("harmonics"),
                "only `ste_harmonic_mean` takes harmonics",
            )?;
            if o.kind == RawObjectiveKind::SteHarmonicMean {
                check(
                    harmonics >= 1 && harmonics <= max_harmonics,
                    f("harmonics"),
                    format!(
                        "must lie in 1..={max_harmonics} for {} positions per mesh cycle",
                        2 * max_harmonics + 1
                    ),
                )?;
            }
            let dynamic = matches!(
                o.kind,
                RawObjectiveKind::DteRmsMean | RawObjectiveKind::DteRmsWorstStable
            );
            check(
                o.sweep.is_none() || dynamic,
                f("sweep"),
                "only `dte_rms_mean` and `dte_rms_worst_stable` take a sweep",
            )?;
            check(
                o.frf.is_none() || o.kind == RawObjectiveKind::DteRmsWorstStable,
                f("frf"),
                "only `dte_rms_worst_stable` takes a frequency response",
            )?;
            let sweep = match &o.sweep {
                Some(changes) => patched_sweep(sweep, changes, &f("sweep"))?,
                None => *sweep,
            };
            let frf = match &o.frf {
                Some(changes) => patched_frf(&dynamics.frf, changes, &f("frf"))?,
                None => dynamics.frf,
            };
            let title = o.title.clone().unwrap_or_else(|| {
                match o.kind {
                    RawObjectiveKind::StePeakToPeak => "STE peak-to-peak",
                    RawObjectiveKind::SteHarmonicMean => "mean STE harmonic amplitude",
                    RawObjectiveKind::DteRmsMean => "speed-averaged DTE RMS",
                    RawObjectiveKind::DteRmsWorstStable => {
                        "speed-averaged largest DTE RMS of the stable responses"
                    }
                }
                .to_string()
            });
            Ok((
                name.clone(),
                Objective {
                    name: name.clone(),
                    title,
                    kind: o.kind,
                    loads: load_indices(&o.loads, loads, &f("loads"))?,
                    harmonics,
                    sweep,
                    frf,
                },
            ))
        })
        .collect()
}

fn optimizers(raw: &BTreeMap<String, Optimizer>) -> Result<BTreeMap<String, Optimizer>> {
    raw.iter()
        .map(|(name, o)| {
            identifier(name, &format!("optimizers.{name}"))?;
            o.validate(PARAMETER_NAMES.len()).map_err(|e| match e {
                crate::optimize::OptimizeError::Setting { field, .. } => {
                    StudyError::invalid(format!("optimizers.{name}.{field}"), e.to_string())
                }
                other => StudyError::invalid(format!("optimizers.{name}"), other.to_string()),
            })?;
            Ok((name.clone(), o.clone()))
        })
        .collect()
}

fn tolerance(raw: &RawTolerance, max_harmonics: usize) -> Result<ToleranceSettings> {
    positive(raw.involute_band_um, "tolerance.involute_band_um")?;
    positive(raw.relief_band_um, "tolerance.relief_band_um")?;
    let band_sigmas = raw.band_sigmas.unwrap_or(3.0);
    positive(band_sigmas, "tolerance.band_sigmas")?;
    let profile_points = raw.profile_points.unwrap_or(8);
    check(
        (2..=200).contains(&profile_points),
        "tolerance.profile_points",
        "must lie in 2..=200",
    )?;
    let harmonics = raw.harmonics.unwrap_or(4);
    check(
        harmonics >= 1 && harmonics <= max_harmonics,
        "tolerance.harmonics",
        format!("must lie in 1..={max_harmonics}"),
    )?;
    let samples = raw.samples.unwrap_or(200);
    check(samples >= 1, "tolerance.samples", "must be at least 1")?;
    Ok(ToleranceSettings {
        involute_band: raw.involute_band_um * UM,
        relief_band: raw.relief_band_um * UM,
        band_sigmas,
        profile_points,
        harmonics,
        samples,
        own_stiffness: raw.own_stiffness,
    })
}

fn fixed_relief(
    raw: &RawPairRelief,
    boxes: &ReliefBox,
    field: &str,
) -> Result<[crate::gear::Relief; 2]> {
    let params = [
        raw.pinion.tip_start_roll_deg.to_radians(),
        raw.pinion.tip_magnitude_um * UM,
        raw.pinion.root_start_roll_deg.to_radians(),
        raw.pinion.root_magnitude_um * UM,
        raw.gear.tip_start_roll_deg.to_radians(),
        raw.gear.tip_magnitude_um * UM,
        raw.gear.root_start_roll_deg.to_radians(),
        raw.gear.root_magnitude_um * UM,
    ];
    let keys = [
        "pinion.tip_start_roll_deg",
        "pinion.tip_magnitude_um",
        "pinion.root_start_roll_deg",
        "pinion.root_magnitude_um",
        "gear.tip_start_roll_deg",
        "gear.tip_magnitude_um",
        "gear.root_start_roll_deg",
        "gear.root_magnitude_um",
    ];
    for ((v, b), key) in params.iter().zip(boxes.bounds()).zip(keys) {
        let (scale, unit) = if key.ends_with("_deg") {
            (1f64.to_degrees(), "°")
        } else {
            (1e6, " µm")
        };
        check(
            v.is_finite() && b.contains(*v),
            format!("{field}.{key}"),
            format!(
                "{:.4}{unit} lies outside its box [{:.4}, {:.4}]{unit}",
                v * scale,
                b.lo * scale,
                b.hi * scale
            ),
        )?;
    }
    Ok(boxes.relief(&params))
}

fn cases(
    raw: &RawStudy,
    loads: &[Load],
    boxes: &ReliefBox,
    objectives: &BTreeMap<String, Objective>,
    optimizers: &BTreeMap<String, Optimizer>,
) -> Result<Vec<Case>> {
    check(
        !raw.cases.is_empty(),
        "cases",
        "at least one case is needed",
    )?;
    let mut out = Vec::new();
    for (name, c) in &raw.cases {
        let f = |k: &str| format!("cases.{name}.{k}");
        identifier(name, &format!("cases.{name}"))?;
        let profile = match (&c.modifications, &c.optimize) {
            (Some(_), Some(_)) => {
                return Err(StudyError::invalid(
                    format!("cases.{name}"),
                    "give either `modifications` or `optimize`, not both",
                ));
            }
            (None, None) => {
                return Err(StudyError::invalid(
                    format!("cases.{name}"),
                    "needs `modifications` (none, fixed or from_case) or `optimize`",
                ));
            }
            (Some(RawModifications::None), None) => CaseProfile::Unmodified,
            (Some(RawModifications::Fixed(r)), None) => {
                CaseProfile::Fixed(fixed_relief(r, boxes, &f("modifications.fixed"))?)
            }
            (Some(RawModifications::FromCase(other)), None) => {
                check(
                    raw.cases.contains_key(other) && other != name,
                    f("modifications.from_case"),
                    format!("`{other}` is not another case of this study"),
                )?;
                CaseProfile::FromCase(other.clone())
            }
            (None, Some(o)) => {
                check(
                    objectives.contains_key(&o.objective),
                    f("optimize.objective"),
                    format!(
                        "unknown objective `{}`; the study's objectives are {:?}",
                        o.objective,
                        objectives.keys().collect::<Vec<_>>()
                    ),
                )?;
                for (k, opt) in std::iter::once(("optimize.optimizer", &o.optimizer))
                    .chain(o.compare.iter().map(|c| ("optimize.compare", c)))
                {
                    check(
                        optimizers.contains_key(opt),
                        f(k),
                        format!(
                            "unknown optimizer `{opt}`; the study's optimizers are {:?}",
                            optimizers.keys().collect::<Vec<_>>()
                        ),
                    )?;
                }
                CaseProfile::Optimize {
                    objective: o.objective.clone(),
                    optimizer: o.optimizer.clone(),
                    compare: o.compare.clone(),
                    tip_only: o.tip_only,
                }
            }
        };
        out.push(Case {
            name: name.clone(),
            title: c.title.clone().unwrap_or_else(|| format!("Case {name}")),
            profile,
            loads: load_indices(&c.loads, loads, &f("loads"))?,
            sweep: c.sweep,
            continuation: c.continuation,
            frf: c.frf,
            monte_carlo: c.monte_carlo,
        });
    }
    execution_order(out)
}

fn paper(raw: &RawPaper, pair: &Pair, cases: &[Case]) -> Result<Paper> {
    let summary =
        serde_json::to_value(crate::gear::PairSummary::new(pair)).expect("summary serializes");
    for key in raw.geometry.keys() {
        let found = key
            .split('.')
            .try_fold(&summary, |v, k| v.get(k))
            .is_some_and(|v| v.is_number());
        check(
            found,
            format!("paper.geometry.{key}"),
            "is not a number of `spurlab geometry --json` (write it as a path: pair.contact_ratio)",
        )?;
    }
    let has = |name: &str| cases.iter().any(|c| c.name == name);
    for (case, reference) in &raw.optima {
        check(
            has(case),
            format!("paper.optima.{case}"),
            "is not a case of this study",
        )?;
        check(
            has(reference),
            format!("paper.optima.{case}"),
            format!("`{reference}` is not a case of this study"),
        )?;
    }
    Ok(Paper {
        citation: raw.citation.clone(),
        geometry: raw.geometry.iter().map(|(k, v)| (k.clone(), *v)).collect(),
        optima: raw
            .optima
            .iter()
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect(),
    })
}

/// Orders cases so that a case runs after the one it takes modifications from; otherwise by name.
fn execution_order(mut pending: Vec<Case>) -> Result<Vec<Case>> {
    let mut done: Vec<Case> = Vec::with_capacity(pending.len());
    while !pending.is_empty() {
        let ready = pending.iter().position(|c| match &c.profile {
            CaseProfile::FromCase(other) => done.iter().any(|d| &d.name == other),
            _ => true,
        });
        match ready {
            Some(i) => done.push(pending.remove(i)),
            None => {
                return Err(StudyError::invalid(
                    format!("cases.{}.modifications.from_case", pending[0].name),
                    "the cases take their modifications from each other in a cycle",
                ));
            }
        }
    }
    Ok(done)
}
