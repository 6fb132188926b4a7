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

/// Longest name of a study, case, load, objective or optimizer: names go into file names
/// (`reports/<study>.shard-K-of-N`, figures per case and load), which hold 255 bytes.
pub const MAX_NAME_LEN: usize = 64;

fn identifier(name: &str, field: &str) -> Result<()> {
    check(
        name.len() <= MAX_NAME_LEN,
        field,
        format!(
            "a name of {} characters is longer than the {MAX_NAME_LEN} that file names made \
             of it can hold",
            name.chars().count()
        ),
    )?;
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
    let mut warnings = Vec::new();
    let (pair, mass_estimates) = pair(&raw.pair, &mut warnings)?;
    let leads = [
        lead(&raw.pair.pinion, "pinion", &pair, &mut warnings)?,
        lead(&raw.pair.gear, "gear", &pair, &mut warnings)?,
    ];
    let slope = leads[0].slope_deviation + leads[1].slope_deviation;
    let loads = loads(&raw.loads, &raw.pair, slope, &mut warnings)?;
    load_intensity(&pair, &loads, &mut warnings)?;
    let relief_box = relief_box(&raw.relief_box, &pair, &mut warnings)?;
    let largest = loads.iter().map(|l| l.torque).fold(0.0, f64::max);
    let loaded_contact = pair.loaded_contact(largest);
    let ste = ste(&raw.ste, &pair, &loaded_contact, &mut warnings)?;
    let dynamics = dynamics(&raw.dynamics, &mut warnings)?;
    backlash(&pair, dynamics.lambda)?;
    let max_harmonics = (ste.positions - 1) / 2;
    let objectives = objectives(
        &raw.objectives,
        &loads,
        (max_harmonics, slope),
        &dynamics,
        &mut warnings,
    )?;
    let optimizers = optimizers(&raw.optimizers)?;
    ranges::count("cases", raw.cases.len(), 1, ranges::MAX_ENTRIES)?;
    let tolerance = raw
        .tolerance
        .as_ref()
        .map(|t| tolerance(t, max_harmonics, &mut warnings))
        .transpose()?;
    let cases = cases(
        raw,
        (&loads, slope),
        &relief_box,
        &objectives,
        &optimizers,
        &mut warnings,
    )?;
    if let Some(o) = objectives.values().find(|o| o.quantile.is_some()) {
        check(
            tolerance.is_some(),
            format!("objectives.{}.quantile", o.name),
            "needs a `tolerance` section in the study: the k-chart its samples are drawn in",
        )?;
    }
    let stress = |k: &ObjectiveKind| {
        matches!(
            k,
            ObjectiveKind::RootStressMax | ObjectiveKind::ContactStressMax
        )
    };
    const FE_STRESS: &str = "the stresses come from the FE model's root-stress tables: needs \
                             `ste.compliance: finite_element`";
    let fe_stress = raw.ste.compliance == crate::fe::ComplianceModel::FiniteElement;
    if let Some(o) = objectives.values().find(|o| stress(&o.kind)) {
        check(fe_stress, format!("objectives.{}.kind", o.name), FE_STRESS)?;
    }
    for case in &cases {
        if let CaseProfile::Optimize { constraints, .. } = &case.profile
            && let Some(i) = constraints.iter().position(|c| stress(&c.measure))
        {
            check(
                fe_stress,
                format!("cases.{}.optimize.constraints[{i}].measure", case.name),
                FE_STRESS,
            )?;
        }
    }
    if let Some(case) = cases.iter().find(|c| c.monte_carlo) {
        check(
            tolerance.is_some(),
            format!("cases.{}.monte_carlo", case.name),
            "needs a `tolerance` section in the study",
        )?;
    }
    let benchmark = raw
        .benchmark
        .as_ref()
        .map(|b| benchmark(b, &cases, &optimizers))
        .transpose()?;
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
        leads,
        loads,
        relief_box,
        ste,
        dynamics,
        objectives,
        optimizers,
        tolerance,
        benchmark,
        templates: raw.report.templates.as_ref().map(PathBuf::from),
        paper,
        cases,
        source_hash: String::new(),
        loaded_contact,
        mass_estimates,
        warnings,
    })
}

/// The dynamic model is scaled by b (x̄ = x/b): a pair needs the backlash that
/// [`crate::dynamics::GearMesh::min_backlash`] states.
fn backlash(pair: &Pair, lambda: f64) -> Result<()> {
    let min = crate::dynamics::GearMesh::min_backlash(lambda);
    check(
        pair.backlash_loa >= min,
        "pair.normal_backlash_um",
        format!(
            "the pair's backlash 2b = {:.4} µm on the line of action is below the {:.3} µm the \
             dynamic model needs (λb ≥ 10 at λ = dynamics.lambda_per_m = {lambda:e} 1/m; the \
             zero-backlash center distance is {:.4} mm): give the drawing's backlash as \
             pair.normal_backlash_um or as the gears' thickness_allowance_um",
            pair.backlash_loa * 1e6,
            min * 1e6,
            pair.zero_backlash_center_distance * 1e3
        ),
    )
}

