//! `spurlab init`: a complete, commented study for a pair given by a few numbers.
//!
//! From the teeth, module, pressure angle, profile shifts or center distance, face width and
//! torque, everything else is derived the way a designer would start, and written out with the
//! rule it comes from:
//! * center distance from the shifts (ISO 21771 eq. 40, zero backlash), or the shift sum from
//!   the center distance, split equally;
//! * ISO 53 profile A teeth: addendum (1 + x − k) m with the tip shortening
//!   k = max(0, x1 + x2 − (a − a_d)/m) that keeps the clearance, dedendum (1.25 − x) m, cutter
//!   tip radius 0.38 m, or the largest round in hundredths of m that the cutter tooth holds where
//!   a pressure angle above about 23° leaves its tip narrower ([`cutter_tip_radius`]);
//! * a tip that would come out pointed (below 0.2 m thick) topped to 0.25 m thickness;
//! * a bore that leaves a rim of 3 m under the roots (at least a quarter of the root diameter);
//! * the normal backlash j_bn,min = 2/3 (0.06 + 0.0005 a + 0.03 m) mm recommended for industrial
//!   drives (AGMA 2002 / ISO/TR 10064-2 style tables), unless the center distance opens more;
//! * steel (E = 206 GPa, ν = 0.3, 7850 kg/m³), masses and inertias left to the solid-disc default;
//! * a relief box up to 1.5 times the single-pair deflection F/(c′ b) (ISO 6336-1 c′), and a
//!   speed range around the first mesh resonance √(c_γα b/m_e), both estimated;
//! * the paper's objectives (STE peak-to-peak, the first seven STE harmonics, DTE RMS) and its GA.
//!
//! The text is validated before it is returned, so what `init` writes passes `spurlab check`.

use super::{StudyError, parse};
use crate::gear::{Gear, GearData, Pair, STEEL_DENSITY, ToothError, inv, inv_inverse, solid_disc};

/// The numbers `spurlab init` starts from (paper units).
#[derive(Debug, Clone, PartialEq)]
pub struct StarterPair {
    pub name: String,
    /// Pinion and gear teeth.
    pub teeth: [u32; 2],
    pub module_mm: f64,
    pub pressure_angle_deg: f64,
    /// Profile shift coefficients x (pinion, gear); with `center_distance_mm` both given.
    pub shift: Option<[f64; 2]>,
    pub center_distance_mm: Option<f64>,
    pub face_width_mm: f64,
    pub torque_nm: f64,
}

/// ISO 53 profile A's cutter tip radius, in modules.
const ISO_53_TIP_RADIUS: f64 = 0.38;

/// The cutter tip radius (modules) for a rack of addendum 1.25 m at pressure angle `alpha`:
/// ISO 53's 0.38, or, where the tip is too narrow for it, the full round rounded down to 0.01.
/// The round of radius ρ, tangent to the tip line and the flank (corner angle 90° + α), takes
/// ρ (1 − sin α)/cos α of the half tip width π/4 − 1.25 tan α.
fn cutter_tip_radius(alpha: f64) -> f64 {
    let half_flat = std::f64::consts::FRAC_PI_4 - 1.25 * alpha.tan();
    let full = half_flat * alpha.cos() / (1.0 - alpha.sin());
    ISO_53_TIP_RADIUS.min((full * 100.0).floor() / 100.0)
}

/// Two significant digits, for rounded suggestions.
fn round2(v: f64) -> f64 {
    let p = 10f64.powf(v.abs().log10().floor() - 1.0);
    (v / p).round() * p
}

