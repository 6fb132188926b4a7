use crate::util::{gear_yaml, pair_study, paper_with, scratch_study, spurlab, twin_pair};

/// Checks that `spurlab check` rejects `text` with exit status 2 and a message holding every
/// one of `needles`, without a panic.
fn rejects(name: &str, text: &str, needles: &[&str]) {
    let path = scratch_study(name, text);
    let out = spurlab(&["check", path.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{name}: {stderr}");
    assert!(!stderr.contains("panicked"), "{name}: {stderr}");
    for n in needles {
        assert!(stderr.contains(n), "{name}: `{n}` not in: {stderr}");
    }
    assert!(out.stdout.is_empty(), "{name}: printed a summary");
}

#[test]
fn yaml_syntax_error_gives_line_and_column() {
    let text = paper_with(
        "  center_distance_mm: 111.0",
        "  center_distance_mm: 111.0: 2",
    );
    rejects("syntax", &text, &["line", "column"]);
}

#[test]
fn unknown_key_is_named() {
    let text = paper_with(
        "    hob_tip_radius_mm: 0.9\n    outer_diameter_mm: 93.1",
        "    hob_tip_radius_mm: 0.9\n    hob_tip_radius: 0.9\n    outer_diameter_mm: 93.1",
    );
    rejects(
        "unknown_key",
        &text,
        &["pair.pinion", "unknown field `hob_tip_radius`", "line"],
    );
}

#[test]
fn missing_field_is_named() {
    let text = paper_with("  damping_ratio: 0.01                   # Table 2\n", "");
    rejects(
        "missing",
        &text,
        &["dynamics", "missing field `damping_ratio`"],
    );
}

#[test]
fn wrong_type_is_named() {
    let text = paper_with("    teeth: 28", "    teeth: twenty-eight");
    rejects("wrong_type", &text, &["pair.pinion.teeth", "invalid type"]);
}

#[test]
fn negative_module_is_rejected() {
    let text = paper_with(
        "    teeth: 43\n    module_mm: 3.0",
        "    teeth: 43\n    module_mm: -3.0",
    );
    rejects(
        "negative_module",
        &text,
        &["pair.gear.module_mm", "positive"],
    );
}

#[test]
fn negative_load_is_rejected() {
    let text = paper_with(
        "{name: p66, torque_nm: 310.2}",
        "{name: p66, torque_nm: -310.2}",
    );
    rejects("negative_load", &text, &["loads[1].torque_nm", "positive"]);
}

#[test]
fn relief_start_outside_its_box_is_rejected() {
    // 36° is past the pinion's tip roll angle (35.83°).
    let text = paper_with("tip_start_roll_deg: 34.488", "tip_start_roll_deg: 36.0");
    rejects(
        "relief_outside_box",
        &text,
        &[
            "cases.D_paper.modifications.fixed.pinion.tip_start_roll_deg",
            "outside its box",
        ],
    );
}

#[test]
fn center_distance_below_zero_backlash_is_rejected() {
    let text = paper_with("center_distance_mm: 111.0", "center_distance_mm: 110.5");
    rejects(
        "tight_center",
        &text,
        &["pair.center_distance_mm", "zero-backlash"],
    );
}

#[test]
fn pointed_tip_is_rejected() {
    let text = paper_with("outer_diameter_mm: 93.1", "outer_diameter_mm: 97.0");
    rejects(
        "pointed",
        &text,
        &["pair.pinion.outer_diameter_mm", "pointed"],
    );
}

#[test]
fn undercut_is_rejected() {
    // Without its profile shift (and with a root diameter to match) the pinion undercuts.
    let text = paper_with("profile_shift_mm: 1.927", "profile_shift_mm: -1.5");
    let text = text.replacen("root_diameter_mm: 79.1", "root_diameter_mm: 72.0", 1);
    let text = text.replacen("outer_diameter_mm: 93.1", "outer_diameter_mm: 88.0", 1);
    rejects(
        "undercut",
        &text,
        &["pair.pinion.profile_shift_mm", "undercut"],
    );
}

#[test]
fn unknown_case_reference_is_rejected() {
    let text = paper_with("{from_case: D}", "{from_case: Z}");
    rejects(
        "from_case",
        &text,
        &["cases.F.modifications.from_case", "`Z`"],
    );
}

#[test]
fn bad_optimizer_settings_are_rejected() {
    rejects(
        "npop",
        &paper_with("n_pop: 50\n    n_iter: 60", "n_pop: 1\n    n_iter: 60"),
        &["optimizers.ga.n_pop", "at least 2"],
    );
    rejects(
        "pm",
        &paper_with(
            "n_iter: 60\n    p_c: 1.0\n    p_m: 0.4",
            "n_iter: 60\n    p_c: 1.0\n    p_m: 1.4",
        ),
        &["optimizers.ga.p_m", "[0, 1]"],
    );
    rejects(
        "objective",
        &paper_with("objective: ste_pp,", "objective: ste_nothing,"),
        &["cases.B.optimize.objective", "unknown objective"],
    );
    rejects(
        "empty_box",
        &paper_with(
            "    tip_magnitude: {min_um: 0, max_um: 40}\n    root_start_roll_deg: {min: sap, max: operating_pitch}\n    root_magnitude: {min_um: 0, max_um: 40}\n    root_end_roll_deg: 20.576",
            "    tip_magnitude: {min_um: 40, max_um: 40}\n    root_start_roll_deg: {min: sap, max: operating_pitch}\n    root_magnitude: {min_um: 0, max_um: 40}\n    root_end_roll_deg: 20.576",
        ),
        &["relief_box.gear.tip_magnitude.max_um", "empty box"],
    );
}

#[test]
fn bad_extends_is_rejected() {
    rejects(
        "extends_missing",
        "extends: no-such-study.yaml\nname: x\n",
        &["no-such-study.yaml"],
    );
    let base = scratch_study("extends_base", &crate::util::paper_text());
    rejects(
        "extends_unknown_key",
        &format!(
            "extends: {}\nste: {{compliance: potential_energy, colour: red}}\n",
            base.file_name().unwrap().to_str().unwrap()
        ),
        &["ste", "colour"],
    );
    rejects(
        "extends_bad_model",
        &format!(
            "extends: {}\nste: {{compliance: rigid}}\n",
            base.file_name().unwrap().to_str().unwrap()
        ),
        &["ste.compliance", "rigid"],
    );
}

#[test]
fn reference_compliance_equal_to_the_main_one_is_rejected() {
    rejects(
        "reference_same",
        &crate::util::paper_with(
            "reference_compliance: potential_energy",
            "reference_compliance: finite_element",
        ),
        &["ste.reference_compliance", "must differ"],
    );
}

#[test]
fn missing_study_file_is_bad_input() {
    for command in ["check", "run"] {
        let out = spurlab(&[command, "/nonexistent/study.yaml"]);
        assert_eq!(out.status.code(), Some(2), "{command}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/study.yaml"));
    }
}

#[test]
fn relief_that_removes_all_contact_names_the_case_and_the_position() {
    // 800 µm of tip relief from near the pitch point on both gears: at position 0 no pair comes
    // within the contact search distance. `check`, `ste` and `run` all refuse it as bad input.
    let text = format!(
        "extends: {}/studies/paper-quick.yaml
name: no_contact
relief_box:
  pinion: {{tip_magnitude: {{min_um: 0, max_um: 900}}}}
  gear: {{tip_magnitude: {{min_um: 0, max_um: 900}}}}
cases:
  X:
    title: too much relief
    modifications:
      fixed:
        pinion: {{tip_start_roll_deg: 27.6, tip_magnitude_um: 800, root_start_roll_deg: 23.455, root_magnitude_um: 0}}
        gear: {{tip_start_roll_deg: 27.6, tip_magnitude_um: 800, root_start_roll_deg: 25.168, root_magnitude_um: 0}}
    loads: [nominal]
",
        env!("CARGO_MANIFEST_DIR")
    );
    rejects(
        "no_contact",
        &text,
        &["cases.X.modifications", "position 0", "remove all contact"],
    );
    let path = scratch_study("no_contact", &text);
    let out_dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("no_contact_out");
    for args in [
        vec![
            "ste",
            path.to_str().unwrap(),
            "--case",
            "X",
            "--load",
            "nominal",
            "--json",
        ],
        vec![
            "run",
            path.to_str().unwrap(),
            "--only",
            "X",
            "--out",
            out_dir.to_str().unwrap(),
        ],
    ] {
        let out = spurlab(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains("cases.X.modifications: position 0"),
            "{stderr}"
        );
        assert!(!stderr.contains("NaN") && !stderr.contains("panicked"));
    }
    assert!(!out_dir.exists(), "no half-written output");
}

/// A study of two equal gears `gear` at `a_mm` with normal backlash `j_um`.
fn twins(name: &str, gear: &str, a_mm: f64, j_um: Option<f64>) -> String {
    pair_study(name, &twin_pair(gear, a_mm, j_um), 200.0)
}

#[test]
fn tip_clearance_below_a_tenth_of_a_module_is_rejected_with_its_value() {
    // Addendum 1.4 m on a dedendum of 1.45 m: 0.05 m = 0.15 mm of clearance.
    let gear = gear_yaml(40, 1.4, 1.45, 0.25);
    rejects(
        "tip_clearance",
        &twins("tip_clearance", &gear, 120.0, Some(80.0)),
        &[
            "pair.pinion.outer_diameter_mm",
            "tip clearance 0.1500 mm (0.050 m)",
            "below 0.1 m",
        ],
    );
}

#[test]
fn tip_corner_in_the_mating_fillet_is_rejected_with_its_depth() {
    // z = 20 with a dedendum of 1.05 m: the SAP stays above the TIF, but the tip corners cut
    // into the mate's trochoid below it.
    let gear = gear_yaml(20, 1.0, 1.05, 0.38);
    rejects(
        "tip_fillet",
        &twins("tip_fillet", &gear, 60.0, Some(80.0)),
        &[
            "pair.pinion.outer_diameter_mm",
            "tip corner cuts",
            "µm into the gear fillet at radius",
            "trochoidal",
        ],
    );
}

#[test]
fn start_of_active_profile_below_the_form_point_is_rejected_with_both_radii() {
    // Dedendum = addendum = 1 m at z = 20: the mate's tip reaches below the TIF on the line.
    let gear = gear_yaml(20, 1.0, 1.0, 0.38);
    rejects(
        "sap_below_tif",
        &twins("sap_below_tif", &gear, 60.0, Some(80.0)),
        &[
            "pair.gear.outer_diameter_mm",
            "start of active profile lies below the true involute form point",
            "SAP radius 28.391 mm < TIF radius 28.430 mm",
        ],
    );
}

#[test]
fn contact_ratio_below_one_is_rejected_with_its_value() {
    // Half-height addenda: ε = 0.857.
    let gear = gear_yaml(20, 0.5, 1.25, 0.38);
    rejects(
        "contact_ratio",
        &twins("contact_ratio", &gear, 60.0, Some(80.0)),
        &["pair.center_distance_mm", "contact ratio 0.856", "below 1"],
    );
}

#[test]
fn bore_at_or_above_the_root_circle_is_rejected_with_both_diameters() {
    rejects(
        "bore",
        &paper_with(
            "bore_diameter_mm: 40.0\n    mass_kg: 0.71681",
            "bore_diameter_mm: 79.1\n    mass_kg: 0.71681",
        ),
        &[
            "pair.pinion.bore_diameter_mm",
            "bore diameter 79.1 mm is at or above the root diameter 79.1 mm",
        ],
    );
}

#[test]
fn zero_backlash_is_rejected_with_the_minimum_and_the_key_to_give() {
    // A standard pair at its standard center distance has no backlash until the drawing's is
    // given.
    let gear = gear_yaml(20, 1.0, 1.25, 0.38);
    rejects(
        "zero_backlash",
        &twins("zero_backlash", &gear, 60.0, None),
        &[
            "pair.normal_backlash_um",
            "2b = 0.0000 µm",
            "below the 0.200 µm",
            "zero-backlash center distance is 60.0000 mm",
        ],
    );
    // Below what the center distance opens already.
    rejects(
        "backlash_below_open",
        &paper_with(
            "  center_distance_mm: 111.0",
            "  center_distance_mm: 111.0\n  normal_backlash_um: 100",
        ),
        &["pair.normal_backlash_um", "below the 312.08"],
    );
    // Both ways of giving it at once.
    let thin = gear.replacen(
        "face_width_mm",
        "thickness_allowance_um: 40, face_width_mm",
        1,
    );
    rejects(
        "backlash_twice",
        &twins("backlash_twice", &thin, 60.0, Some(80.0)),
        &["pair.normal_backlash_um", "not both"],
    );
}

#[test]
fn a_quantile_outside_zero_to_one_is_rejected() {
    for q in ["1.0", "0", "-0.5", "1.5"] {
        let text = paper_with(
            "quantile: {q: 0.9, samples: 64}",
            &format!("quantile: {{q: {q}, samples: 64}}"),
        );
        rejects(
            &format!("quantile_q_{q}"),
            &text,
            &["objectives.ste_h7_loads_p90.quantile.q", "(0, 1)"],
        );
    }
}

#[test]
fn fewer_than_two_tolerance_samples_are_rejected() {
    let text = paper_with(
        "quantile: {q: 0.9, samples: 64}",
        "quantile: {q: 0.9, samples: 1}",
    );
    rejects(
        "quantile_samples",
        &text,
        &["objectives.ste_h7_loads_p90.quantile.samples", "at least 2"],
    );
}

#[test]
fn a_quantile_without_a_tolerance_model_is_rejected() {
    let text = paper_with(
        "tolerance:                              # section 4.4\n  involute_band_um: 8\n  relief_band_um: 20\n  band_sigmas: 3                        # not in the paper: band = ±3σ\n  profile_points: 8\n  harmonics: 4\n  samples: 200\n",
        "",
    );
    rejects(
        "quantile_without_tolerance",
        &text,
        &["objectives.ste_h7_loads_p90.quantile", "tolerance"],
    );
}

#[test]
fn a_benchmark_of_an_unknown_case_or_a_budget_too_small_is_rejected() {
    let text = paper_with("  cases: [B, C, D]\n", "  cases: [B, A]\n");
    rejects(
        "benchmark_case",
        &text,
        &["benchmark.cases", "`A` is not an optimized case"],
    );
    let text = paper_with("  budgets: [3050, 305]", "  budgets: [3050, 5]");
    rejects("benchmark_budget", &text, &["benchmark.budgets", "5"]);
}