/// The gear's data and, when the study leaves them out, how its mass and inertia were computed.
fn gear_data(
    g: &RawGear,
    which: &str,
    warnings: &mut Vec<Warning>,
) -> Result<(GearData, Option<MassEstimate>)> {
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
        (g.youngs_modulus_mpa, "youngs_modulus_mpa"),
    ] {
        positive(v, &f(name))?;
    }
    for (v, name) in [
        (g.mass_kg, "mass_kg"),
        (g.inertia_kg_m2, "inertia_kg_m2"),
        (g.density_kg_m3, "density_kg_m3"),
    ] {
        if let Some(v) = v {
            positive(v, &f(name))?;
            ranges::check(&format!("pair.*.{name}"), &f(name), v, warnings)?;
        }
    }
    for (v, name) in [
        (g.module_mm, "module_mm"),
        (g.face_width_mm, "face_width_mm"),
        (g.youngs_modulus_mpa, "youngs_modulus_mpa"),
    ] {
        ranges::check(&format!("pair.*.{name}"), &f(name), v, warnings)?;
    }
    // The diameters follow the module and the teeth (≤ 1000 × 100 mm), checked by the
    // geometry; bounded here so that no absurd size reaches it.
    for (v, name) in [
        (g.outer_diameter_mm, "outer_diameter_mm"),
        (g.root_diameter_mm, "root_diameter_mm"),
        (g.bore_diameter_mm, "bore_diameter_mm"),
    ] {
        check(
            v <= MAX_DIAMETER_MM,
            f(name),
            format!("{v} mm is above the {MAX_DIAMETER_MM} mm of 1000 teeth of module 100"),
        )?;
    }
    check(
        g.hob_tip_radius_mm.is_finite() && g.hob_tip_radius_mm >= 0.0,
        f("hob_tip_radius_mm"),
        format!("must be zero or positive, got {}", g.hob_tip_radius_mm),
    )?;
    let allowance = g.thickness_allowance_um.unwrap_or(0.0);
    check(
        allowance.is_finite() && allowance >= 0.0 && allowance * 1e-3 < 0.5 * g.module_mm,
        f("thickness_allowance_um"),
        format!(
            "must be zero or positive and below half a module ({} µm), got {allowance}",
            500.0 * g.module_mm
        ),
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
    ranges::check(
        "pair.*.poisson_ratio",
        &f("poisson_ratio"),
        g.poisson_ratio,
        warnings,
    )?;
    check(
        g.root_diameter_mm < g.outer_diameter_mm,
        f("root_diameter_mm"),
        format!(
            "the root diameter {} mm must be below the outer diameter {} mm",
            g.root_diameter_mm, g.outer_diameter_mm
        ),
    )?;
    check(
        g.bore_diameter_mm < g.root_diameter_mm,
        f("bore_diameter_mm"),
        format!(
            "the bore diameter {} mm is at or above the root diameter {} mm: no rim is left \
             under the teeth",
            g.bore_diameter_mm, g.root_diameter_mm
        ),
    )?;
    let density = g.density_kg_m3.unwrap_or(crate::gear::STEEL_DENSITY);
    let (disc_mass, disc_inertia) = crate::gear::solid_disc(
        g.module_mm * MM * g.teeth as f64 / 2.0,
        g.bore_diameter_mm * MM / 2.0,
        g.face_width_mm * MM,
        density,
    );
    let estimate = (g.mass_kg.is_none() || g.inertia_kg_m2.is_none()).then_some(MassEstimate {
        mass: g.mass_kg.is_none(),
        inertia: g.inertia_kg_m2.is_none(),
        density,
    });
    check(
        estimate.is_some() || g.density_kg_m3.is_none(),
        f("density_kg_m3"),
        "is used only when mass_kg or inertia_kg_m2 is left out; both are given",
    )?;
    let data = GearData {
        teeth: g.teeth,
        module: g.module_mm * MM,
        pressure_angle: g.pressure_angle_deg.to_radians(),
        profile_shift: g.profile_shift_mm * MM,
        thickness_allowance: allowance * UM,
        face_width: g.face_width_mm * MM,
        hob_tip_radius: g.hob_tip_radius_mm * MM,
        tip_radius: g.outer_diameter_mm * MM / 2.0,
        root_radius: g.root_diameter_mm * MM / 2.0,
        bore_radius: g.bore_diameter_mm * MM / 2.0,
        mass: g.mass_kg.unwrap_or(disc_mass),
        inertia: g.inertia_kg_m2.unwrap_or(disc_inertia),
        youngs_modulus: g.youngs_modulus_mpa * 1e6,
        poisson_ratio: g.poisson_ratio,
    };
    Ok((data, estimate))
}

/// The field of the study that a pair error is about.
fn pair_error_field(e: &PairError) -> String {
    let other = |which: &str| if which == "pinion" { "gear" } else { "pinion" };
    match e {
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
        PairError::Interference { which, .. } => format!("pair.{}.outer_diameter_mm", other(which)),
        // The tip of `which` touches the mate's root or fillet.
        PairError::TipClearance { which, .. } | PairError::TipFilletInterference { which, .. } => {
            format!("pair.{which}.outer_diameter_mm")
        }
    }
}