/// The study text for `s`, already validated; an error names the input that makes the pair
/// impossible.
pub fn starter_study(s: &StarterPair) -> Result<String, StudyError> {
    let bad = |field: &str, message: String| Err(StudyError::invalid(field, message));
    let [z1, z2] = s.teeth;
    if !(6..=1000).contains(&z1) || !(6..=1000).contains(&z2) {
        return bad("--teeth", format!("must lie in 6..=1000, got {z1},{z2}"));
    }
    for (v, field) in [
        (s.module_mm, "--module"),
        (s.face_width_mm, "--face-width"),
        (s.torque_nm, "--torque"),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return bad(field, format!("must be a positive number, got {v}"));
        }
    }
    if !(s.pressure_angle_deg > 10.0 && s.pressure_angle_deg < 35.0) {
        return bad(
            "--pressure-angle",
            format!("must lie in (10, 35) degrees, got {}", s.pressure_angle_deg),
        );
    }
    if let Some(x) = s.shift
        && !x.iter().all(|x| x.is_finite() && x.abs() <= 3.0)
    {
        return bad(
            "--shift",
            format!(
                "must be two numbers of at most 3 in size (coefficients, in modules), got {},{}",
                x[0], x[1]
            ),
        );
    }
    if let Some(a) = s.center_distance_mm
        && !(a.is_finite() && a > 0.0)
    {
        return bad("--center-distance", format!("must be positive, got {a}"));
    }
    let m = s.module_mm;
    let alpha = s.pressure_angle_deg.to_radians();
    let zsum = (z1 + z2) as f64;
    let a_d = m * zsum / 2.0;
    // The study is written to 0.1 µm; shifts and center distance are rounded so that the
    // written pair is never tighter than zero backlash.
    let written = |v: f64, round: fn(f64) -> f64| round(v * 1e4) / 1e4;
    let written_shift = |x: f64, round: fn(f64) -> f64| written(x * m, round) / m;
    let (shift, a, shift_rule) = match (s.shift, s.center_distance_mm) {
        (Some(x), Some(a)) => (x, a, "as given"),
        (Some(x), None) => {
            let x = x.map(|x| written_shift(x, f64::round));
            let inv_w = inv(alpha) + 2.0 * (x[0] + x[1]) * alpha.tan() / zsum;
            let a = written(
                a_d * alpha.cos() / inv_inverse(inv_w.max(0.0)).cos(),
                f64::ceil,
            );
            (
                x,
                a,
                "as given; the center distance is their zero-backlash distance",
            )
        }
        (None, Some(a)) => {
            let a = written(a, f64::ceil);
            let cos_w = a_d * alpha.cos() / a;
            if !(cos_w > 0.0 && cos_w < 1.0) {
                return bad(
                    "--center-distance",
                    format!("{a} mm is not above the sum of the base radii"),
                );
            }
            let sum = zsum * (inv(cos_w.acos()) - inv(alpha)) / (2.0 * alpha.tan());
            (
                [written_shift(sum / 2.0, f64::floor); 2],
                a,
                "the sum that meshes without backlash at the center distance, split equally",
            )
        }
        (None, None) => (
            [0.0; 2],
            a_d,
            "none; the center distance is the standard one",
        ),
    };
    if !(a.is_finite() && a > 0.0) {
        return bad("--center-distance", format!("must be positive, got {a}"));
    }
    let k = (shift[0] + shift[1] - (a - a_d) / m).max(0.0);
    let gear = |i: usize| {
        let z = s.teeth[i] as f64;
        let x = shift[i];
        let d_f = m * z - 2.0 * m * (1.25 - x);
        GearDraft {
            teeth: s.teeth[i],
            x,
            tip_diameter: m * z + 2.0 * m * (1.0 + x - k),
            root_diameter: d_f,
            bore_diameter: (d_f - 6.0 * m).max(0.25 * d_f),
            topped: false,
        }
    };
    let drafts = [gear(0), gear(1)];
    let rho_modules = cutter_tip_radius(alpha);
    if rho_modules <= 0.0 {
        return bad(
            "--pressure-angle",
            format!(
                "at {}° the 1.25 m deep tooth of the generating rack is pointed, no tip round fits",
                s.pressure_angle_deg
            ),
        );
    }
    let data = |d: &GearDraft, allowance_um: f64| GearData {
        teeth: d.teeth,
        module: m * 1e-3,
        pressure_angle: alpha,
        profile_shift: d.x * m * 1e-3,
        thickness_allowance: allowance_um * 1e-6,
        face_width: s.face_width_mm * 1e-3,
        hob_tip_radius: rho_modules * m * 1e-3,
        tip_radius: d.tip_diameter * 0.5e-3,
        root_radius: d.root_diameter * 0.5e-3,
        bore_radius: d.bore_diameter * 0.5e-3,
        mass: 1.0,
        inertia: 1.0,
        youngs_modulus: 206e9,
        poisson_ratio: 0.3,
    };
    let pair_error = |e: crate::gear::PairError| {
        StudyError::invalid(
            "the pair of --teeth, --module, --shift and --center-distance",
            e.to_string(),
        )
    };
    // Pointed tips are topped, once for the nominal teeth and again for the thinned ones.
    let mut drafts = drafts;
    let top = |drafts: &mut [GearDraft; 2], allowance_um: f64| {
        for d in drafts.iter_mut() {
            if let Some(tip) = topped_tip_radius(data(d, allowance_um)) {
                d.tip_diameter = written(2e3 * tip, f64::floor);
                d.topped = true;
            }
        }
    };
    top(&mut drafts, 0.0);
    let nominal =
        Pair::new(data(&drafts[0], 0.0), data(&drafts[1], 0.0), a * 1e-3).map_err(pair_error)?;
    let open_um = nominal.backlash_loa * 1e6;
    let recommended_um = (2.0 / 3.0 * (0.06 + 0.0005 * a + 0.03 * m) * 1e3).round();
    let backlash_um = recommended_um.max(open_um);
    let allowance_um = (backlash_um - open_um) / (2.0 * alpha.cos());
    top(&mut drafts, allowance_um);
    let pair = Pair::new(
        data(&drafts[0], allowance_um),
        data(&drafts[1], allowance_um),
        a * 1e-3,
    )
    .map_err(pair_error)?;
    let force = s.torque_nm / pair.gears[0].base_radius;
    let width = s.face_width_mm * 1e-3;
    let deflection_um = force / (pair.iso_single_pair_stiffness(force) * 1e9 * width) * 1e6;
    let relief_max = (5.0 * (1.5 * deflection_um / 5.0).ceil()).max(10.0);
    let disc = |i: usize| {
        let g = &pair.gears[i];
        solid_disc(g.reference_radius, g.data.bore_radius, width, STEEL_DENSITY)
    };
    let (masses, inertias) = ([disc(0).0, disc(1).0], [disc(0).1, disc(1).1]);
    let rb = [pair.gears[0].base_radius, pair.gears[1].base_radius];
    let me = 1.0 / (rb[0] * rb[0] / inertias[0] + rb[1] * rb[1] / inertias[1]);
    let k0 = pair.iso_mesh_stiffness(force) * 1e9 * width;
    let resonance_rpm = (k0 / me).sqrt() * 60.0 / (std::f64::consts::TAU * z1 as f64);
    let (rpm_min, rpm_max) = (round2(0.1 * resonance_rpm), round2(1.6 * resonance_rpm));
    let loaded = pair.loaded_contact(s.torque_nm);

    let backlash_lines = if recommended_um > open_um {
        commented(
            &format!("  normal_backlash_um: {backlash_um}"),
            &format!(
                "2/3 (0.06 + 0.0005 a + 0.03 m) mm, the usual minimum for industrial drives; \
                 both teeth thinned by {allowance_um:.1} µm for it"
            ),
        )
    } else {
        commented(
            &format!("  # normal_backlash_um: {backlash_um:.0}"),
            &format!("the center distance alone opens {open_um:.1} µm, above the usual minimum"),
        )
    };
    let gear_block = |i: usize, which: &str| {
        let d = &drafts[i];
        let lines: [(String, String); 16] = [
            (format!("  {which}:"), String::new()),
            (format!("    teeth: {}", d.teeth), String::new()),
            (format!("    module_mm: {m}"), String::new()),
            (
                format!("    pressure_angle_deg: {}", s.pressure_angle_deg),
                String::new(),
            ),
            (
                format!("    profile_shift_mm: {:.4}", d.x * m),
                format!("x = {:.4}", d.x),
            ),
            (
                format!("    face_width_mm: {}", s.face_width_mm),
                "the gears load the smaller of the two".into(),
            ),
            (
                format!("    hob_tip_radius_mm: {:.4}", rho_modules * m),
                if rho_modules < ISO_53_TIP_RADIUS {
                    format!(
                        "{rho_modules:.2} m, the largest round the 1.25 m deep cutter tooth \
                         holds at {}° (ISO 53 profile A's 0.38 m does not fit)",
                        s.pressure_angle_deg
                    )
                } else {
                    "0.38 m, ISO 53 profile A".into()
                },
            ),
            (
                format!("    outer_diameter_mm: {:.4}", d.tip_diameter),
                if d.topped {
                    format!(
                        "topped to a tip thickness of {TOPPED_TIP_THICKNESS} m \
                         (d + 2 (1 + x - k) m is pointed)"
                    )
                } else {
                    format!("d + 2 (1 + x - k) m, tip shortening k = {k:.4}")
                },
            ),
            (
                format!("    root_diameter_mm: {:.4}", d.root_diameter),
                "d - 2 (1.25 - x) m".into(),
            ),
            (
                format!("    bore_diameter_mm: {:.4}", d.bore_diameter),
                "leaves a rim of 3 m under the roots".into(),
            ),
            (
                format!("    # mass_kg: {:.4}", masses[i]),
                "default: solid disc from the bore to the pitch circle".into(),
            ),
            (
                format!("    # inertia_kg_m2: {:.4e}", inertias[i]),
                "default: the same disc".into(),
            ),
            (
                format!("    # density_kg_m3: {STEEL_DENSITY}"),
                "default: steel".into(),
            ),
            (
                "    # thickness_allowance_um: 0".into(),
                "default 0; exclusive with the pair's normal_backlash_um".into(),
            ),
            ("    youngs_modulus_mpa: 206000".into(), "steel".into()),
            ("    poisson_ratio: 0.3".into(), String::new()),
        ];
        lines
            .iter()
            .map(|(line, comment)| commented(line, comment))
            .collect::<String>()
    };
    let text = format!(
        "# Study written by `spurlab init`: a starting point for the pair of {z1} and {z2} teeth, module {m} mm.\n\
         # Every value below is either one of the numbers given to init or derived from them by the rule in its\n\
         # comment; commented-out keys show defaults. Check it with `spurlab check`, run it with `spurlab run`.\n\
         # Derived on the way: contact ratio {:.4}, load-extended {:.3} at {} N m; ISO 6336-1 single-pair\n\
         # stiffness c' = {:.2} N/(mm µm), deflection under the torque about {deflection_um:.1} µm; first mesh\n\
         # resonance near {resonance_rpm:.0} rpm of the pinion (estimated from c_gamma and the disc inertias).\n\
         name: {}\n\
         title: \"Pair {z1}/{z2}, m = {m} mm: unmodified and optimized profiles\"\n\
         seed: 1\n\
         \n\
         pair:\n\
         {}\
         {backlash_lines}\
         {}\
         {}\
         \n\
         loads:\n\
         \x20 - {{name: nominal, torque_nm: {}}}     # on the pinion\n\
         \n\
         relief_box:                             # linear tip and root relief; magnitudes up to 1.5 x the deflection\n\
         \x20 pinion:\n\
         \x20   tip_start_roll_deg: {{min: operating_pitch, max: tip}}\n\
         \x20   tip_magnitude: {{min_um: 0, max_um: {relief_max}}}\n\
         \x20   root_start_roll_deg: {{min: sap, max: operating_pitch}}\n\
         \x20   root_magnitude: {{min_um: 0, max_um: {relief_max}}}\n\
         \x20   # root_end_roll_deg: tif             # default: the true involute form point\n\
         \x20 gear:\n\
         \x20   tip_start_roll_deg: {{min: operating_pitch, max: tip}}\n\
         \x20   tip_magnitude: {{min_um: 0, max_um: {relief_max}}}\n\
         \x20   root_start_roll_deg: {{min: sap, max: operating_pitch}}\n\
         \x20   root_magnitude: {{min_um: 0, max_um: {relief_max}}}\n\
         \n\
         ste:\n\
         \x20 positions: 15                         # per mesh cycle: 7 harmonics\n\
         \x20 compliance: finite_element            # or potential_energy (uncoupled teeth, analytic)\n\
         \x20 mesh: default                         # coarse, default or fine\n\
         \x20 # sector_teeth: {}                     # default: from the load-extended contact ratio\n\
         \x20 flank_points: 60\n\
         \x20 # reference_compliance: potential_energy   # a second STE beside the main one\n\
         \n\
         dynamics:\n\
         \x20 damping_ratio: 0.05                   # typical 0.03-0.1 (the paper: 0.01)\n\
         \x20 lambda_per_m: 1.0e8                   # backlash smoothing of eq. (5)\n\
         \x20 sweep:\n\
         \x20   rpm_min: {rpm_min}\n\
         \x20   rpm_max: {rpm_max}\n\
         \x20   speeds: 200\n\
         \x20   # initial: {{kind: perturbed, x_bar: 0.0, v_bar: 0.0}}   # default; or {{kind: continuation}}\n\
         \n\
         objectives:\n\
         \x20 ste_pp:\n\
         \x20   kind: ste_peak_to_peak\n\
         \x20   loads: [nominal]\n\
         \x20 ste_h7:\n\
         \x20   kind: ste_harmonic_mean\n\
         \x20   harmonics: 7\n\
         \x20   loads: [nominal]\n\
         \x20 dte_rms:\n\
         \x20   kind: dte_rms_mean\n\
         \x20   loads: [nominal]\n\
         \x20   sweep: {{speeds: 50, rtol: 1.0e-6, atol: 1.0e-8}}   # fewer speeds for the optimizer\n\
         \n\
         optimizers:\n\
         \x20 ga: {{method: ga, n_pop: 50, n_iter: 60}}   # the paper's GA (Table 3); other settings default\n\
         \x20 cmaes: {{method: cmaes, max_evaluations: 3050}}\n\
         \n\
         # tolerance:                            # Monte-Carlo of manufacturing errors (cases with monte_carlo: true)\n\
         #   involute_band_um: 8\n\
         #   relief_band_um: 20\n\
         \n\
         cases:\n\
         \x20 A:\n\
         \x20   title: \"No profile modifications\"\n\
         \x20   modifications: none\n\
         \x20   loads: [nominal]\n\
         \x20 B:\n\
         \x20   title: \"Relief optimized for the first seven STE harmonics\"\n\
         \x20   optimize: {{objective: ste_h7, optimizer: ga, compare: [cmaes]}}\n\
         \x20   loads: [nominal]\n",
        pair.contact_ratio,
        loaded.ratio,
        s.torque_nm,
        pair.iso_single_pair_stiffness(force),
        s.name,
        commented(
            &format!("  center_distance_mm: {a:.4}"),
            &format!("profile shifts: {shift_rule}")
        ),
        gear_block(0, "pinion"),
        gear_block(1, "gear"),
        s.torque_nm,
        loaded.sector_teeth(),
    );
    parse(&text)?;
    Ok(text)
}

