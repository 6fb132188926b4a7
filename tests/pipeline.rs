use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use crate::util::spurlab;

fn quick_study() -> &'static str {
    concat!(env!("CARGO_MANIFEST_DIR"), "/studies/paper-quick.yaml")
}

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("pipeline");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Runs the quick study once with 1 and once with 2 threads (shared by the tests below).
fn quick_runs() -> &'static (PathBuf, PathBuf) {
    static RUNS: OnceLock<(PathBuf, PathBuf)> = OnceLock::new();
    RUNS.get_or_init(|| {
        let run = |threads: &str| {
            let out = scratch(&format!("quick-{threads}"));
            let o = spurlab(&[
                "run",
                quick_study(),
                "--out",
                out.to_str().unwrap(),
                "--threads",
                threads,
            ]);
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            out
        };
        (run("1"), run("2"))
    })
}

fn results(dir: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("results.json")).unwrap()).unwrap()
}

#[test]
fn quick_study_exercises_every_stage() {
    let (dir, _) = quick_runs();
    let r = results(dir);
    let cases = r["cases"].as_object().unwrap();
    for name in ["A", "B", "C", "D", "E", "F", "D_paper", "E_paper"] {
        let case = &cases[name];
        let objectives = case["objectives"].as_object().unwrap();
        for o in ["ste_pp", "ste_h7", "ste_h7_loads", "dte_rms_loads"] {
            let v = objectives[o].as_f64().unwrap();
            assert!(v.is_finite() && v > 0.0, "{name}.{o} = {v}");
        }
        for load in case["loads"].as_array().unwrap() {
            let ste = &load["ste"];
            assert_eq!(ste["ste_um"].as_array().unwrap().len(), 15);
            assert!(ste["k0_n_per_m"].as_f64().unwrap() > 1e8);
            assert_eq!(ste["stiffness_harmonics"].as_array().unwrap().len(), 7);
            // The reference compliance (uncoupled teeth) beside it: a softer double contact,
            // so a larger unmodified peak-to-peak.
            let reference = &load["reference_ste"];
            assert_eq!(reference["compliance"], "potential_energy");
            assert_eq!(reference["ste_um"].as_array().unwrap().len(), 15);
            if name == "A" {
                let pp = |s: &serde_json::Value| s["peak_to_peak_um"].as_f64().unwrap();
                assert!(
                    pp(reference) > 1.3 * pp(ste),
                    "{name}: {reference} vs {ste}"
                );
            }
            let sweep = &load["sweep"];
            for key in [
                "rpm",
                "mesh_frequency_ratio",
                "rms",
                "max",
                "min",
                "mean",
                "steady",
            ] {
                assert_eq!(sweep[key].as_array().unwrap().len(), 24, "{name}: {key}");
            }
            for key in [
                "zeta",
                "lambda_b",
                "t_bar",
                "backside_phase_rad",
                "k_bar",
                "omega_n_rad_s",
                "backlash_m",
            ] {
                assert!(!sweep["model"][key].is_null(), "{name}: model.{key}");
            }
        }
    }
    for name in ["B", "C", "D", "E"] {
        let opt = &cases[name]["optimization"];
        assert_eq!(opt["method"], "ga");
        assert!(opt["evaluations"].as_u64().unwrap() > 0);
        assert!(!opt["history"].as_array().unwrap().is_empty());
        let best = opt["best_objective"].as_f64().unwrap();
        let objective = opt["objective"].as_str().unwrap();
        let reported = cases[name]["objectives"][objective].as_f64().unwrap();
        assert!(
            (best - reported).abs() <= 1e-9 * best.abs(),
            "{name}: {best} vs {reported}"
        );
        assert_eq!(cases[name]["comparison"][0]["method"], "cmaes");
        assert!(opt["best_parameters"]["pinion"]["tip_magnitude_mm"].is_number());
    }
    let mc = &cases["F"]["monte_carlo"];
    assert_eq!(mc["samples"], 6);
    for key in ["rms_median", "rms_p05", "rms_p95"] {
        assert_eq!(mc[key].as_array().unwrap().len(), 24, "{key}");
    }
    assert!(mc["probability_below_case_a"].as_f64().is_some());
    assert!(cases["A"]["loads"][0]["continuation"]["down"]["rms"].is_array());
    let m: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(m["threads"], 1);
    assert!(m["stages"].as_array().unwrap().len() > 5);
    assert_eq!(m["study_file_blake3"].as_str().unwrap().len(), 64);
}