/// The pair with the drawing's backlash, and how the gears' masses were obtained.
fn pair(raw: &RawPair, warnings: &mut Vec<Warning>) -> Result<(Pair, [Option<MassEstimate>; 2])> {
    let (mut pinion, pinion_mass) = gear_data(&raw.pinion, "pinion", warnings)?;
    let (mut gear, gear_mass) = gear_data(&raw.gear, "gear", warnings)?;
    positive(raw.center_distance_mm, "pair.center_distance_mm")?;
    let a = raw.center_distance_mm * MM;
    let build = |p: GearData, g: GearData| {
        Pair::new(p, g, a).map_err(|e| StudyError::invalid(pair_error_field(&e), e.to_string()))
    };
    let mut built = build(pinion, gear)?;
    if let Some(j) = raw.normal_backlash_um {
        let field = "pair.normal_backlash_um";
        check(
            raw.pinion.thickness_allowance_um.is_none()
                && raw.gear.thickness_allowance_um.is_none(),
            field,
            "give either the pair's normal backlash or the gears' thickness_allowance_um, not both",
        )?;
        let open = built.backlash_loa / UM;
        check(
            j.is_finite() && j >= open - 1e-9,
            field,
            format!(
                "{j} µm is below the {open:.3} µm that the center distance alone opens; give at \
                 least that, or leave the key out"
            ),
        )?;
        // Thinning both teeth by A_s opens j_bn by 2 A_s cos α (see `gear::tooth`).
        let allowance = (j - open) * UM / (2.0 * pinion.pressure_angle.cos());
        pinion.thickness_allowance = allowance;
        gear.thickness_allowance = allowance;
        built = build(pinion, gear)?;
    }
    Ok((built, [pinion_mass, gear_mass]))
}

fn loads(
    raw: &[RawLoad],
    pair: &RawPair,
    slope: f64,
    warnings: &mut Vec<Warning>,
) -> Result<Vec<Load>> {
    let shared = pair.misalignment_um.unwrap_or(0.0);
    if pair.misalignment_um.is_some() {
        misalignment(shared, slope, "pair.misalignment_um", warnings)?;
    }
    check(!raw.is_empty(), "loads", "at least one load is needed")?;
    ranges::count("loads", raw.len(), 1, ranges::MAX_ENTRIES)?;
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
            ranges::check(
                "loads[*].torque_nm",
                &format!("loads[{i}].torque_nm"),
                l.torque_nm,
                warnings,
            )?;
            let tilt = match l.misalignment_um {
                Some(v) => {
                    misalignment(v, slope, &format!("loads[{i}].misalignment_um"), warnings)?
                }
                None => shared * UM,
            };
            Ok(Load {
                name: l.name.clone(),
                torque: l.torque_nm,
                misalignment: tilt,
            })
        })
        .collect()
}

/// The lead modification and helix slope deviation of gear `which` (pinion or gear) over the
/// pair's loaded face width, each key checked by name.
fn lead(
    g: &RawGear,
    which: &str,
    pair: &Pair,
    warnings: &mut Vec<Warning>,
) -> Result<crate::gear::LeadModification> {
    let f = |name: &str| format!("pair.{which}.{name}");
    let crowning = g.lead_crowning_um.unwrap_or(0.0);
    check(
        crowning.is_finite() && crowning >= 0.0,
        f("lead_crowning_um"),
        format!("must be zero or positive (material removed at the ends), got {crowning}"),
    )?;
    if g.lead_crowning_um.is_some() {
        ranges::check(
            "pair.*.lead_crowning_um",
            &f("lead_crowning_um"),
            crowning,
            warnings,
        )?;
    }
    let slope = g.f_hb_um.unwrap_or(0.0);
    if g.f_hb_um.is_some() {
        ranges::check("pair.*.f_hb_um", &f("f_hb_um"), slope, warnings)?;
    }
    let face_width = pair.gears[0]
        .data
        .face_width
        .min(pair.gears[1].data.face_width);
    let mut ends = [crate::gear::EndRelief::default(); 2];
    if let Some(raw) = &g.end_relief {
        for ((end, given), name) in ends
            .iter_mut()
            .zip([&raw.first, &raw.second])
            .zip(["first", "second"])
        {
            let Some(e) = given else { continue };
            let key = |k: &str| f(&format!("end_relief.{name}.{k}"));
            positive(e.length_mm, &key("length_mm"))?;
            check(
                e.length_mm * MM <= face_width,
                key("length_mm"),
                format!(
                    "{} mm is longer than the loaded face width {} mm",
                    e.length_mm,
                    face_width / MM
                ),
            )?;
            check(
                e.magnitude_um.is_finite() && e.magnitude_um >= 0.0,
                key("magnitude_um"),
                format!("must be zero or positive, got {}", e.magnitude_um),
            )?;
            ranges::check(
                "pair.*.end_relief.*.magnitude_um",
                &key("magnitude_um"),
                e.magnitude_um,
                warnings,
            )?;
            *end = crate::gear::EndRelief {
                length: e.length_mm * MM,
                magnitude: e.magnitude_um * UM,
                shape: e.shape,
            };
        }
    }
    let lead = crate::gear::LeadModification {
        crowning: crowning * UM,
        ends,
        slope_deviation: slope * UM,
    };
    lead.check(face_width)
        .map_err(|reason| StudyError::invalid(f("end_relief"), reason))?;
    Ok(lead)
}

