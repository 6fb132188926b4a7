//! The range of every physical input and the bound of every count, in one table: an error
//! outside the range, a warning outside its usual part, each with the reason from what the
//! models are valid for. The README's study table prints [`markdown`] (a test keeps it so).
//!
//! The nominal load intensity s = w / (E·m), with the line load w = T / (r_b1 · b) (pinion
//! torque over its base radius and the loaded face width, the smaller), the smaller Young's
//! modulus E and the module m, is the order of the elastic deflection of a tooth in modules
//! (the STE is ≈ 5–20 w/E for steel spur teeth, e.g. Weber and Banaschek's tooth compliance):
//! it joins torque, width, modulus and size into the one number the linear elastic contact
//! and FE models are valid for. The paper's loads give s = 3·10⁻⁴ to 1·10⁻³.

use super::{StudyError, Warning};

/// A physical input: an error outside `[min, max]`, a warning outside `[usual_min,
/// usual_max]`.
#[derive(Debug, Clone, Copy)]
pub struct Range {
    /// The key, `*` for the gear (`pair.*.module_mm`).
    pub key: &'static str,
    pub min: f64,
    pub max: f64,
    pub usual_min: f64,
    pub usual_max: f64,
    /// Whether `min` itself is outside (a positive quantity: `(0, max]`).
    pub open_min: bool,
    /// Why the model is not valid outside, and what the usual part is.
    pub why: &'static str,
}

/// A count: an error above `max`.
#[derive(Debug, Clone, Copy)]
pub struct Count {
    pub key: &'static str,
    pub min: usize,
    pub max: usize,
    pub why: &'static str,
}

