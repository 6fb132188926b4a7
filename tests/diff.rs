use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

use crate::util::{repo, s};
use crate::util::{scratch_study, spurlab};

/// A scratch folder for one test (cleared first).
fn scratch(name: &str) -> PathBuf {
    crate::util::scratch_dir("diff", name)
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn read_json(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

/// Copies a folder tree.
fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let target = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_tree(&e.path(), &target);
        } else {
            std::fs::copy(e.path(), target).unwrap();
        }
    }
}

/// The number of SVG files in a folder (a report's `figures/` also holds style records).
fn svg_count(dir: &Path) -> usize {
    std::fs::read_dir(dir)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "svg")
        })
        .count()
}

/// `#RRGGBB` halfway to white, as OLD is drawn in an overlay.
fn lighter(hex: &str) -> String {
    let Some(digits) = hex.strip_prefix('#').filter(|d| d.len() == 6) else {
        return String::new();
    };
    let mut out = "#".to_string();
    for i in [0, 2, 4] {
        let Ok(v) = u16::from_str_radix(&digits[i..i + 2], 16) else {
            return String::new();
        };
        out += &format!("{:02X}", (v + 255) / 2);
    }
    out
}

/// The texts of an SVG that are numbers: its tick labels, in order.
fn tick_labels(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    doc.descendants()
        .filter(|n| n.is_text())
        .filter_map(|n| n.text())
        .map(str::trim)
        .filter(|t| t.replace('−', "-").parse::<f64>().is_ok())
        .map(str::to_string)
        .collect()
}

/// The mean of the numbers of an array (nulls, failed speeds, skipped).
fn mean(v: &Value) -> f64 {
    let xs: Vec<f64> = v
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_f64)
        .collect();
    xs.iter().sum::<f64>() / xs.len() as f64
}

/// The lines of the text summary's block of `group` (from its heading to the next blank line).
fn block<'t>(text: &'t str, group: &str) -> Vec<&'t str> {
    text.lines()
        .skip_while(|l| !l.starts_with(&format!("{group}: ")))
        .take_while(|l| !l.is_empty())
        .collect()
}

#[test]
fn an_archive_against_itself_has_no_differences() {
    let page = scratch("self").join("page");
    let a = repo("reports/paper-quick");
    let o = spurlab(&["diff", s(&a), s(&a), "--report", s(&page)]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("no differences"), "{text}");
    assert!(text.contains("the resolved studies are the same"), "{text}");
    assert_eq!(text.lines().count(), 4, "{text}");
    let html = std::fs::read_to_string(page.join("index.html")).unwrap();
    assert!(html.contains("No differences"), "the page says so");
    let figures = svg_count(&a.join("figures"));
    assert!(html.contains(&format!("All {figures} figures both archives have agree")));
    let md = std::fs::read_to_string(page.join("report.md")).unwrap();
    assert!(md.contains("No differences"));
    let summary = read_json(&page.join("diff.json"));
    assert_eq!(summary["beyond"], 0);
    assert_eq!(summary["other"], 0);
}