/// A misalignment f_ma of `v` µm at `field` in m, checked against its range and, with the
/// gears' helix slope deviations `slope` (m), against the contact search distance: the net
/// tilt must stay within it (see the range's reason).
fn misalignment(v: f64, slope: f64, field: &str, warnings: &mut Vec<Warning>) -> Result<f64> {
    let key = "pair.misalignment_um, loads[*].misalignment_um, *.misalignments_um[*]";
    ranges::check(key, field, v, warnings)?;
    let tilt = v * UM + slope;
    let limit = crate::contact::DEFAULT_MAX_SEPARATION;
    check(
        tilt.abs() <= limit,
        field,
        format!(
            "the net tilt f_ma + f_Hβ1 + f_Hβ2 = {:.3} µm exceeds the contact search distance \
             {:.0} µm: the open end of the face would stand farther from its mate than any \
             flank the contact model looks for",
            tilt / UM,
            limit / UM
        ),
    )?;
    Ok(v * UM)
}

/// The misalignments (µm) of an objective or a case at `field`, in m.
fn misalignment_list(
    raw: &[f64],
    slope: f64,
    field: &str,
    warnings: &mut Vec<Warning>,
) -> Result<Vec<f64>> {
    check(!raw.is_empty(), field, "give at least one misalignment")?;
    ranges::count(field, raw.len(), 1, MAX_MISALIGNMENTS)?;
    let mut seen = BTreeSet::new();
    raw.iter()
        .enumerate()
        .map(|(i, &v)| {
            let f = format!("{field}[{i}]");
            check(
                seen.insert(v.to_bits()),
                &f,
                format!("{v} µm is given twice"),
            )?;
            misalignment(v, slope, &f, warnings)
        })
        .collect()
}

/// Most misalignments of one list: each is a slice-model solve per load.
pub const MAX_MISALIGNMENTS: usize = 100;

/// Largest diameter of a gear (mm): 1000 teeth of module 100.
const MAX_DIAMETER_MM: f64 = 1.0e5;

/// Checks each load's intensity s = w/(E·m) (see [`ranges`]) against the range the models
/// are valid for, naming the load.
fn load_intensity(pair: &Pair, loads: &[Load], warnings: &mut Vec<Warning>) -> Result<()> {
    let [p, g] = [&pair.gears[0].data, &pair.gears[1].data];
    let base_radius = p.module * p.teeth as f64 * p.pressure_angle.cos() / 2.0;
    let width = p.face_width.min(g.face_width);
    let modulus = p.youngs_modulus.min(g.youngs_modulus);
    for (i, l) in loads.iter().enumerate() {
        let s = l.torque / (base_radius * width) / (modulus * p.module);
        ranges::check(
            "load intensity s = w/(E·m)",
            &format!(
                "loads[{i}].torque_nm ({} N m: load intensity s = {s:.3e})",
                l.torque
            ),
            s,
            warnings,
        )?;
    }
    Ok(())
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

fn relief_box(raw: &RawReliefBoxes, pair: &Pair, warnings: &mut Vec<Warning>) -> Result<ReliefBox> {
    let mut one = |i: usize, which: &str, b: &RawReliefBox| -> Result<GearReliefBox> {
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
            tip_shape: b.tip_shape,
            root_shape: b.root_shape,
            lead_crowning: b
                .lead_crowning
                .as_ref()
                .map(|r| {
                    let bounds = mag(r, "lead_crowning")?;
                    ranges::check(
                        "pair.*.lead_crowning_um",
                        &f("lead_crowning.max_um"),
                        r.max_um,
                        warnings,
                    )?;
                    Ok(bounds)
                })
                .transpose()?,
        })
    };
    Ok(ReliefBox {
        gears: [one(0, "pinion", &raw.pinion)?, one(1, "gear", &raw.gear)?],
    })
}

/// Most positions per mesh cycle (a contact analysis each): the STE converges by 15.
pub const MAX_POSITIONS: usize = 1001;

/// Most slices across the face: each position's complementarity problem has (pairs × slices)
/// unknowns and a dense matrix of their square.
pub const MAX_FACE_SLICES: usize = 200;

/// Teeth in an FE model beyond which the tables hold no more tooth offsets (4 loaded pairs).
const MAX_SECTOR_TEETH: usize = 7;