/// `line` with `comment` after it in the comment column, and a line break.
fn commented(line: &str, comment: &str) -> String {
    if comment.is_empty() {
        format!("{line}\n")
    } else {
        format!("{line:<40}# {comment}\n")
    }
}

/// One gear's derived dimensions (mm).
struct GearDraft {
    teeth: u32,
    x: f64,
    tip_diameter: f64,
    root_diameter: f64,
    bore_diameter: f64,
    /// Whether the tip was lowered because it came out pointed.
    topped: bool,
}

/// Tip thickness (modules) that a topped tip is given, above the check's
/// [`crate::gear::MIN_TIP_THICKNESS_MODULES`] so that rounding cannot cross it.
const TOPPED_TIP_THICKNESS: f64 = 0.25;

/// Where the tip of `data` is pointed, the tip radius that leaves it
/// [`TOPPED_TIP_THICKNESS`] thick (bisection on the involute's thickness); None otherwise, or
/// where even the pitch circle is too thin.
fn topped_tip_radius(data: GearData) -> Option<f64> {
    let Err(ToothError::TooPointed { .. }) = Gear::new(data) else {
        return None;
    };
    let pitch = data.module * data.teeth as f64 / 2.0;
    // With its tip at the pitch circle the gear's involute, and so its thickness, is the same.
    let probe = Gear::new(GearData {
        tip_radius: pitch,
        ..data
    })
    .ok()?;
    let target = TOPPED_TIP_THICKNESS * data.module;
    let (mut lo, mut hi) = (pitch, data.tip_radius);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if probe.thickness_at(mid) >= target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(lo)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn standard() -> StarterPair {
        StarterPair {
            name: "starter".into(),
            teeth: [20, 40],
            module_mm: 4.0,
            pressure_angle_deg: 20.0,
            shift: None,
            center_distance_mm: None,
            face_width_mm: 20.0,
            torque_nm: 200.0,
        }
    }

    #[test]
    fn a_standard_pair_gets_standard_teeth_and_the_recommended_backlash() {
        let text = starter_study(&standard()).unwrap();
        let study = parse(&text).unwrap();
        let p = &study.pair;
        assert!((p.center_distance - 0.120).abs() < 1e-12);
        assert!((p.gears[0].tip_radius() - 44e-3).abs() < 1e-12);
        assert!((p.gears[1].root_radius() - 75e-3).abs() < 1e-12);
        // 2/3 (0.06 + 0.0005 · 120 + 0.03 · 4) mm = 0.160 mm.
        assert!((p.backlash_loa - 160e-6).abs() < 1e-9, "{}", p.backlash_loa);
        assert_eq!(study.mass_estimates.iter().flatten().count(), 2);
        assert!(study.warnings.is_empty(), "{:?}", study.warnings);
    }

    #[test]
    fn shifts_or_a_center_distance_give_the_same_mesh() {
        let shifted = StarterPair {
            shift: Some([0.3, 0.1]),
            ..standard()
        };
        let from_shifts = parse(&starter_study(&shifted).unwrap()).unwrap();
        let a = from_shifts.pair.center_distance * 1e3;
        let from_distance = StarterPair {
            center_distance_mm: Some(a),
            ..standard()
        };
        let study = parse(&starter_study(&from_distance).unwrap()).unwrap();
        let (x1, x2) = (
            study.pair.gears[0].shift_coefficient,
            study.pair.gears[1].shift_coefficient,
        );
        assert!(
            (x1 - 0.2).abs() < 1e-4 && (x2 - 0.2).abs() < 1e-4,
            "{x1} {x2}"
        );
        // Same operating pressure angle, so the same mesh kinematics.
        let (aw1, aw2) = (
            from_shifts.pair.operating_pressure_angle,
            study.pair.operating_pressure_angle,
        );
        assert!((aw1 - aw2).abs() < 1e-9);
    }

    #[test]
    fn any_center_distance_or_shift_above_zero_backlash_gives_a_pair_that_checks() {
        // Written to 0.1 µm, the pair must not come out tighter than zero backlash.
        for (teeth, module_mm) in [([40, 41], 5.0), ([23, 57], 3.0), ([19, 31], 2.5)] {
            let a_d = module_mm * (teeth[0] + teeth[1]) as f64 / 2.0;
            for extra in [0.37, 1.0, 2.5, 2.123_456] {
                let pair = StarterPair {
                    teeth,
                    module_mm,
                    center_distance_mm: Some(a_d + extra),
                    ..standard()
                };
                starter_study(&pair).unwrap_or_else(|e| panic!("{teeth:?} +{extra}: {e}"));
            }
            for x in [0.123_456_7, 0.3, 0.271_828] {
                let pair = StarterPair {
                    teeth,
                    module_mm,
                    shift: Some([x, x / 3.0]),
                    ..standard()
                };
                starter_study(&pair).unwrap_or_else(|e| panic!("{teeth:?} x {x}: {e}"));
            }
        }
    }

    #[test]
    fn a_pressure_angle_of_25_degrees_gets_a_cutter_round_that_fits() {
        let steep = StarterPair {
            teeth: [17, 60],
            module_mm: 3.0,
            pressure_angle_deg: 25.0,
            shift: Some([0.3, -0.1]),
            ..standard()
        };
        let text = starter_study(&steep).unwrap();
        // The full round is (π/4 − 1.25 tan 25°) cos 25° / (1 − sin 25°) = 0.3178 m.
        assert!(text.contains("hob_tip_radius_mm: 0.9300"), "{text}");
        assert!((cutter_tip_radius(20f64.to_radians()) - 0.38).abs() < 1e-15);
    }

    #[test]
    fn a_pointed_tip_is_topped_to_a_quarter_module() {
        // 18 teeth at 30° with x = 0.2: the tip d + 2 (1 + x) m is 0.781 mm thick, below 0.2 m.
        let steep = StarterPair {
            teeth: [18, 54],
            module_mm: 4.0,
            pressure_angle_deg: 30.0,
            shift: Some([0.2, 0.0]),
            ..standard()
        };
        let text = starter_study(&steep).unwrap();
        assert!(
            text.contains("topped to a tip thickness of 0.25 m"),
            "{text}"
        );
        let study = parse(&text).unwrap();
        let pinion = &study.pair.gears[0];
        let tip = pinion.thickness_at(pinion.tip_radius());
        assert!((tip / 4e-3 - 0.25).abs() < 1e-3, "{tip}");
        assert!(pinion.tip_radius() < (36.0 + 4.8) * 1e-3);
    }

    #[test]
    fn impossible_numbers_name_the_input() {
        let tiny = StarterPair {
            teeth: [8, 40],
            ..standard()
        };
        let e = starter_study(&tiny).unwrap_err().to_string();
        assert!(e.contains("--teeth") && e.contains("undercut"), "{e}");
    }
}
