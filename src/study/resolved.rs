//! The study as resolved: the raw study after `extends`, with every default the file left out
//! written in, in the file's keys and units.
//!
//! Why: an archive must say exactly what ran, even after a default changes in a later version.
//! serde fills the defaults of plain fields while parsing ([`super::raw`]); the optional ones
//! (`title`, an objective's `harmonics`, the tolerance's `samples` …) are resolved in
//! validation, so they are copied back here from the validated [`Study`]. Fields that stay
//! `null` mean "none" or "not for this kind": no reference compliance, the built-in templates,
//! the one of a case's `modifications` and `optimize` it does not use, an objective's
//! `harmonics` or `sweep` where its kind takes none, the `quantile` of an objective that is not
//! robust, CMA-ES's `lambda`, whose default
//! depends on how many parameters a case frees (8, or 4 with `tip_only`), the pair's normal
//! backlash where the gears' thickness allowances are written (and those where it is), a
//! gear's density where its mass and inertia are given, a gear's end relief where it has none,
//! a relief box's lead-crowning range where no case optimizes the lead, an objective's
//! misalignments where it takes its loads' own, and a case's where it asks for none.

use super::raw::{
    RawFaceCoupling, RawLandmark, RawModifications, RawObjectiveKind, RawRollBound, RawStudy,
};
use super::{CaseProfile, Study};