fn ste(
    raw: &RawSte,
    pair: &Pair,
    loaded: &crate::gear::LoadedContact,
    warnings: &mut Vec<Warning>,
) -> Result<SteSettings> {
    check(
        (3..=MAX_POSITIONS).contains(&raw.positions),
        "ste.positions",
        format!("must lie in 3..={MAX_POSITIONS}, got {}", raw.positions),
    )?;
    let needed = loaded.sector_teeth();
    let why = format!(
        "the load-extended contact ratio {:.3} (contact ratio {:.3} at {} N m) puts up to {} \
         tooth pairs in contact at once",
        loaded.ratio,
        pair.contact_ratio,
        loaded.torque,
        loaded.pairs()
    );
    let uses_fe = raw.compliance == crate::fe::ComplianceModel::FiniteElement
        || raw.reference_compliance == Some(crate::fe::ComplianceModel::FiniteElement);
    let sector_teeth = match raw.sector_teeth {
        Some(n) => {
            check(
                (3..=15).contains(&n) && n % 2 == 1,
                "ste.sector_teeth",
                format!("must be odd, 3 to 15, got {n}"),
            )?;
            if n < needed && uses_fe {
                warnings.push(Warning {
                    field: "ste.sector_teeth".into(),
                    message: format!(
                        "{n} teeth are modelled, but {why}, which needs {needed} to couple every \
                         loaded pair to every other: the STE comes out too stiff where the most \
                         pairs share the load (leave the key out for {needed})"
                    ),
                });
            }
            n
        }
        None => {
            check(
                needed <= MAX_SECTOR_TEETH,
                "ste.sector_teeth",
                format!(
                    "{why}; the model couples at most {} pairs ({MAX_SECTOR_TEETH} teeth)",
                    MAX_SECTOR_TEETH.div_ceil(2)
                ),
            )?;
            needed
        }
    };
    let fewest = pair
        .gears
        .iter()
        .map(|g| g.teeth() as usize)
        .min()
        .unwrap_or(0);
    check(
        sector_teeth <= fewest,
        "ste.sector_teeth",
        format!("{sector_teeth} teeth are more than the {fewest} of the smaller gear"),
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
        sector_teeth,
        flank_points: raw.flank_points,
    };
    ranges::count("ste.face_slices", raw.face_slices, 1, MAX_FACE_SLICES)?;
    let coupling = match raw.face_coupling {
        RawFaceCoupling::Independent => crate::contact::FaceCoupling::Independent,
        RawFaceCoupling::Pasternak { length_mm } => {
            check(
                length_mm.is_finite() && length_mm >= 0.0,
                "ste.face_coupling.length_mm",
                format!("must be zero or positive, got {length_mm}"),
            )?;
            crate::contact::FaceCoupling::Pasternak {
                length: length_mm * MM,
            }
        }
        RawFaceCoupling::Influence { length_mm: None } => {
            crate::contact::FaceCoupling::influence_for_module(pair.gears[0].data.module)
        }
        RawFaceCoupling::Influence {
            length_mm: Some(length_mm),
        } => {
            check(
                length_mm.is_finite() && length_mm > 0.0,
                "ste.face_coupling.length_mm",
                format!("must be positive, got {length_mm}"),
            )?;
            crate::contact::FaceCoupling::Influence {
                length: length_mm * MM,
            }
        }
    };
    Ok(SteSettings {
        positions: raw.positions,
        face: crate::contact::FaceModel {
            slices: raw.face_slices,
            coupling,
        },
        fe,
        reference: raw
            .reference_compliance
            .map(|model| crate::fe::FeSettings { model, ..fe }),
    })
}

/// A settings error of the dynamics, under the study field `field`.
fn dynamics_error(e: crate::dynamics::DynamicsError, field: &str) -> StudyError {
    match e {
        crate::dynamics::DynamicsError::InvalidSettings { field: f, reason } => {
            StudyError::invalid(format!("{field}.{f}"), reason)
        }
        other => StudyError::invalid(field, other.to_string()),
    }
}

/// Most speeds of a sweep (a time integration each): the paper's sweeps have 200.
pub const MAX_SPEEDS: usize = 10_000;

fn sweep_settings(
    settings: crate::dynamics::SweepSettings,
    field: &str,
    warnings: &mut Vec<Warning>,
) -> Result<crate::dynamics::SweepSettings> {
    check(
        settings.speeds <= MAX_SPEEDS,
        format!("{field}.speeds"),
        format!("must lie in 1..={MAX_SPEEDS}, got {}", settings.speeds),
    )?;
    for (key, v, max) in [
        ("max_periods", settings.max_periods as u64, 100_000),
        ("max_subharmonic", settings.max_subharmonic as u64, 64),
        ("record_periods", settings.record_periods as u64, 1000),
        ("max_steps", settings.max_steps, ranges::MAX_STEPS),
    ] {
        ranges::count_u64(&format!("{field}.{key}"), v, max)?;
    }
    settings.validate().map_err(|e| dynamics_error(e, field))?;
    let speed = "dynamics.sweep.rpm_min, rpm_max";
    ranges::check(
        speed,
        &format!("{field}.rpm_min"),
        settings.rpm_min,
        warnings,
    )?;
    ranges::check(
        speed,
        &format!("{field}.rpm_max"),
        settings.rpm_max,
        warnings,
    )?;
    if let crate::dynamics::Initial::Perturbed { x_bar, v_bar } = settings.initial {
        for (key, v) in [("x_bar", x_bar), ("v_bar", v_bar)] {
            ranges::check(
                &format!("dynamics.sweep.initial.{key}"),
                &format!("{field}.initial.{key}"),
                v,
                warnings,
            )?;
        }
    }
    Ok(settings)
}