/// Every physical input's range.
pub const RANGES: &[Range] = &[
    Range {
        key: "pair.*.module_mm",
        min: 0.1,
        max: 100.0,
        usual_min: 0.3,
        usual_max: 50.0,
        open_min: false,
        why: "fine-pitch to the largest hobbed spur gears; the FE mesh and the contact search \
              are sized in modules",
    },
    Range {
        key: "pair.*.face_width_mm",
        min: 0.1,
        max: 5000.0,
        usual_min: 1.0,
        usual_max: 1000.0,
        open_min: false,
        why: "the load is uniform along the face, or sliced across it where a case has lead or \
              misalignment; also bounded by the load intensity",
    },
    Range {
        key: "pair.*.youngs_modulus_mpa",
        min: 500.0,
        max: 1.2e6,
        usual_min: 4.0e4,
        usual_max: 4.5e5,
        open_min: false,
        why: "polymers (1–5 GPa) to carbides (≈ 650 GPa), diamond 1.05·10⁶ MPa; the models \
              are linear elastic: below 40 GPa a polymer's creep and large deflections are \
              missing",
    },
    Range {
        key: "pair.*.poisson_ratio",
        min: 0.0,
        max: 0.49,
        usual_min: 0.2,
        usual_max: 0.42,
        open_min: true,
        why: "plane-strain elasticity needs ν < 0.5; metals 0.27–0.35, polymers to 0.42",
    },
    Range {
        key: "pair.*.density_kg_m3",
        min: 500.0,
        max: 25_000.0,
        usual_min: 900.0,
        usual_max: 16_000.0,
        open_min: false,
        why: "polymers (≈ 1000) to tungsten carbide (15 600); used for the solid-disc mass",
    },
    Range {
        key: "pair.*.mass_kg",
        min: 0.0,
        max: 1.0e6,
        usual_min: 0.0,
        usual_max: 1.0e5,
        open_min: true,
        why: "positive; the largest spur gears weigh tens of tonnes",
    },
    Range {
        key: "pair.*.inertia_kg_m2",
        min: 0.0,
        max: 1.0e7,
        usual_min: 0.0,
        usual_max: 1.0e6,
        open_min: true,
        why: "positive; a 10 m, 100 t wheel has ≈ 10⁶ kg m²",
    },
    Range {
        key: "loads[*].torque_nm",
        min: 0.0,
        max: 1.0e8,
        usual_min: 0.0,
        usual_max: 1.0e7,
        open_min: true,
        why: "positive; bounded in earnest by the load intensity s",
    },
    Range {
        key: "load intensity s = w/(E·m)",
        min: 1.0e-9,
        max: 0.02,
        usual_min: 1.0e-6,
        usual_max: 0.002,
        open_min: false,
        why: "the tooth deflection in modules: above 0.02 (≈ a fifth of a module) the small-\
              displacement models do not hold, above 0.002 the Hertz pressure exceeds ≈ 2 GPa, \
              more than any gear steel carries; below 10⁻⁹ the STE is under the solvers' \
              resolution",
    },
    Range {
        key: "dynamics.damping_ratio",
        min: 0.0,
        max: 0.99,
        usual_min: 0.001,
        usual_max: 0.2,
        open_min: true,
        why: "the model is underdamped (ζ < 1); measured mesh damping ratios are 0.01–0.1",
    },
    Range {
        key: "dynamics.sweep.rpm_min, rpm_max",
        min: 0.0,
        max: 1.0e6,
        usual_min: 1.0,
        usual_max: 1.0e5,
        open_min: true,
        why: "pinion speed, rpm_min ≤ rpm_max; beyond 10⁵ rpm no spur gear runs (pitch-line speeds \
              of km/s); below 1 rpm the mesh is quasi-static (Ω = z₁·2πn/(60 ω_n), 10⁻⁴ for the \
              paper's pair), the STE is the answer",
    },
    Range {
        key: "dynamics.sweep.initial.x_bar",
        min: -1000.0,
        max: 1000.0,
        usual_min: -2.0,
        usual_max: 2.0,
        open_min: false,
        why: "x̄ = x/b, b the half backlash: −1 < x̄ < 1 is free flight in the backlash, x̄ = 1 + \
              δ/b a drive-flank deflection δ (the static one, x̄_s = 1 + δ_s/b). A perturbed start \
              is near the mesh: beyond ±2 it deflects the teeth by more than half the backlash; \
              beyond 1000 by 0.1 mm even at the smallest backlash the model takes (2b = 20/λ, 0.2 \
              µm at the paper's λ), past the linear contact's 0.02 module at module 5 mm",
    },
    Range {
        key: "dynamics.sweep.initial.v_bar",
        min: -1000.0,
        max: 1000.0,
        usual_min: -2.0,
        usual_max: 2.0,
        open_min: false,
        why: "v̄ = x̄' = ẋ/(b ω_n): released at v̄, the teeth hit and compress by ≈ v̄ (in \
              magnitude) half backlashes (½v̄² = ½ȳ² at k̄ ≈ 1), so bounded as x̄",
    },
    Range {
        key: "pair.*.lead_crowning_um",
        min: 0.0,
        max: 100.0,
        usual_min: 0.0,
        usual_max: 40.0,
        open_min: false,
        why: "material removed at the face ends; crowning is sized to the misalignment it \
              answers (ISO 6336-1's f_ma and f_Hβ, typically 5–25 µm); beyond the contact \
              search distance (100 µm) no slice at the ends is looked for",
    },
    Range {
        key: "pair.*.end_relief.*.magnitude_um",
        min: 0.0,
        max: 100.0,
        usual_min: 0.0,
        usual_max: 40.0,
        open_min: false,
        why: "as the crowning; its length is bounded by the face width, the two ends' lengths \
              together too (they must not overlap)",
    },
    Range {
        key: "pair.*.f_hb_um",
        min: -100.0,
        max: 100.0,
        usual_min: -25.0,
        usual_max: 25.0,
        open_min: false,
        why: "helix slope deviation over the face; ISO 1328-1 tolerances are 5–25 µm for the \
              usual grades and sizes; with the misalignment, the net tilt must stay within the \
              contact search distance (100 µm)",
    },
    Range {
        key: "pair.misalignment_um, loads[*].misalignment_um, *.misalignments_um[*]",
        min: -100.0,
        max: 100.0,
        usual_min: -40.0,
        usual_max: 40.0,
        open_min: false,
        why: "f_ma over the face in the plane of action; ISO 6336-1 puts f_ma and f_Hβ at 5–25 \
              µm typically. The net tilt f_ma + f_Hβ1 + f_Hβ2 must stay within the contact \
              search distance (100 µm): the tilt pivots about the end it closes, and the other \
              end must remain a flank the contact model looks for",
    },
    Range {
        key: "tolerance.involute_band_um",
        min: 0.0,
        max: 1000.0,
        usual_min: 0.1,
        usual_max: 100.0,
        open_min: true,
        why: "ISO 1328 profile tolerances are 1–100 µm; the k-chart's deviations must stay \
              small against the tooth",
    },
    Range {
        key: "tolerance.f_hb_um, tolerance.f_ma_um",
        min: 0.0,
        max: 25.0,
        usual_min: 0.0,
        usual_max: 25.0,
        open_min: false,
        why: "ISO 6336-1 puts f_ma and f_Hβ at 5–25 µm typically; a sample's net tilt (nominal \
              plus three draws) must stay within the contact search distance (100 µm)",
    },
    Range {
        key: "tolerance.relief_band_um",
        min: 0.0,
        max: 1000.0,
        usual_min: 0.1,
        usual_max: 100.0,
        open_min: true,
        why: "as the involute band",
    },
];

