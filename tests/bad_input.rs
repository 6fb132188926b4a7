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
        &["objectives.ste_h7_loads_p90.quantile.samples", "2..=100000"],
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

// Hostile and absurd input (issue 24): every example of its "Why" ends in exit 2 with a
// message naming the field, flag or file, and no panic.

use std::path::{Path, PathBuf};

use crate::util::{repo, s};
use serde_json::Value;

/// A scratch folder for one test (cleared first).
fn scratch(name: &str) -> PathBuf {
    crate::util::scratch_dir("hostile", name)
}

/// Runs `spurlab args` and checks exit 2, no panic, and every needle in stderr.
fn refused(args: &[&str], needles: &[&str]) -> String {
    let o = spurlab(args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in {err}");
    }
    err
}

/// The quick archive's reproducible core (manifest, results, study) copied to `dir`.
fn quick_archive(dir: &Path) -> PathBuf {
    let from = repo("reports/paper-quick");
    let to = dir.join("archive");
    std::fs::create_dir_all(to.join("study/given")).unwrap();
    for f in [
        "manifest.json",
        "results.json",
        "study/resolved.yaml",
        "study/given/paper-quick.yaml",
        "study/given/paper.yaml",
    ] {
        std::fs::copy(from.join(f), to.join(f)).unwrap();
    }
    to
}