fn frf_settings(
    settings: crate::dynamics::continuation::FrfSettings,
    field: &str,
) -> Result<crate::dynamics::continuation::FrfSettings> {
    for (key, v, max) in [
        ("max_steps", settings.max_steps, ranges::MAX_STEPS),
        ("newton_iterations", settings.newton_iterations as u64, 1000),
        ("max_period", settings.max_period as u64, 64),
        ("max_switch_period", settings.max_switch_period as u64, 64),
        ("max_points", settings.max_points as u64, 100_000),
    ] {
        ranges::count_u64(&format!("{field}.{key}"), v, max)?;
    }
    settings.validate().map_err(|e| dynamics_error(e, field))?;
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

fn dynamics(raw: &RawDynamics, warnings: &mut Vec<Warning>) -> Result<DynamicsSettings> {
    check(
        raw.damping_ratio > 0.0 && raw.damping_ratio < 1.0,
        "dynamics.damping_ratio",
        format!("must lie in (0, 1), got {}", raw.damping_ratio),
    )?;
    ranges::check(
        "dynamics.damping_ratio",
        "dynamics.damping_ratio",
        raw.damping_ratio,
        warnings,
    )?;
    positive(raw.lambda_per_m, "dynamics.lambda_per_m")?;
    Ok(DynamicsSettings {
        damping_ratio: raw.damping_ratio,
        lambda: raw.lambda_per_m,
        sweep: sweep_settings(raw.sweep, "dynamics.sweep", warnings)?,
        frf: frf_settings(raw.frf, "dynamics.frf")?,
    })
}

/// `base` with the keys of `changes` replaced.
fn patched_sweep(
    base: &crate::dynamics::SweepSettings,
    changes: &serde_yaml::Mapping,
    field: &str,
    warnings: &mut Vec<Warning>,
) -> Result<crate::dynamics::SweepSettings> {
    let mut value = serde_yaml::to_value(base).expect("sweep settings serialize");
    let map = value.as_mapping_mut().expect("settings are a mapping");
    for (k, v) in changes {
        map.insert(k.clone(), v.clone());
    }
    let settings =
        serde_yaml::from_value(value).map_err(|e| StudyError::invalid(field, e.to_string()))?;
    sweep_settings(settings, field, warnings)
}

/// Refuses a list that names the same thing twice: a load counted twice in a mean, a case
/// benchmarked twice, an optimizer compared with itself.
fn no_repeats<'a>(names: impl IntoIterator<Item = &'a String>, field: &str) -> Result<()> {
    let mut seen = BTreeSet::new();
    for n in names {
        check(seen.insert(n), field, format!("`{n}` is named twice"))?;
    }
    Ok(())
}

fn load_indices(names: &[String], loads: &[Load], field: &str) -> Result<Vec<usize>> {
    check(!names.is_empty(), field, "at least one load is needed")?;
    no_repeats(names, field)?;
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
    (max_harmonics, slope): (usize, f64),
    dynamics: &DynamicsSettings,
    warnings: &mut Vec<Warning>,
) -> Result<BTreeMap<String, Objective>> {
    let sweep = &dynamics.sweep;
    raw.iter()
        .map(|(name, o)| {
            let f = |k: &str| format!("objectives.{name}.{k}");
            identifier(name, &format!("objectives.{name}"))?;
            // An objective of another kind never reads its harmonics, but the evaluator that
            // computes every measure at once needs a count the positions resolve.
            let harmonics = match o.kind {
                RawObjectiveKind::SteHarmonicMean => {
                    o.harmonics.unwrap_or(DEFAULT_OBJECTIVE_HARMONICS)
                }
                _ => DEFAULT_OBJECTIVE_HARMONICS.min(max_harmonics),
            };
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
                RawObjectiveKind::DteRmsMean
                    | RawObjectiveKind::DteRmsWorstStable
                    | RawObjectiveKind::DynamicFactorMean
            );
            check(
                o.sweep.is_none() || dynamic,
                f("sweep"),
                "only `dte_rms_mean`, `dte_rms_worst_stable` and `dynamic_factor_mean` take a sweep",
            )?;
            check(
                o.frf.is_none() || o.kind == RawObjectiveKind::DteRmsWorstStable,
                f("frf"),
                "only `dte_rms_worst_stable` takes a frequency response",
            )?;
            let sweep = match &o.sweep {
                Some(changes) => patched_sweep(sweep, changes, &f("sweep"), warnings)?,
                None => *sweep,
            };
            let frf = match &o.frf {
                Some(changes) => patched_frf(&dynamics.frf, changes, &f("frf"))?,
                None => dynamics.frf,
            };
            let quantile = o
                .quantile
                .as_ref()
                .map(|q| {
                    check(
                        q.q > 0.0 && q.q < 1.0,
                        f("quantile.q"),
                        format!("must lie in (0, 1), got {}", q.q),
                    )?;
                    check(
                        o.kind != RawObjectiveKind::DteRmsWorstStable,
                        f("quantile"),
                        "is not offered for dte_rms_worst_stable (a frequency response per \
                         sample and design)"
                            .to_string(),
                    )?;
                    check(
                        !matches!(
                            o.kind,
                            RawObjectiveKind::RootStressMax
                                | RawObjectiveKind::ContactStressMax
                                | RawObjectiveKind::DynamicFactorMean
                        ),
                        f("quantile"),
                        format!("is not offered for {}", o.kind.key()),
                    )?;
                    ranges::count(&f("quantile.samples"), q.samples, 2, ranges::MAX_SAMPLES)?;
                    Ok(Quantile {
                        q: q.q,
                        samples: q.samples,
                    })
                })
                .transpose()?;
            let title = o.title.clone().unwrap_or_else(|| {
                let measure = match o.kind {
                    RawObjectiveKind::StePeakToPeak => "STE peak-to-peak",
                    RawObjectiveKind::SteHarmonicMean => "mean STE harmonic amplitude",
                    RawObjectiveKind::DteRmsMean => "speed-averaged DTE RMS",
                    RawObjectiveKind::DteRmsWorstStable => {
                        "speed-averaged largest DTE RMS of the stable responses"
                    }
                    RawObjectiveKind::RootStressMax => "largest root stress of both gears",
                    RawObjectiveKind::ContactStressMax => "largest contact stress",
                    RawObjectiveKind::DynamicFactorMean => "speed-averaged dynamic factor K_v",
                };
                match &quantile {
                    Some(q) => format!("{} of the {measure}", q.label()),
                    None => measure.to_string(),
                }
            });
            Ok((
                name.clone(),
                Objective {
                    name: name.clone(),
                    title,
                    kind: o.kind,
                    loads: load_indices(&o.loads, loads, &f("loads"))?,
                    misalignments: o
                        .misalignments_um
                        .as_ref()
                        .map(|m| misalignment_list(m, slope, &f("misalignments_um"), warnings))
                        .transpose()?,
                    harmonics,
                    sweep,
                    frf,
                    quantile,
                },
            ))
        })
        .collect()
}