/// Every count's bound.
pub const COUNTS: &[Count] = &[
    Count {
        key: "ste.positions",
        min: 3,
        max: super::validate::MAX_POSITIONS,
        why: "a contact analysis each; the STE converges by 15",
    },
    Count {
        key: "ste.face_slices",
        min: 1,
        max: super::validate::MAX_FACE_SLICES,
        why: "slices across the face where a case has lead or misalignment; each position's \
              complementarity problem grows with their square; 10 converge to 0.3 %",
    },
    Count {
        key: "objectives.*.misalignments_um, cases.*.misalignments_um",
        min: 1,
        max: super::validate::MAX_MISALIGNMENTS,
        why: "a slice-model solve at each load each",
    },
    Count {
        key: "dynamics.sweep.speeds (and each objective's)",
        min: 1,
        max: super::validate::MAX_SPEEDS,
        why: "a time integration each; the paper sweeps 200",
    },
    Count {
        key: "tolerance.samples, objectives.*.quantile.samples",
        min: 1,
        max: MAX_SAMPLES,
        why: "a contact analysis (and sweep) each; the paper draws 200",
    },
    Count {
        key: "loads, cases",
        min: 1,
        max: MAX_ENTRIES,
        why: "each case runs at each of its loads",
    },
    Count {
        key: "benchmark.seeds",
        min: 2,
        max: 1000,
        why: "a run of every optimizer at every budget each; the paper's 15",
    },
    Count {
        key: "benchmark.budgets[*], optimizers.*.max_evaluations, n_pop × (n_iter + 1)",
        min: 1,
        max: MAX_EVALUATIONS,
        why: "objective evaluations; the paper's GA spends 3050",
    },
    Count {
        key: "dynamics.sweep: max_periods, max_subharmonic, record_periods",
        min: 1,
        max: 100_000,
        why: "periods integrated per speed (3000), period multiple looked for (8, at most 64), \
              periods recorded (32, at most 1000)",
    },
    Count {
        key: "dynamics.frf: max_points, newton_iterations, max_period, max_switch_period",
        min: 1,
        max: 100_000,
        why: "orbits per branch (5000), Newton steps (8, at most 1000), period multiples (8 and 4, \
              at most 64)",
    },
    Count {
        key: "max_steps (sweep and frf)",
        min: 1,
        max: MAX_STEPS as usize,
        why: "integrator steps of one integration (5·10⁶ and 10⁶)",
    },
];

/// Most integrator steps of one integration.
pub const MAX_STEPS: u64 = 1_000_000_000;

/// Most tolerance samples.
pub const MAX_SAMPLES: usize = 100_000;
/// Most loads, and most cases.
pub const MAX_ENTRIES: usize = 1000;
/// Most objective evaluations of one optimization.
pub const MAX_EVALUATIONS: usize = 10_000_000;

/// The range of `key`.
fn range(key: &str) -> &'static Range {
    RANGES
        .iter()
        .find(|r| r.key == key)
        .unwrap_or_else(|| unreachable!("no range for {key}: the table and its callers agree"))
}

/// Checks `v` of the field `field` (an instance of the table's `key`): an error outside the
/// range, a warning outside its usual part.
pub fn check(
    key: &str,
    field: &str,
    v: f64,
    warnings: &mut Vec<Warning>,
) -> Result<(), StudyError> {
    let r = range(key);
    let above_min = if r.open_min { v > r.min } else { v >= r.min };
    if !(v.is_finite() && above_min && v <= r.max) {
        let lo = if r.open_min { "(" } else { "[" };
        return Err(StudyError::invalid(
            field,
            format!(
                "{v} is outside {lo}{}, {}]: {}",
                sig(r.min),
                sig(r.max),
                r.why
            ),
        ));
    }
    if v < r.usual_min || v > r.usual_max {
        warnings.push(Warning {
            field: field.into(),
            message: format!(
                "{} is outside the usual [{}, {}]: {}",
                sig(v),
                sig(r.usual_min),
                sig(r.usual_max),
                r.why
            ),
        });
    }
    Ok(())
}