#[test]
fn results_are_byte_identical_for_1_and_2_threads() {
    let (one, two) = quick_runs();
    let a = std::fs::read(one.join("results.json")).unwrap();
    let b = std::fs::read(two.join("results.json")).unwrap();
    assert!(a == b, "results.json differs between 1 and 2 threads");
    let o = spurlab(&["diff", one.to_str().unwrap(), two.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
}

#[test]
fn another_seed_gives_a_readable_list_of_differences() {
    let (one, _) = quick_runs();
    let out = scratch("quick-seed");
    let o = spurlab(&[
        "run",
        quick_study(),
        "--out",
        out.to_str().unwrap(),
        "--only",
        "B",
        "--seed",
        "7",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = spurlab(&[
        "diff",
        one.to_str().unwrap(),
        out.to_str().unwrap(),
        "--full",
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("seed: 20081001 -> 7"), "{stdout}");
    assert!(stdout.contains("cases.B.optimization"), "{stdout}");
    assert!(stdout.contains("cases.A: removed"), "{stdout}");
}

#[test]
fn diff_of_bad_input_exits_2() {
    let o = spurlab(&["diff", "/nonexistent/a", "/nonexistent/b"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn quick_study_matches_its_committed_reference() {
    let (one, _) = quick_runs();
    let reference = concat!(env!("CARGO_MANIFEST_DIR"), "/reports/paper-quick");
    // rtol 1e-6: the archive is regenerated on this machine kind, but a CPU with other SIMD
    // paths (faer dispatches at run time) rounds the FE sums differently, and steady-state
    // detection turns such last-bit changes into differences of order 1e-9.
    let o = spurlab(&["diff", reference, one.to_str().unwrap(), "--rtol", "1e-6"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "the quick study moved from reports/paper-quick (regenerate it with \
         `cargo run --release -- run studies/paper-quick.yaml` if the change is intended):\n{}",
        String::from_utf8_lossy(&o.stdout)
    );
}

/// `spurlab report` renders a run's archive again, computing nothing: the pages must be the
/// run's own, byte for byte (the relief of an optimized case is rebuilt from its SI values in
/// results.json, not from the rounded degrees of paper Table 4's units).
#[test]
fn a_report_rendered_again_from_its_archive_is_the_runs_own() {
    let (one, _) = quick_runs();
    let again = scratch("rendered-again");
    let o = spurlab(&[
        "report",
        one.to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for page in ["index.html", "report.md"] {
        let run = std::fs::read_to_string(one.join(page)).unwrap();
        let rendered = std::fs::read_to_string(again.join(page)).unwrap();
        let differing: Vec<usize> = run
            .lines()
            .zip(rendered.lines())
            .enumerate()
            .filter(|(_, (a, b))| a != b)
            .map(|(i, _)| i + 1)
            .collect();
        assert!(
            run == rendered,
            "{page} rendered again differs from the run's own at lines {differing:?} \
             ({} against {} lines)",
            rendered.lines().count(),
            run.lines().count()
        );
    }
}

#[test]
fn a_killed_run_leaves_the_previous_report_intact() {
    let (one, _) = quick_runs();
    let out = scratch("killed");
    // A complete report first.
    let o = spurlab(&[
        "run",
        quick_study(),
        "--out",
        out.to_str().unwrap(),
        "--only",
        "A",
    ]);
    assert!(o.status.success());
    let before = std::fs::read(out.join("results.json")).unwrap();
    // Then a longer run killed midway.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_spurlab"))
        .args(["run", quick_study(), "--out", out.to_str().unwrap()])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(600));
    child.kill().unwrap();
    child.wait().unwrap();
    assert_eq!(std::fs::read(out.join("results.json")).unwrap(), before);
    assert!(out.join("index.html").exists() && out.join("manifest.json").exists());
    // The next run cleans up after the killed one and replaces the report.
    let o = spurlab(&[
        "run",
        quick_study(),
        "--out",
        out.to_str().unwrap(),
        "--only",
        "A",
    ]);
    assert!(o.status.success());
    let leftovers: Vec<_> = std::fs::read_dir(out.parent().unwrap())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with(".killed."))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    let _ = one;
}

/// The optimizer benchmark's run from the study's own seed is the case's own optimization:
/// same method, budget, streams, so the same best objective, bit for bit.
#[test]
fn the_benchmark_repeats_each_cases_own_optimization_from_the_studys_seed() {
    let (one, _) = quick_runs();
    let r = results(one);
    for case in ["B", "C", "D"] {
        let b = &r["benchmark"][case];
        assert_eq!(b["seeds"].as_array().unwrap().len(), 3);
        assert_eq!(b["seeds"][0], r["seed"]);
        let own = &r["cases"][case];
        for entry in [&own["optimization"], &own["comparison"][0]] {
            let runs = b["runs"]
                .as_array()
                .unwrap()
                .iter()
                .find(|x| x["optimizer"] == entry["optimizer"] && x["budget"] == 32)
                .unwrap();
            assert_eq!(runs["finals"][0], entry["best_objective"], "{case}");
            assert_eq!(runs["evaluations"][0], entry["evaluations"], "{case}");
        }
        // Three pairs of methods at each of the two budgets, p-values in [0, 1].
        let tests = b["tests"].as_array().unwrap();
        assert_eq!(tests.len(), 6);
        assert!(
            tests
                .iter()
                .all(|t| (0.0..=1.0).contains(&t["p"].as_f64().unwrap()))
        );
    }
}

/// Issue 23's constrained case: D_stress holds the root stress of both gears at or below case
/// A's at every load, checked on the stress along the path of its own analysis (not on the
/// optimizer's record); its objective beside D's and A's.
#[test]
fn the_constrained_case_holds_the_root_stress_of_case_a_at_every_load() {
    let (dir, _) = quick_runs();
    let r = results(dir);
    let case = |name: &str| &r["cases"][name];
    let peaks = |name: &str| -> Vec<(String, [f64; 2])> {
        case(name)["loads"]
            .as_array()
            .unwrap()
            .iter()
            .map(|l| {
                let p = &l["stress"]["root_stress_max_mpa"];
                (
                    l["name"].as_str().unwrap().to_string(),
                    [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()],
                )
            })
            .collect()
    };
    let (a, constrained) = (peaks("A"), peaks("D_stress"));
    assert_eq!(constrained.len(), 3);
    for (load, s) in &constrained {
        let (_, limit) = a.iter().find(|(l, _)| l == load).unwrap();
        for gear in 0..2 {
            assert!(
                s[gear] <= limit[gear],
                "{load}, gear {gear}: {} MPa above A's {} MPa",
                s[gear],
                limit[gear]
            );
        }
    }
    let optimization = &case("D_stress")["optimization"];
    let bounds = optimization["constraints"].as_array().unwrap();
    assert_eq!(bounds.len(), 6, "three loads, two gears");
    assert!(bounds.iter().all(|b| b["satisfied"] == true));
    let objective = |name: &str| case(name)["objectives"]["ste_h7_loads"].as_f64().unwrap();
    let (d, d_stress, unmodified) = (objective("D"), objective("D_stress"), objective("A"));
    eprintln!(
        "ste_h7_loads: D_stress {d_stress:.4} µm against D's {d:.4} µm and A's {unmodified:.4} µm"
    );
    // The unconstrained optimum is at least as good; the unmodified design is feasible, so the
    // constrained one is no worse than it.
    assert!(d <= d_stress, "D {d} against D_stress {d_stress}");
    assert!(
        d_stress <= unmodified,
        "D_stress {d_stress} against A {unmodified}"
    );
    // The quick GA's first generation holds no feasible design: the report warns, naming the
    // least-violating one, and no number is NaN.
    let first = &optimization["first_generation_infeasible"];
    assert!(first["violation"].as_f64().unwrap() > 0.0);
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(
        report.contains("first generation satisfied its constraints. The least violating"),
        "no warning in the report"
    );
    assert!(!report.contains("NaN"));
}