/// `raw` with every default filled in from the validated `study`.
pub(super) fn with_defaults(raw: &RawStudy, study: &Study) -> RawStudy {
    let mut r = raw.clone();
    r.title.get_or_insert_with(|| study.title.clone());
    // Backlash: the thickness allowances, unless the pair's normal backlash stands for them.
    let given_backlash = r.pair.normal_backlash_um.is_some();
    for ((g, gear), estimate) in [&mut r.pair.pinion, &mut r.pair.gear]
        .into_iter()
        .zip(&study.pair.gears)
        .zip(&study.mass_estimates)
    {
        if !given_backlash {
            g.thickness_allowance_um
                .get_or_insert(gear.data.thickness_allowance * 1e6);
        }
        // The density stands only where a mass or an inertia is computed from it.
        if let Some(e) = estimate {
            g.density_kg_m3.get_or_insert(e.density);
        }
    }
    r.pair.misalignment_um.get_or_insert(0.0);
    for (g, lead) in [&mut r.pair.pinion, &mut r.pair.gear]
        .into_iter()
        .zip(&study.leads)
    {
        g.lead_crowning_um.get_or_insert(lead.crowning * 1e6);
        g.f_hb_um.get_or_insert(lead.slope_deviation * 1e6);
    }
    for (l, load) in r.loads.iter_mut().zip(&study.loads) {
        l.misalignment_um.get_or_insert(load.misalignment * 1e6);
    }
    r.ste.sector_teeth.get_or_insert(study.ste.fe.sector_teeth);
    if let (
        RawFaceCoupling::Influence { length_mm },
        crate::contact::FaceCoupling::Influence { length },
    ) = (&mut r.ste.face_coupling, study.ste.face.coupling)
    {
        length_mm.get_or_insert(length * 1e3);
    }
    for b in [&mut r.relief_box.pinion, &mut r.relief_box.gear] {
        b.root_end_roll_deg
            .get_or_insert(RawRollBound::Landmark(RawLandmark::Tif));
    }
    for (name, o) in &mut r.objectives {
        let Some(v) = study.objectives.get(name) else {
            continue;
        };
        o.title.get_or_insert_with(|| v.title.clone());
        match o.kind {
            RawObjectiveKind::SteHarmonicMean => {
                o.harmonics.get_or_insert(v.harmonics);
            }
            RawObjectiveKind::DteRmsMean | RawObjectiveKind::DynamicFactorMean => {
                // The whole sweep, not the changes: `dynamics.sweep` may change later.
                if let Ok(serde_yaml::Value::Mapping(m)) = serde_yaml::to_value(v.sweep) {
                    o.sweep = Some(m);
                }
            }
            RawObjectiveKind::DteRmsWorstStable => {
                if let Ok(serde_yaml::Value::Mapping(m)) = serde_yaml::to_value(v.sweep) {
                    o.sweep = Some(m);
                }
                if let Ok(serde_yaml::Value::Mapping(m)) = serde_yaml::to_value(v.frf) {
                    o.frf = Some(m);
                }
            }
            RawObjectiveKind::StePeakToPeak
            | RawObjectiveKind::RootStressMax
            | RawObjectiveKind::ContactStressMax => {}
        }
    }
    if let (Some(t), Some(v)) = (&mut r.tolerance, &study.tolerance) {
        t.band_sigmas.get_or_insert(v.band_sigmas);
        t.profile_points.get_or_insert(v.profile_points);
        t.harmonics.get_or_insert(v.harmonics);
        t.samples.get_or_insert(v.samples);
        t.f_hb_um.get_or_insert(v.f_hb * 1e6);
        t.f_ma_um.get_or_insert(v.f_ma * 1e6);
    }
    for (name, c) in &mut r.cases {
        if let Some(v) = study.case(name) {
            c.title.get_or_insert_with(|| v.title.clone());
            // A fixed relief's ramp forms default to the relief box's.
            if let (Some(RawModifications::Fixed(f)), CaseProfile::Fixed(relief)) =
                (&mut c.modifications, &v.profile)
            {
                for (raw, relief) in [&mut f.pinion, &mut f.gear].into_iter().zip(relief) {
                    raw.tip_shape.get_or_insert(relief.tip_shape);
                    raw.root_shape.get_or_insert(relief.root_shape);
                }
            }
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use super::super::{load_with_source, parse, resolved_text};
    use std::path::Path;

    /// Paths of the nulls in a YAML tree.
    fn nulls(v: &serde_yaml::Value, path: String, out: &mut Vec<String>) {
        match v {
            serde_yaml::Value::Null => out.push(path),
            serde_yaml::Value::Mapping(m) => {
                for (k, x) in m {
                    let k = k.as_str().unwrap_or("?");
                    nulls(x, format!("{path}.{k}"), out);
                }
            }
            serde_yaml::Value::Sequence(s) => {
                for (i, x) in s.iter().enumerate() {
                    nulls(x, format!("{path}[{i}]"), out);
                }
            }
            _ => {}
        }
    }

    /// The study but its source hash.
    fn content(s: &super::Study) -> serde_json::Value {
        let mut v = serde_json::to_value(s).unwrap();
        v.as_object_mut().unwrap().remove("source_hash");
        v
    }

    #[test]
    fn the_resolved_study_is_the_same_study_with_every_default_written() {
        for name in ["paper.yaml", "paper-quick.yaml", "paper-pem.yaml"] {
            let path = Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("studies")
                .join(name);
            let (study, source) = load_with_source(&path).unwrap();
            let text = resolved_text(&source.resolved);
            let again = parse(&text).unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
            assert!(
                content(&again) == content(&study),
                "{name}: differs:\n{text}"
            );
            // Read back, it resolves to itself: nothing was left to fill.
            let raw: super::RawStudy = serde_yaml::from_str(&text).unwrap();
            assert_eq!(super::with_defaults(&raw, &again).title, raw.title);
            let mut found = Vec::new();
            nulls(
                &serde_yaml::from_str(&text).unwrap(),
                String::new(),
                &mut found,
            );
            // Objectives: each kind takes its own settings, checked below.
            let allowed = |p: &str| {
                p == ".report.templates"
                    || p == ".pair.normal_backlash_um"
                    || p.ends_with(".density_kg_m3")
                    || p.ends_with(".end_relief")
                    || p.ends_with(".lead_crowning")
                    || p.ends_with(".misalignments_um")
                    || p == ".ste.reference_compliance"
                    || (p.starts_with(".cases.")
                        && (p.ends_with(".modifications") || p.ends_with(".optimize")))
                    || (p.starts_with(".objectives.")
                        && (p.ends_with(".harmonics")
                            || p.ends_with(".sweep")
                            || p.ends_with(".frf")
                            || p.ends_with(".quantile")))
                    || (p.starts_with(".optimizers.") && p.ends_with(".lambda"))
            };
            for (o, v) in &raw.objectives {
                use super::RawObjectiveKind::*;
                match v.kind {
                    SteHarmonicMean => assert!(v.harmonics.is_some(), "{name}: {o}"),
                    DteRmsMean | DynamicFactorMean => assert!(v.sweep.is_some(), "{name}: {o}"),
                    DteRmsWorstStable => {
                        assert!(v.sweep.is_some() && v.frf.is_some(), "{name}: {o}")
                    }
                    StePeakToPeak | RootStressMax | ContactStressMax => {}
                }
            }
            let left: Vec<&String> = found.iter().filter(|p| !allowed(p)).collect();
            assert!(left.is_empty(), "{name}: defaults left out: {left:?}");
        }
    }

    #[test]
    fn defaults_resolved_in_validation_are_written_out() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/paper.yaml");
        let text = std::fs::read_to_string(&path).unwrap();
        // Without a root-relief end, a title, or the tolerance's sample count.
        let cut: String = text
            .lines()
            .filter(|l| {
                !l.trim_start().starts_with("root_end_roll_deg:")
                    && !l.starts_with("title:")
                    && !l.trim_start().starts_with("samples:")
            })
            .map(|l| format!("{l}\n"))
            .collect();
        let dir = std::env::temp_dir().join(format!("spurlab-resolved-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("cut.yaml");
        std::fs::write(&file, &cut).unwrap();
        let (study, source) = load_with_source(&file).unwrap();
        let r = &source.resolved;
        use super::super::raw::{RawLandmark::Tif, RawRollBound::Landmark};
        assert_eq!(r.relief_box.pinion.root_end_roll_deg, Some(Landmark(Tif)));
        assert_eq!(r.title.as_deref(), Some("paper"));
        assert_eq!(r.tolerance.as_ref().unwrap().samples, Some(200));
        assert!(r.cases.values().all(|c| c.title.is_some()));
        let again = parse(&resolved_text(r)).unwrap();
        assert!(content(&again) == content(&study));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