/// Checks a count of the field `field` against `min..=max`.
pub fn count(field: &str, n: usize, min: usize, max: usize) -> Result<(), StudyError> {
    if (min..=max).contains(&n) {
        Ok(())
    } else {
        Err(StudyError::invalid(
            field,
            format!("must lie in {min}..={max}, got {n}"),
        ))
    }
}

/// Checks a count against its bound `max` (the settings' own validation refuses 0).
pub fn count_u64(field: &str, n: u64, max: u64) -> Result<(), StudyError> {
    if n <= max {
        Ok(())
    } else {
        Err(StudyError::invalid(
            field,
            format!("must lie in 1..={max}, got {n}"),
        ))
    }
}

/// A number in four significant digits, without trailing zeros.
fn sig(v: f64) -> String {
    if v != 0.0 && (v.abs() >= 1e5 || v.abs() < 1e-3) {
        format!("{v:e}")
    } else {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// The ranges and bounds as the README prints them.
pub fn markdown() -> String {
    let mut out =
        String::from("| field | error outside | warning outside | why |\n|---|---|---|---|\n");
    for r in RANGES {
        let lo = if r.open_min { "(" } else { "[" };
        out += &format!(
            "| `{}` | {lo}{}, {}] | [{}, {}] | {} |\n",
            r.key,
            sig(r.min),
            sig(r.max),
            sig(r.usual_min),
            sig(r.usual_max),
            r.why
        );
    }
    for c in COUNTS {
        out += &format!("| `{}` | {}..={} | | {} |\n", c.key, c.min, c.max, c.why);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_readme_prints_the_table() {
        let readme =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
        assert!(
            readme.contains(&markdown()),
            "README.md's ranges differ from the table; put this in it:\n{}",
            markdown()
        );
    }

    #[test]
    fn every_range_holds_its_usual_part() {
        for r in RANGES {
            assert!(r.min <= r.usual_min && r.usual_max <= r.max, "{}", r.key);
        }
    }

    #[test]
    fn outside_is_an_error_near_the_edge_a_warning() {
        let mut w = Vec::new();
        let key = "pair.*.youngs_modulus_mpa";
        let e = check(key, "pair.pinion.youngs_modulus_mpa", 1e300, &mut w).unwrap_err();
        assert!(
            e.to_string().contains("pair.pinion.youngs_modulus_mpa"),
            "{e}"
        );
        check(key, "pair.pinion.youngs_modulus_mpa", 206_000.0, &mut w).unwrap();
        assert!(w.is_empty());
        check(key, "pair.pinion.youngs_modulus_mpa", 3000.0, &mut w).unwrap();
        assert_eq!(w.len(), 1);
        assert!(check("pair.*.poisson_ratio", "p", 0.0, &mut w).is_err());
        assert!(check("pair.*.poisson_ratio", "p", f64::NAN, &mut w).is_err());
    }

    #[test]
    fn a_start_beyond_the_mesh_is_warned_about_far_beyond_refused() {
        let key = "dynamics.sweep.initial.x_bar";
        let field = "objectives.e.sweep.initial.x_bar";
        let mut w = Vec::new();
        for x in [0.0, -1.0, 1.06, 2.0] {
            check(key, field, x, &mut w).unwrap();
        }
        assert!(w.is_empty(), "{w:?}");
        check(key, field, 5.0, &mut w).unwrap();
        check("dynamics.sweep.initial.v_bar", "v", -3.0, &mut w).unwrap();
        assert_eq!(w.len(), 2);
        assert_eq!(w[0].field, field);
        let e = check(key, field, 1e4, &mut w).unwrap_err().to_string();
        assert!(e.contains(field) && e.contains("half backlash"), "{e}");
        let slow = "dynamics.sweep.rpm_min, rpm_max";
        check(slow, "dynamics.sweep.rpm_min", 0.5, &mut w).unwrap();
        assert_eq!(w.len(), 3);
        assert!(check(slow, "dynamics.sweep.rpm_min", 0.0, &mut w).is_err());
    }
}