#[test]
fn a_damping_change_shows_in_the_rms_case_by_case() {
    let dir = scratch("damping");
    let study = scratch_study(
        "quick-damping",
        &format!(
            "extends: {}\nname: quick-damping\ndynamics: {{damping_ratio: 0.012}}\n",
            s(&repo("studies/paper-quick.yaml"))
        ),
    );
    let new = dir.join("new");
    let o = spurlab(&["run", s(&study), "--out", s(&new)]);
    assert!(o.status.success(), "{}", stderr(&o));
    // OLD: the committed quick archive, the same study at the study's ζ = 0.01.
    let old = repo("reports/paper-quick");
    let (a, b) = (
        read_json(&old.join("results.json")),
        read_json(&new.join("results.json")),
    );
    assert_eq!(a["cases"]["A"]["loads"][0]["sweep"]["model"]["zeta"], 0.01);
    let page = dir.join("page");
    let o = spurlab(&["diff", s(&old), s(&new), "--report", s(&page)]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let text = stdout(&o);
    let o = spurlab(&["diff", s(&old), s(&new), "--json"]);
    assert_eq!(o.status.code(), Some(1));
    let summary: Value = serde_json::from_str(&stdout(&o)).unwrap();
    let html = std::fs::read_to_string(page.join("index.html")).unwrap();

    let mut checked = 0;
    for (case, result) in a["cases"].as_object().unwrap() {
        let group = format!("case {case}");
        let g = summary["groups"]
            .as_array()
            .unwrap()
            .iter()
            .find(|g| g["name"] == group.as_str())
            .unwrap_or_else(|| panic!("no group {group}"));
        let lines = block(&text, &group);
        assert!(!lines.is_empty(), "{group} is not in the summary:\n{text}");
        for (i, load) in result["loads"].as_array().unwrap().iter().enumerate() {
            if load.get("sweep").is_none() {
                continue;
            }
            let name = load["name"].as_str().unwrap();
            // Δ % of the speed-averaged RMS, from the two results.json files.
            let rms = |r: &Value| mean(&r["cases"][case]["loads"][i]["sweep"]["rms"]);
            let (x, y) = (rms(&a), rms(&b));
            let expected = 100.0 * (y - x) / x.abs();
            assert!(
                expected.abs() > 1e-6,
                "{group} {name}: damping moved nothing"
            );
            let label = format!("DTE RMS/b, speed mean, {name}");
            let h = g["headlines"]
                .as_array()
                .unwrap()
                .iter()
                .find(|h| h["label"] == label.as_str())
                .unwrap_or_else(|| panic!("{group}: no headline {label}"));
            let got = h["delta_percent"].as_f64().unwrap();
            assert!(
                (got - expected).abs() <= 1e-9 * expected.abs(),
                "{group} {name}: Δ % {got} against {expected} from the files"
            );
            // The text and the page show it, three digits, signed.
            let cell = spurlab::report::format_sig(expected, 3);
            let cell = if expected > 0.0 {
                format!("+{cell}")
            } else {
                cell
            };
            assert!(
                lines
                    .iter()
                    .any(|l| l.contains(&label) && l.trim_end().ends_with(&cell)),
                "{group}: `{label} … {cell}` not in\n{}",
                lines.join("\n")
            );
            assert!(html.contains(&format!("<td class=\"num-col\">{cell}</td>")));
            let sweep = g["stages"]
                .as_array()
                .unwrap()
                .iter()
                .find(|st| st["name"] == format!("sweep {name}").as_str())
                .unwrap();
            assert!(sweep["beyond"].as_u64().unwrap() > 0);
            checked += 1;
        }
        // The statics did not move, except perhaps where the profile is an optimum of the DTE
        // (the quick study's small GA may land on the same design under either damping).
        let dynamic_optimum = result["optimization"]["objective"]
            .as_str()
            .is_some_and(|o| o.starts_with("dte_"));
        for st in g["stages"].as_array().unwrap() {
            let stage = st["name"].as_str().unwrap();
            if stage.starts_with("STE ") && !dynamic_optimum {
                assert_eq!(st["beyond"].as_u64(), Some(0), "{group} {stage}");
            }
        }
        assert!(html.contains(&format!("Headline quantities of {group}.")));
    }
    assert!(checked >= 9, "{checked} sweeps checked");

    // Every overlay parses as SVG and holds both sides: NEW in its colours, OLD in a lighter
    // shade of one of them, and OLD's grey legend sample. OLD (the committed archive) may
    // predate style records; NEW's record then gives the axes, so that an overlay on fixed
    // ranges has the very tick labels of NEW's own figure (a log axis stays log).
    let ids: Vec<String> = std::fs::read_dir(old.join("data"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .map(|n| n.trim_end_matches(".csv").to_string())
        .collect();
    let figures = svg_count(&old.join("figures"));
    assert_eq!(ids.len(), figures);
    let old_styled = old
        .join("figures")
        .join(format!("{}.style.json", ids[0]))
        .exists();
    let mut same_axes = 0;
    for id in &ids {
        let svg = std::fs::read_to_string(page.join("figures").join(format!("{id}.svg")))
            .unwrap_or_else(|e| panic!("{id}: {e}"));
        let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{id}: {e}"));
        let colours: Vec<String> = doc
            .descendants()
            .flat_map(|n| [n.attribute("stroke"), n.attribute("fill")])
            .flatten()
            .map(str::to_uppercase)
            .collect();
        assert!(
            colours.iter().any(|c| c == "#787878"),
            "{id}: no OLD sample"
        );
        assert!(
            colours.iter().any(|c| colours.contains(&lighter(c))),
            "{id}: no OLD series in a lighter shade of a NEW colour"
        );
        assert!(svg.contains(">\nOLD\n<"), "{id}: OLD not in the legend");
        let csv = std::fs::read_to_string(page.join("data").join(format!("{id}.csv"))).unwrap();
        assert!(csv.lines().any(|l| l.starts_with("old,")), "{id}");
        assert!(csv.lines().any(|l| l.starts_with("new,")), "{id}");
        let style = read_json(&new.join("figures").join(format!("{id}.style.json")));
        if !old_styled && !style["x"]["range"].is_null() && !style["y"]["range"].is_null() {
            let original =
                std::fs::read_to_string(new.join("figures").join(format!("{id}.svg"))).unwrap();
            assert_eq!(tick_labels(&svg), tick_labels(&original), "{id}");
            same_axes += 1;
        }
    }
    assert!(
        old_styled || same_axes >= 3,
        "{same_axes} overlays on fixed ranges"
    );
    assert!(html.contains(&format!(
        "of the {figures} figures both archives have differ"
    )));
}

#[test]
fn paper_against_paper_pem_fits_one_screen_per_case() {
    let o = spurlab(&[
        "diff",
        s(&repo("reports/paper")),
        s(&repo("reports/paper-pem")),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let text = stdout(&o);
    let results = read_json(&repo("reports/paper/results.json"));
    for case in results["cases"].as_object().unwrap().keys() {
        let lines = block(&text, &format!("case {case}"));
        assert!(!lines.is_empty(), "case {case} missing:\n{text}");
        // A screen: a 50-line terminal.
        assert!(
            lines.len() <= 50,
            "case {case}: {} lines, more than a screen:\n{}",
            lines.len(),
            lines.join("\n")
        );
        assert!(lines.iter().any(|l| l.contains("objective ste_pp")));
    }
    // Today's complete list is still there.
    let o = spurlab(&[
        "diff",
        s(&repo("reports/paper")),
        s(&repo("reports/paper-pem")),
        "--full",
    ]);
    let full = stdout(&o);
    assert!(full.lines().count() > 90_000);
    assert!(full.contains("cases.A.objectives.ste_pp: "));
}

#[test]
fn the_quick_archive_reproduces_itself_without_its_study_files() {
    let dir = scratch("reproduce");
    let copy = dir.join("paper-quick");
    copy_tree(&repo("reports/paper-quick"), &copy);
    let reproduce = |archive: &Path| {
        std::process::Command::new(env!("CARGO_BIN_EXE_spurlab"))
            .args(["reproduce", s(archive)])
            .current_dir(&dir)
            .output()
            .unwrap()
    };
    // Run from a folder without studies/: the archive holds all it needs.
    assert!(!dir.join("studies").exists());
    let o = reproduce(&copy);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("byte-identical"), "{}", stdout(&o));

    // A tampered results.json does not reproduce, and the summary says where.
    let file = copy.join("results.json");
    let mut r = read_json(&file);
    let pp = r["cases"]["B"]["objectives"]["ste_pp"].as_f64().unwrap();
    r["cases"]["B"]["objectives"]["ste_pp"] = Value::from(pp * 1.01);
    std::fs::write(&file, serde_json::to_string_pretty(&r).unwrap() + "\n").unwrap();
    let o = reproduce(&copy);
    assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("did not reproduce"), "{text}");
    let b = block(&text, "case B");
    assert!(
        b.iter()
            .any(|l| l.contains("objectives.ste_pp") && l.contains("-0.990 %")),
        "{text}"
    );
}

#[test]
fn bad_archives_exit_2_naming_the_file() {
    let dir = scratch("bad");
    let good = repo("reports/paper-quick");
    let check = |args: &[&str], needles: &[&str]| {
        let o = spurlab(args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
        for n in needles {
            assert!(err.contains(n), "{args:?}: `{n}` not in {err}");
        }
    };
    let missing = dir.join("nope");
    check(&["diff", s(&good), s(&missing)], &[s(&missing)]);
    check(&["reproduce", s(&missing)], &[s(&missing)]);
    let bad = dir.join("bad");
    std::fs::create_dir_all(&bad).unwrap();
    std::fs::write(bad.join("results.json"), "{\"cases\": [1, 2,").unwrap();
    check(
        &["diff", s(&bad), s(&good)],
        &[s(&bad.join("results.json")), "invalid JSON"],
    );
    std::fs::write(bad.join("results.json"), "{\"schema\": 2, \"cases\": {}}").unwrap();
    check(
        &["diff", s(&good), s(&bad)],
        &[s(&bad.join("results.json")), "schema 2"],
    );
    let unreadable = dir.join("folder.json");
    std::fs::create_dir_all(unreadable.join("results.json")).unwrap();
    check(&["diff", s(&good), s(&unreadable)], &["results.json"]);
    // An archive from before archived studies cannot be reproduced, and says why.
    let old = dir.join("old");
    copy_tree(&good, &old);
    std::fs::remove_dir_all(old.join("study")).unwrap();
    let mut manifest = read_json(&old.join("manifest.json"));
    manifest.as_object_mut().unwrap().remove("study_archived");
    std::fs::write(
        old.join("manifest.json"),
        serde_json::to_string_pretty(&manifest).unwrap(),
    )
    .unwrap();
    check(
        &["reproduce", s(&old)],
        &[s(&old.join("manifest.json")), "holds no study"],
    );
}

/// The value at `path` (relative to `root`, as the summary writes it) on one side: OLD takes
/// the index before `→` of a matched pair, NEW the one after.
fn at<'v>(root: &'v Value, path: &str, new: bool) -> &'v Value {
    let mut v = root;
    for part in path.split('.') {
        let (key, indices) = part
            .split_once('[')
            .map_or((part, ""), |(k, _)| (k, &part[k.len()..]));
        if !key.is_empty() {
            v = &v[key];
        }
        for index in indices.split('[').filter(|i| !i.is_empty()) {
            let index = index.trim_end_matches(']');
            let (i, j) = index.split_once('→').unwrap_or((index, index));
            v = &v[if new { j } else { i }.parse::<usize>().unwrap()];
        }
    }
    v
}

#[test]
fn paper_against_paper_pem_is_led_by_the_study_and_not_by_noise() {
    let dir = scratch("paper-pem-page");
    let (old, new) = (repo("reports/paper"), repo("reports/paper-pem"));
    let o = spurlab(&["diff", s(&old), s(&new), "--report", s(&dir)]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    // The cause first: the compliance model and the reference model swapped.
    let text = stdout(&spurlab(&["diff", s(&old), s(&new)]));
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    for (what, page) in [("text", &text), ("report.md", &md)] {
        let head: Vec<&str> = page.lines().take(10).collect();
        let head = head.join("\n").replace('\\', "");
        assert!(head.contains("ste.compliance"), "{what}:\n{head}");
        assert!(
            head.contains("swapped with ste.reference_compliance"),
            "{what}:\n{head}"
        );
    }
    // No largest change is a phase wrap, a multiplier paired by index or a counter.
    let o = spurlab(&["diff", s(&old), s(&new), "--json"]);
    let summary: Value = serde_json::from_slice(&o.stdout).unwrap();
    let (a, b) = (
        read_json(&old.join("results.json")),
        read_json(&new.join("results.json")),
    );
    let counters = [
        "iterations",
        "evaluations",
        "stats",
        "seeds",
        "failures",
        "requests",
        "generation",
        "branch",
        "transient_periods",
    ];
    let mut largest = 0;
    for g in summary["groups"].as_array().unwrap() {
        let root = match g["name"].as_str().unwrap().strip_prefix("case ") {
            Some(case) => (&a["cases"][case], &b["cases"][case]),
            None => (&a, &b),
        };
        for st in g["stages"].as_array().unwrap() {
            let l = &st["largest"];
            let Some(path) = l["path"].as_str() else {
                continue;
            };
            largest += 1;
            let (x, y, rel) = (
                l["old"].as_f64().unwrap(),
                l["new"].as_f64().unwrap(),
                l["relative"].as_f64().unwrap(),
            );
            let keys = path.split('.').map(|k| k.split('[').next().unwrap());
            assert!(
                !keys
                    .clone()
                    .any(|k| counters.iter().any(|c| k.ends_with(c))),
                "a counter as a largest change: {path}"
            );
            if path.ends_with("_rad") {
                // Measured on the circle, relative to π, and not a wrap.
                let pi = std::f64::consts::PI;
                let d = (y - x + pi).rem_euclid(2.0 * pi) - pi;
                assert!((rel * pi - d).abs() < 1e-9, "{path}: {x} → {y}, {rel}");
                assert!(d.abs() > 1e-3, "{path}: a wrap");
            }
            if let Some((list, _)) = path.rsplit_once(".multipliers[") {
                // Had OLD the same multiplier elsewhere in its list, it was paired with it.
                let element = &path[..path.rfind(']').unwrap() + 1];
                let z = |v: &Value| (v[0].as_f64().unwrap(), v[1].as_f64().unwrap());
                let mine = z(at(root.1, element, true));
                let paired = z(at(root.0, element, false));
                let dist = |p: (f64, f64)| (p.0 - mine.0).hypot(p.1 - mine.1);
                let others = at(root.0, &format!("{list}.multipliers"), false);
                for m in others.as_array().unwrap() {
                    assert!(dist(z(m)) > 1e-6 || dist(paired) <= 1e-6, "{path}");
                }
            }
        }
    }
    assert!(largest > 100, "{largest} largest changes");
}