fn optimizers(raw: &BTreeMap<String, Optimizer>) -> Result<BTreeMap<String, Optimizer>> {
    raw.iter()
        .map(|(name, o)| {
            identifier(name, &format!("optimizers.{name}"))?;
            let (field, evaluations) = match o {
                Optimizer::Ga(g) => (
                    "n_pop × (n_iter + 1)",
                    g.n_pop.saturating_mul(g.n_iter.saturating_add(1)),
                ),
                Optimizer::Cmaes(c) => ("max_evaluations", c.max_evaluations),
                Optimizer::De(d) => ("max_evaluations", d.max_evaluations.max(d.population)),
            };
            ranges::count(
                &format!("optimizers.{name}.{field}"),
                evaluations,
                1,
                ranges::MAX_EVALUATIONS,
            )?;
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

fn tolerance(
    raw: &RawTolerance,
    max_harmonics: usize,
    warnings: &mut Vec<Warning>,
) -> Result<ToleranceSettings> {
    for (v, key) in [
        (raw.involute_band_um, "tolerance.involute_band_um"),
        (raw.relief_band_um, "tolerance.relief_band_um"),
    ] {
        positive(v, key)?;
        ranges::check(key, key, v, warnings)?;
    }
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
    ranges::count("tolerance.samples", samples, 1, ranges::MAX_SAMPLES)?;
    let mut tilt = |v: Option<f64>, key: &str| -> Result<f64> {
        let v = v.unwrap_or(0.0);
        ranges::check("tolerance.f_hb_um, tolerance.f_ma_um", key, v, warnings)?;
        Ok(v * UM)
    };
    let f_hb = tilt(raw.f_hb_um, "tolerance.f_hb_um")?;
    let f_ma = tilt(raw.f_ma_um, "tolerance.f_ma_um")?;
    Ok(ToleranceSettings {
        f_hb,
        f_ma,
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
    let mut relief = boxes.relief(&params);
    for (r, raw) in relief.iter_mut().zip([&raw.pinion, &raw.gear]) {
        r.tip_shape = raw.tip_shape.unwrap_or(r.tip_shape);
        r.root_shape = raw.root_shape.unwrap_or(r.root_shape);
    }
    Ok(relief)
}

fn cases(
    raw: &RawStudy,
    (loads, slope): (&[Load], f64),
    boxes: &ReliefBox,
    objectives: &BTreeMap<String, Objective>,
    optimizers: &BTreeMap<String, Optimizer>,
    warnings: &mut Vec<Warning>,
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
                no_repeats(
                    std::iter::once(&o.optimizer).chain(&o.compare),
                    &f("optimize.compare"),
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
                check(
                    !o.lead || boxes.gears.iter().any(|b| b.lead_crowning.is_some()),
                    f("optimize.lead"),
                    "no gear's relief box gives a `lead_crowning` range to optimize",
                )?;
                CaseProfile::Optimize {
                    objective: o.objective.clone(),
                    optimizer: o.optimizer.clone(),
                    compare: o.compare.clone(),
                    tip_only: o.tip_only,
                    lead: o.lead,
                    constraints: o
                        .constraints
                        .iter()
                        .enumerate()
                        .map(|(i, c)| {
                            constraint(c, name, raw, &f(&format!("optimize.constraints[{i}]")))
                        })
                        .collect::<Result<_>>()?,
                }
            }
        };
        out.push(Case {
            name: name.clone(),
            title: c.title.clone().unwrap_or_else(|| format!("Case {name}")),
            profile,
            loads: load_indices(&c.loads, loads, &f("loads"))?,
            misalignments: match &c.misalignments_um {
                Some(m) => misalignment_list(m, slope, &f("misalignments_um"), warnings)?,
                None => Vec::new(),
            },
            sweep: c.sweep,
            continuation: c.continuation,
            frf: c.frf,
            monte_carlo: c.monte_carlo,
        });
    }
    execution_order(out)
}

fn benchmark(
    raw: &RawBenchmark,
    cases: &[Case],
    optimizers: &BTreeMap<String, Optimizer>,
) -> Result<Benchmark> {
    check(
        !raw.cases.is_empty(),
        "benchmark.cases",
        "name at least one case",
    )?;
    no_repeats(&raw.cases, "benchmark.cases")?;
    no_repeats(&raw.optimizers, "benchmark.optimizers")?;
    for name in &raw.cases {
        check(
            cases
                .iter()
                .any(|c| &c.name == name && matches!(c.profile, CaseProfile::Optimize { .. })),
            "benchmark.cases",
            format!("`{name}` is not an optimized case of this study"),
        )?;
    }
    check(
        !raw.optimizers.is_empty(),
        "benchmark.optimizers",
        "name at least one optimizer",
    )?;
    ranges::count("benchmark.seeds", raw.seeds, 2, 1000)?;
    for (i, &b) in raw.budgets.iter().enumerate() {
        ranges::count(
            &format!("benchmark.budgets[{i}]"),
            b,
            1,
            ranges::MAX_EVALUATIONS,
        )?;
    }
    check(
        !raw.budgets.is_empty(),
        "benchmark.budgets",
        "give at least one budget",
    )?;
    for name in &raw.optimizers {
        let method = optimizers.get(name).ok_or_else(|| {
            StudyError::invalid(
                "benchmark.optimizers",
                format!(
                    "unknown optimizer `{name}`; the study's optimizers are {:?}",
                    optimizers.keys().collect::<Vec<_>>()
                ),
            )
        })?;
        for &budget in &raw.budgets {
            method
                .with_budget(budget)
                .validate(PARAMETER_NAMES.len())
                .map_err(|e| {
                    StudyError::invalid(
                        "benchmark.budgets",
                        format!("{budget} does not fit optimizer `{name}`: {e}"),
                    )
                })?;
        }
    }
    Ok(Benchmark {
        cases: raw.cases.clone(),
        optimizers: raw.optimizers.clone(),
        seeds: raw.seeds,
        budgets: raw.budgets.clone(),
    })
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

/// A constraint of case `case`'s optimization, at `field`: one limit key, in the measure's unit,
/// a limit case that is another case of the study.
fn constraint(c: &RawConstraint, case: &str, raw: &RawStudy, field: &str) -> Result<Constraint> {
    let unit_key = match c.measure.unit() {
        "MPa" => "at_most_mpa",
        "µm" => "at_most_um",
        _ => "at_most",
    };
    let given: Vec<&str> = [
        ("at_most", c.at_most.is_some()),
        ("at_most_mpa", c.at_most_mpa.is_some()),
        ("at_most_um", c.at_most_um.is_some()),
    ]
    .iter()
    .filter(|(_, g)| *g)
    .map(|(k, _)| *k)
    .collect();
    check(
        given.len() == 1,
        field.to_string(),
        format!("give exactly one of `at_most: case NAME` or `{unit_key}`, got {given:?}"),
    )?;
    let number = |key: &str, v: f64| -> Result<Limit> {
        check(
            key == unit_key,
            format!("{field}.{key}"),
            format!(
                "{} is measured {}; write the limit as `{unit_key}`",
                c.measure.key(),
                match c.measure.unit() {
                    "" => "without a unit".to_string(),
                    u => format!("in {u}"),
                }
            ),
        )?;
        check(
            v.is_finite() && v > 0.0,
            format!("{field}.{key}"),
            format!("must be a positive number, got {v}"),
        )?;
        Ok(Limit::Value(v))
    };
    let limit = match (&c.at_most, c.at_most_mpa, c.at_most_um) {
        (Some(RawLimit::Case(text)), _, _) => {
            let other = text.strip_prefix("case ").map(str::trim).unwrap_or("");
            check(
                raw.cases.contains_key(other) && other != case,
                format!("{field}.at_most"),
                format!("`{text}`: write `case NAME` with NAME another case of this study"),
            )?;
            Limit::Case(other.to_string())
        }
        (Some(RawLimit::Value(v)), _, _) => number("at_most", *v)?,
        (None, Some(v), _) => number("at_most_mpa", v)?,
        (None, None, Some(v)) => number("at_most_um", v)?,
        (None, None, None) => unreachable!("exactly one limit was checked"),
    };
    Ok(Constraint {
        measure: c.measure,
        limit,
    })
}

/// Orders cases so that a case runs after the one it takes modifications from and after the
/// cases its constraints are bounded by; otherwise by name.
fn execution_order(mut pending: Vec<Case>) -> Result<Vec<Case>> {
    let mut done: Vec<Case> = Vec::with_capacity(pending.len());
    while !pending.is_empty() {
        let ran = |other: &String| done.iter().any(|d| &d.name == other);
        let ready = pending.iter().position(|c| match &c.profile {
            CaseProfile::FromCase(other) => ran(other),
            CaseProfile::Optimize { constraints, .. } => {
                constraints.iter().all(|k| match &k.limit {
                    Limit::Case(other) => ran(other),
                    Limit::Value(_) => true,
                })
            }
            _ => true,
        });
        match ready {
            Some(i) => done.push(pending.remove(i)),
            None => {
                let field = match pending[0].profile {
                    CaseProfile::FromCase(_) => "modifications.from_case",
                    _ => "optimize.constraints",
                };
                return Err(StudyError::invalid(
                    format!("cases.{}.{field}", pending[0].name),
                    "the cases take their modifications or constraint limits from each other \
                     in a cycle",
                ));
            }
        }
    }
    Ok(done)
}