fn read_json(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

fn edit_json(path: &Path, edit: impl FnOnce(&mut Value)) {
    let mut v = read_json(path);
    edit(&mut v);
    std::fs::write(path, serde_json::to_string(&v).unwrap()).unwrap();
}

#[test]
fn an_archive_cannot_make_reproduce_read_a_file_outside_it() {
    let dir = scratch("outside");
    let archive = quick_archive(&dir);
    let manifest = archive.join("manifest.json");
    let original = std::fs::read(&manifest).unwrap();
    std::fs::write(dir.join("secret.yaml"), "name: secret\n").unwrap();
    let out = dir.join("out");
    for (key, value) in [
        ("given", serde_json::json!(["/etc/passwd"])),
        ("given", serde_json::json!(["../secret.yaml"])),
        ("resolved", serde_json::json!("/etc/passwd")),
        ("resolved", serde_json::json!("study/../../secret.yaml")),
    ] {
        std::fs::write(&manifest, &original).unwrap();
        edit_json(&manifest, |m| m["study_archived"][key] = value.clone());
        refused(
            &["reproduce", s(&archive), "--out", s(&out)],
            &[&format!("study_archived.{key}"), s(&manifest)],
        );
        assert!(!out.exists(), "{key}: wrote {}", out.display());
    }
    #[cfg(unix)]
    {
        std::fs::write(&manifest, &original).unwrap();
        std::os::unix::fs::symlink("/etc", archive.join("study/etc")).unwrap();
        edit_json(&manifest, |m| {
            m["study_archived"]["given"] = serde_json::json!(["study/etc/passwd"])
        });
        refused(
            &["reproduce", s(&archive), "--out", s(&out)],
            &["study_archived.given", "symbolic link"],
        );
    }
    // An archived study that extends a file outside the archive.
    std::fs::write(&manifest, &original).unwrap();
    let resolved = archive.join("study/resolved.yaml");
    let text = std::fs::read_to_string(&resolved).unwrap();
    std::fs::write(&resolved, format!("extends: ../../secret.yaml\n{text}")).unwrap();
    refused(
        &["reproduce", s(&archive), "--out", s(&out)],
        &["extends", "inside"],
    );
    assert!(!out.exists());
}

#[test]
fn reproduce_refuses_results_without_the_cases_the_study_ran() {
    let dir = scratch("no_cases");
    let archive = quick_archive(&dir);
    let results = archive.join("results.json");
    let original = std::fs::read(&results).unwrap();
    edit_json(&results, |r| {
        r["cases"] = serde_json::json!({});
        r.as_object_mut().unwrap().remove("benchmark");
    });
    refused(&["reproduce", s(&archive)], &["results.json", "cases"]);
    std::fs::write(&results, &original).unwrap();
    edit_json(&results, |r| {
        r.as_object_mut().unwrap().remove("benchmark");
    });
    refused(&["reproduce", s(&archive)], &["results.json", "benchmark"]);
    std::fs::write(&results, &original).unwrap();
    // F takes D's modifications: F without D is no run of this study.
    edit_json(&results, |r| {
        r["cases"].as_object_mut().unwrap().remove("D");
    });
    refused(&["reproduce", s(&archive)], &["results.json", "`D`"]);
    std::fs::write(&results, &original).unwrap();
    edit_json(&results, |r| {
        r["cases"]["A"]["loads"].as_array_mut().unwrap().pop();
    });
    refused(&["reproduce", s(&archive)], &["cases.A.loads"]);
}

#[test]
fn reproduce_out_never_replaces_the_archive() {
    let dir = scratch("replace");
    let archive = quick_archive(&dir);
    refused(
        &["reproduce", s(&archive), "--out", s(&archive)],
        &["--out", "would replace"],
    );
    refused(
        &["reproduce", s(&archive), "--out", s(&dir)],
        &["--out", "would replace"],
    );
    assert!(archive.join("results.json").is_file());
}

#[test]
fn non_ascii_strings_from_archives_are_cut_on_characters() {
    let dir = scratch("non_ascii");
    let archive = quick_archive(&dir);
    edit_json(&archive.join("manifest.json"), |m| {
        m["git_revision"] = serde_json::json!("ééééééééééé-dirty");
    });
    let o = spurlab(&["diff", s(&archive), s(&archive)]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(String::from_utf8_lossy(&o.stdout).contains("éééééééééé-dirty"));
}

/// A partial archive holding only a `shard.json` built from `edit` of a plausible one.
fn shard_part(dir: &Path, name: &str, edit: impl FnOnce(&mut Value)) -> PathBuf {
    let part = dir.join(name);
    std::fs::create_dir_all(&part).unwrap();
    let mut v = serde_json::json!({
        "format": "spurlab-shard",
        "schema": 1,
        "shard": {"index": 0, "count": 2},
        "study_path": repo("studies/paper-quick.yaml"),
        "study_blake3": "0".repeat(64),
        "cases": ["A"],
        "units": {"cases": ["A"], "samples": {}},
        "payload_blake3": "0".repeat(64),
        "host": null,
        "slurm_job": null,
        "run": read_json(&repo("reports/paper-quick/manifest.json")),
    });
    edit(&mut v);
    std::fs::write(part.join("shard.json"), v.to_string()).unwrap();
    part
}

#[test]
fn crafted_shard_manifests_are_refused_before_anything_is_allocated() {
    let dir = scratch("shards");
    for (count, index) in [(0u64, 0u64), (1_000_000_000_000, 0), (2, 5)] {
        let parts: Vec<PathBuf> = (0..2)
            .map(|k| {
                shard_part(&dir, &format!("c{count}-{k}"), |v| {
                    v["shard"] = serde_json::json!({"index": index + k, "count": count})
                })
            })
            .collect();
        refused(
            &["merge", s(&parts[0]), s(&parts[1])],
            &["shard.json: shard", "1 ≤ N ≤ 10000"],
        );
    }
    let huge = shard_part(
        &dir,
        "samples",
        |v| {
            v["units"] =
                serde_json::json!({"cases": ["A"], "samples": {"A": [[0, 1_000_000_000_000u64]]}})
        },
    );
    refused(
        &["merge", s(&huge)],
        &["units: lists 1000000000000 samples"],
    );
    let other = shard_part(&dir, "other", |v| {
        v["shard"]["index"] = 1.into();
    });
    let accents = shard_part(&dir, "accents", |v| {
        v["study_blake3"] = "é".repeat(40).into();
    });
    edit_json(&other.join("shard.json"), |v| {
        v["study_blake3"] = "é".repeat(40).into();
    });
    refused(&["merge", s(&accents), s(&other)], &["has changed", "éééé"]);
}

#[test]
fn counts_on_the_command_line_are_bounded() {
    let dir = scratch("counts");
    let study = repo("studies/paper-quick.yaml");
    let target = ["--case", "A", "--load", "p66"];
    let huge = "18446744073709551615";
    let mut ste = vec!["ste", s(&study), "--positions", huge];
    ste.extend(target);
    refused(&ste, &["--positions", "1001"]);
    let mut ste = vec!["ste", s(&study), "--positions", "100000"];
    ste.extend(target);
    refused(&ste, &["--positions"]);
    for n in [huge, "100000000000"] {
        for command in ["sweep", "frf"] {
            let mut args = vec![command, s(&study), "--speeds", n];
            args.extend(target);
            refused(&args, &["--speeds"]);
        }
    }
    let out = dir.join("job");
    refused(
        &["slurm", s(&study), "--shards", huge, "--out", s(&out)],
        &["--shards"],
    );
    assert!(!dir.join("job.slurm").exists(), "left a half-written job");
    refused(&["run", s(&study), "--shard", "0/100000000"], &["--shard"]);
    refused(&["run", s(&study), "--threads", huge], &["--threads"]);
}

#[test]
fn init_refuses_shifts_that_are_not_numbers_naming_the_shift() {
    let dir = scratch("init");
    let out = dir.join("s.yaml");
    for shift in ["nan,0", "0,inf", "0,-inf", "1e300,0"] {
        let err = refused(
            &[
                "init",
                s(&out),
                "--teeth",
                "20,40",
                "--module",
                "3",
                "--face-width",
                "20",
                "--torque",
                "100",
                "--shift",
                shift,
            ],
            &["--shift"],
        );
        assert!(!err.contains("--center-distance"), "{shift}: {err}");
        assert!(!out.exists());
    }
}

#[test]
fn harmonics_are_checked_against_the_positions() {
    let dir = scratch("harmonics");
    let base = repo("studies/paper-quick.yaml");
    let study = dir.join("h.yaml");
    std::fs::write(
        &study,
        format!(
            "extends: {}\nste: {{positions: 13}}\nobjectives:\n  ste_h7: {{harmonics: 6}}\n  \
             ste_h7_loads: {{harmonics: 6}}\n  ste_h7_loads_p90: {{harmonics: 6}}\n  \
             ste_h7_tilts: {{harmonics: 6}}\n",
            base.display()
        ),
    )
    .unwrap();
    // `check` accepts it, and then so does the engine: the peak-to-peak objective keeps the
    // harmonics that 13 positions resolve (6), not the default 7 that panicked.
    let o = spurlab(&["check", s(&study)]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let loaded = ::spurlab::study::load(&study).unwrap();
    assert!(loaded.objectives.values().all(|o| o.harmonics <= 6));
    std::fs::write(
        &study,
        format!("extends: {}\nste: {{positions: 13}}\n", base.display()),
    )
    .unwrap();
    refused(
        &["check", s(&study)],
        &["objectives.ste_h7.harmonics", "1..=6"],
    );
}

#[test]
fn errors_in_an_extending_file_name_that_file_with_line_and_column() {
    let dir = scratch("extending");
    let base = repo("studies/paper.yaml");
    let head = format!("extends: {}\n", base.display());
    for (what, body) in [
        ("duplicate", "name: a\nname: b\n"),
        ("syntax", "name: a\nste: {mesh: coarse\n"),
        ("second document", "name: a\n---\nname: b\n"),
    ] {
        let study = dir.join(format!("{}.yaml", what.replace(' ', "_")));
        std::fs::write(&study, format!("{head}{body}")).unwrap();
        let err = refused(&["check", s(&study)], &[s(&study)]);
        assert!(!err.contains("unknown field `extends`"), "{what}: {err}");
        if what != "second document" {
            assert!(
                err.contains("line") && err.contains("column"),
                "{what}: {err}"
            );
        }
    }
    // In the base file, the base file is named.
    let bad_base = dir.join("base.yaml");
    std::fs::write(&bad_base, "name: a\nname: b\n").unwrap();
    let study = dir.join("on_bad_base.yaml");
    std::fs::write(&study, "extends: base.yaml\n").unwrap();
    refused(&["check", s(&study)], &[s(&bad_base), "line"]);
}

#[test]
fn deeply_nested_yaml_is_refused_fast() {
    let depth = 100_000;
    let text = format!("title: {}x{}\n", "{a: ".repeat(depth), "}".repeat(depth));
    let study = scratch_study("deep", &text);
    let started = std::time::Instant::now();
    refused(&["check", s(&study)], &["nested more than", "line 1"]);
    assert!(
        started.elapsed().as_secs_f64() < 5.0,
        "{:?}",
        started.elapsed()
    );
}

#[test]
fn a_name_too_long_for_a_file_name_is_refused() {
    let name = "n".repeat(250);
    let text = crate::util::paper_with("name: paper\n", &format!("name: {name}\n"));
    rejects("long_name", &text, &["name", "longer than"]);
}

#[test]
fn files_that_are_not_regular_files_are_refused_before_reading() {
    let dir = scratch("special");
    refused(&["check", s(&dir)], &["not a regular file", "directory"]);
    #[cfg(unix)]
    {
        refused(&["check", "/dev/zero"], &["not a regular file", "device"]);
        let fifo = dir.join("fifo.yaml");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            refused(&["check", s(&fifo)], &["named pipe"]);
            let study = dir.join("on_fifo.yaml");
            std::fs::write(&study, "extends: fifo.yaml\nname: x\n").unwrap();
            refused(&["check", s(&study)], &["extends", "named pipe"]);
        }
    }
    let big = dir.join("big.yaml");
    std::fs::write(&big, format!("name: x\n#{}\n", "x".repeat(2 << 20))).unwrap();
    refused(&["check", s(&big)], &["bytes, more than"]);
}

#[test]
fn physically_absurd_values_are_refused_with_their_range() {
    let paper = crate::util::paper_text();
    let first = |from: &str, to: &str| paper.replacen(from, to, 1);
    rejects(
        "youngs_1e300",
        &first("youngs_modulus_mpa: 206000", "youngs_modulus_mpa: 1e300"),
        &[
            "pair.pinion.youngs_modulus_mpa",
            "outside",
            "linear elastic",
        ],
    );
    rejects(
        "face_1e12",
        &paper.replace("face_width_mm: 20.0", "face_width_mm: 1e12"),
        &["pair.pinion.face_width_mm", "outside [0.1, 5000]"],
    );
    rejects(
        "torque_1e12",
        &first("torque_nm: 470.0", "torque_nm: 1e12"),
        &["loads[0].torque_nm", "outside"],
    );
    // Within the torque's own range, but a tooth deflection of modules: the load intensity.
    rejects(
        "torque_1e6",
        &first("torque_nm: 470.0", "torque_nm: 1e6"),
        &["loads[0].torque_nm", "load intensity", "small-displacement"],
    );
    rejects(
        "poisson_0.495",
        &first("poisson_ratio: 0.3", "poisson_ratio: 0.495"),
        &["pair.pinion.poisson_ratio"],
    );
    rejects(
        "samples_huge",
        &paper.replacen("  samples: 200", "  samples: 100000000000", 1),
        &["tolerance.samples", "1..=100000"],
    );
}

#[test]
fn values_near_the_edge_of_their_range_are_warned_about() {
    let text = crate::util::paper_text().replacen(
        "youngs_modulus_mpa: 206000",
        "youngs_modulus_mpa: 30000",
        1,
    );
    let path = scratch_study("polymer", &text);
    let o = spurlab(&["check", s(&path)]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        err.contains("warning: pair.pinion.youngs_modulus_mpa: 30000 is outside the usual"),
        "{err}"
    );
    // None of the committed studies is near an edge.
    for study in ["paper", "paper-quick", "paper-pem", "nasa-hcr", "nasa-lcr"] {
        let o = spurlab(&["check", s(&repo(&format!("studies/{study}.yaml")))]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "{study}: {err}");
        assert!(!err.contains("outside the usual"), "{study}: {err}");
    }
}

#[test]
fn a_closed_pipe_ends_the_command_quietly() {
    for args in [
        vec!["geometry", "studies/paper.yaml"],
        vec!["geometry", "studies/paper.yaml", "--json"],
        vec!["check", "studies/paper.yaml"],
    ] {
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_spurlab"))
            .args(&args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {err}");
        assert!(
            !err.contains("panicked") && !err.contains("error"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn lists_that_name_the_same_thing_twice_are_refused() {
    rejects(
        "load_twice",
        &paper_with(
            "loads: [nominal, p66, p33]\n    title: \"mean of the first 7 STE harmonics over three loads (case D)\"",
            "loads: [nominal, p66, p66]\n    title: \"mean of the first 7 STE harmonics over three loads (case D)\"",
        ),
        &["objectives.ste_h7_loads.loads", "`p66` is named twice"],
    );
    rejects(
        "compare_itself",
        &paper_with(
            "objective: ste_pp, optimizer: ga, compare: [cmaes]",
            "objective: ste_pp, optimizer: ga, compare: [cmaes, ga]",
        ),
        &["optimize.compare", "`ga` is named twice"],
    );
}

#[cfg(target_os = "linux")]
#[test]
fn a_full_disk_is_an_error_message_and_exit_1() {
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full");
    let Ok(full) = full else { return };
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_spurlab"))
        .args(["geometry", "studies/paper.yaml", "--json"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(full)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("writing to standard output") && !err.contains("panicked"),
        "{err}"
    );
}

#[test]
fn counts_of_the_dynamics_settings_are_bounded() {
    let base = repo("studies/paper.yaml");
    for (change, field) in [
        (
            "frf: {max_points: 1000000000000}",
            "dynamics.frf.max_points",
        ),
        (
            "sweep: {record_periods: 4294967295}",
            "dynamics.sweep.record_periods",
        ),
        (
            "sweep: {max_steps: 18446744073709551615}",
            "dynamics.sweep.max_steps",
        ),
    ] {
        let study = scratch_study(
            &field.replace('.', "_"),
            &format!("extends: {}\ndynamics: {{{change}}}\n", base.display()),
        );
        refused(&["check", s(&study)], &[field, "must lie in 1..="]);
    }
}

#[test]
fn sweep_speeds_and_the_perturbed_start_outside_their_ranges_are_refused() {
    let start = "initial: {kind: perturbed, x_bar: 0.0, v_bar: 0.0}";
    for (from, to, needles) in [
        (
            "rpm_max: 25000",
            "rpm_max: 5.0e6",
            ["dynamics.sweep.rpm_max", "(0, 1e6]"],
        ),
        (
            "rpm_min: 500 ",
            "rpm_min: 30000 ",
            ["dynamics.sweep.rpm_max", "≥ rpm_min"],
        ),
        (
            start,
            "initial: {kind: perturbed, x_bar: 1.0e4, v_bar: 0.0}",
            ["dynamics.sweep.initial.x_bar", "half backlash"],
        ),
        (
            start,
            "initial: {kind: perturbed, x_bar: 0.0, v_bar: -1.0e300}",
            ["dynamics.sweep.initial.v_bar", "[-1000, 1000]"],
        ),
    ] {
        rejects("sweep range", &paper_with(from, to), &needles);
    }
    let objective = paper_with(
        "sweep: {speeds: 50, rtol: 1.0e-6, atol: 1.0e-8}   # the objective's",
        "sweep: {speeds: 50, rtol: 1.0e-6, atol: 1.0e-8, initial: {kind: perturbed, x_bar: 5000, \
         v_bar: 0}}   # the objective's",
    );
    rejects(
        "objective's start",
        &objective,
        &["objectives.dte_rms_loads.sweep.initial.x_bar"],
    );
}

/// A write that fails after the job folder is made leaves no folder: the folder's path is
/// as long as the system takes (PATH_MAX 4096 with its NUL), so `logs` can be made but
/// `shards.sbatch`, 9 bytes longer, cannot.
#[test]
fn slurm_leaves_no_half_written_job_when_a_write_fails() {
    let mut parent = scratch("slurm_write");
    let dir_len = 4086; // `…/job.slurm/logs` is 4091 bytes, `…/job.slurm/shards.sbatch` 4100
    while parent.as_os_str().len() + 1 + "job.slurm".len() < dir_len {
        let room = dir_len - parent.as_os_str().len() - 1 - "job.slurm".len();
        // Each component under 255 bytes, the last one fills the length exactly.
        let k = if room > 201 { 200 } else { room - 1 };
        parent.push("a".repeat(k));
    }
    assert_eq!(parent.join("job.slurm").as_os_str().len(), dir_len);
    std::fs::create_dir_all(&parent).unwrap();
    let study = repo("studies/paper-quick.yaml");
    let out = parent.join("job");
    let o = spurlab(&["slurm", s(&study), "--shards", "2", "--out", s(&out)]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("shards.sbatch") && !err.contains("panicked"),
        "{err}"
    );
    assert!(
        !parent.join("job.slurm").exists(),
        "left a half-written job"
    );
}

#[test]
fn an_archive_given_to_from_that_cannot_hold_the_design_is_refused_naming_it() {
    let dir = crate::util::scratch_dir("bad_input", "from-archive");
    let archive = quick_archive(&dir);
    let ste = |from: &Path, case: &str| {
        vec![
            "ste".to_string(),
            "--from".into(),
            s(from).into(),
            "--case".into(),
            case.into(),
            "--load".into(),
            "nominal".into(),
        ]
    };
    let run = |args: Vec<String>, needles: &[&str]| {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        refused(&args, needles)
    };
    run(ste(&dir.join("nope"), "D"), &["nope", "no such archive"]);
    run(
        ste(&archive, "Z"),
        &["results.json", "no case `Z`", "D_tip"],
    );
    run(ste(&archive, "A"), &["--case A", "not optimized"]);
    // A study given beside the archive must be the archive's.
    let mut args = ste(&archive, "D");
    args.insert(1, s(&repo("studies/paper.yaml")).into());
    run(
        args,
        &["paper.yaml", "not the study of the archive", "dynamics"],
    );
    // Without --from, an optimized case still says where its design is.
    refused(
        &[
            "ste",
            s(&repo("studies/paper-quick.yaml")),
            "--case",
            "D",
            "--load",
            "nominal",
        ],
        &["--case D", "--from ARCHIVE"],
    );
    // No study and no archive.
    let o = spurlab(&["ste", "--case", "D", "--load", "nominal"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn negative_lead_crowning_is_rejected() {
    let text = paper_with(
        "    poisson_ratio: 0.3\n  gear:",
        "    poisson_ratio: 0.3\n    lead_crowning_um: -5\n  gear:",
    );
    rejects(
        "negative_crowning",
        &text,
        &["pair.pinion.lead_crowning_um", "zero or positive"],
    );
}

#[test]
fn overlapping_end_reliefs_are_rejected() {
    let reliefs = "end_relief: {first: {length_mm: 12, magnitude_um: 5}, second: {length_mm: 10, \
                   magnitude_um: 5, shape: parabolic}}";
    let text = paper_with(
        "    poisson_ratio: 0.3\n  gear:",
        &format!("    poisson_ratio: 0.3\n    {reliefs}\n  gear:"),
    );
    rejects(
        "overlapping_end_reliefs",
        &text,
        &["pair.pinion.end_relief", "overlap", "20.000 mm"],
    );
}

#[test]
fn fewer_than_one_face_slice_is_rejected() {
    let text = paper_with("  positions: 15", "  positions: 15\n  face_slices: 0");
    rejects("no_slices", &text, &["ste.face_slices", "1..=200", "got 0"]);
}

#[test]
fn a_tilt_beyond_the_contact_search_is_rejected() {
    // Out of range on its own.
    let text = paper_with(
        "{name: p66, torque_nm: 310.2}",
        "{name: p66, torque_nm: 310.2, misalignment_um: 150}",
    );
    rejects(
        "misalignment_range",
        &text,
        &["loads[1].misalignment_um", "150 is outside [-100, 100]"],
    );
    // In range, but with the helix slope deviations the net tilt opens the far end of the
    // face beyond the contact search distance.
    let text = paper_with(
        "    poisson_ratio: 0.3\n  gear:",
        "    poisson_ratio: 0.3\n    f_hb_um: 60\n  gear:",
    )
    .replace(
        "{name: p66, torque_nm: 310.2}",
        "{name: p66, torque_nm: 310.2, misalignment_um: 50}",
    );
    rejects(
        "net_tilt",
        &text,
        &[
            "loads[1].misalignment_um",
            "net tilt",
            "110.000 µm",
            "contact search distance 100 µm",
        ],
    );
    let text = paper_with(
        "misalignments_um: [0, 10, 20]       # ISO",
        "misalignments_um: [0, 10, -120]       # ISO",
    );
    rejects(
        "objective_misalignment",
        &text,
        &["objectives.ste_h7_tilts.misalignments_um[2]", "outside"],
    );
}

#[test]
fn bad_misalignment_lists_and_lead_optimization_are_rejected() {
    let text = paper_with(
        "misalignments_um: [0, 10, 20]       # ISO",
        "misalignments_um: []       # ISO",
    );
    rejects(
        "empty_misalignments",
        &text,
        &["objectives.ste_h7_tilts.misalignments_um", "at least one"],
    );
    let text = paper_with(
        "misalignments_um: [0, 10, 20]       # the objective's",
        "misalignments_um: [0, 10, 10]       # the objective's",
    );
    rejects(
        "repeated_misalignment",
        &text,
        &["cases.H.misalignments_um[2]", "given twice"],
    );
    let text = paper_with("    lead_crowning: {min_um: 0, max_um: 40}", "");
    rejects(
        "lead_without_box",
        &text,
        &["cases.H.optimize.lead", "lead_crowning"],
    );
}

/// The Monte-Carlo runs across the face (with drawn tilts where the tolerances have them), so
/// a misaligned first load, once refused, is a valid study.
#[test]
fn a_monte_carlo_on_a_misaligned_load_is_accepted() {
    let text = paper_with(
        "{name: nominal, torque_nm: 470.0}",
        "{name: nominal, torque_nm: 470.0, misalignment_um: 10}",
    );
    let path = scratch_study("misaligned_monte_carlo", &text);
    let out = spurlab(&["check", path.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The paper's case D_stress constraint, to be broken below.
const D_STRESS_CONSTRAINT: &str = "{measure: root_stress_max, at_most: case A}";

#[test]
fn a_constraint_on_an_unknown_measure_is_named() {
    let text = paper_with(
        D_STRESS_CONSTRAINT,
        "{measure: root_stres_max, at_most: case A}",
    );
    rejects(
        "constraint_measure",
        &text,
        &[
            "cases.D_stress.optimize.constraints",
            "measure",
            "unknown variant `root_stres_max`",
        ],
    );
}

#[test]
fn a_constraint_limit_in_the_wrong_unit_or_from_no_case_is_named() {
    let text = paper_with(
        D_STRESS_CONSTRAINT,
        "{measure: root_stress_max, at_most_um: 500}",
    );
    rejects(
        "constraint_unit",
        &text,
        &[
            "cases.D_stress.optimize.constraints[0].at_most_um",
            "at_most_mpa",
        ],
    );
    let text = paper_with(
        D_STRESS_CONSTRAINT,
        "{measure: root_stress_max, at_most: case Z}",
    );
    rejects(
        "constraint_case",
        &text,
        &[
            "cases.D_stress.optimize.constraints[0].at_most",
            "case NAME",
        ],
    );
}

#[test]
fn a_negative_or_too_wide_tilt_tolerance_is_rejected() {
    for (name, key, v) in [
        ("f_hb_negative", "f_hb_um", "-1"),
        ("f_ma_wide", "f_ma_um", "40"),
    ] {
        let text = paper_with("# section 4.4\n", &format!("# section 4.4\n  {key}: {v}\n"));
        rejects(
            name,
            &text,
            &[&format!("tolerance.{key}"), "outside [0, 25]"],
        );
    }
}

#[test]
fn an_influence_coupling_of_no_length_is_rejected() {
    for (name, length) in [("influence_zero", "0"), ("influence_negative", "-2")] {
        let text = paper_with(
            "  positions: 15",
            &format!("  positions: 15\n  face_coupling: {{law: influence, length_mm: {length}}}"),
        );
        rejects(
            name,
            &text,
            &["ste.face_coupling.length_mm", "must be positive"],
        );
    }
}
