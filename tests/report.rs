//! The report of a whole run: the quick paper study, and a small study without the paper's
//! cases, published values or tolerances, each written by `spurlab run` into a scratch folder
//! and checked file by file.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use crate::util::{scratch_study, spurlab};

/// A scratch folder for one test's outputs (cleared first) and the FE cache shared by the
/// tests of this module (the coarse compliance is computed once per target directory).
fn scratch(name: &str) -> (PathBuf, PathBuf) {
    let base = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("report");
    let out = base.join(name);
    let _ = std::fs::remove_dir_all(&out);
    (out, base.join("fe-cache"))
}

/// Runs `spurlab run study --out out --cache cache` and asserts success.
fn run(study: &Path, out: &Path, cache: &Path) {
    let o = spurlab(&[
        "run",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--cache",
        cache.to_str().unwrap(),
    ]);
    assert!(
        o.status.success(),
        "spurlab run failed: {}\n{}",
        String::from_utf8_lossy(&o.stderr),
        String::from_utf8_lossy(&o.stdout)
    );
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The ids of the figures written to `figures/`.
fn figure_ids(out: &Path) -> BTreeSet<String> {
    std::fs::read_dir(out.join("figures"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "svg"))
        .map(|p| p.file_stem().unwrap().to_str().unwrap().to_string())
        .collect()
}

/// The relative link targets `](target)` of a Markdown text.
fn markdown_links(md: &str) -> Vec<String> {
    let mut links = Vec::new();
    let mut rest = md;
    while let Some(i) = rest.find("](") {
        rest = &rest[i + 2..];
        if let Some(j) = rest.find(')') {
            links.push(rest[..j].to_string());
            rest = &rest[j..];
        }
    }
    links
}

/// Everything every report must satisfy: each figure's SVG parses as XML, is inline in
/// index.html under its anchor and has its CSV with a header and data; report.md links only to
/// files that exist; no unresolved cross reference or NaN anywhere. Returns the figure ids.
fn check_report(out: &Path) -> BTreeSet<String> {
    let html = read(&out.join("index.html"));
    let md = read(&out.join("report.md"));
    let ids = figure_ids(out);
    assert!(!ids.is_empty(), "no figures in {}", out.display());
    for id in &ids {
        assert!(
            id.bytes()
                .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-' || b == b'_'),
            "figure id {id:?}"
        );
        let svg = read(&out.join("figures").join(format!("{id}.svg")));
        roxmltree::Document::parse(&svg)
            .unwrap_or_else(|e| panic!("figures/{id}.svg is not XML: {e}"));
        assert!(
            html.contains(svg.trim()),
            "index.html does not hold the SVG of {id} inline"
        );
        assert!(html.contains(&format!("id=\"fig-{id}\"")), "anchor of {id}");
        let csv = read(&out.join("data").join(format!("{id}.csv")));
        let mut lines = csv.lines();
        assert!(
            lines
                .next()
                .is_some_and(|h| h.starts_with("series,kind,part,")),
            "data/{id}.csv header"
        );
        assert!(lines.next().is_some(), "data/{id}.csv has no rows");
    }
    let links = markdown_links(&md);
    assert!(
        links.len() >= 2 * ids.len(),
        "report.md links every figure and its data"
    );
    for link in &links {
        assert!(
            !link.contains("://"),
            "report.md links outside the folder: {link}"
        );
        // A cross reference links to a figure's or table's anchor, which index.html has.
        if let Some(anchor) = link.strip_prefix('#') {
            assert!(
                html.contains(&format!("id=\"{anchor}\"")),
                "report.md links to missing anchor {link}"
            );
            continue;
        }
        assert!(
            out.join(link).is_file(),
            "report.md links to missing {link}"
        );
    }
    for (name, text) in [("index.html", &html), ("report.md", &md)] {
        assert!(
            !text.contains("[[fig:") && !text.contains("[[tab:"),
            "{name}: cross reference"
        );
        assert!(!text.contains("NaN"), "{name} holds a NaN");
    }
    ids
}

/// The quick study renders every figure and table the paper's report needs.
#[test]
fn quick_paper_report_holds_every_figure_inline_with_data_and_valid_links() {
    let (out, cache) = scratch("paper-quick");
    let study = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/paper-quick.yaml");
    run(&study, &out, &cache);
    let ids = check_report(&out);
    for id in [
        "mesh-pinion",
        "ste-nominal",
        "ste-p33",
        "stiffness-nominal",
        "harmonics-nominal",
        "load-share-a-nominal",
        "ste-models-nominal",
        "dte-abc-nominal",
        "frf-a-nominal",
        "frf-d-p66",
        "frf-e-p33",
        "frf-e_worst-nominal",
        "continuation-a-nominal",
        "convergence-d",
        "convergence-e",
        "relief-pinion",
        "relief-gear",
        "monte-carlo-f",
        "k-chart-f-pinion",
        "k-chart-f-gear",
        "monte-carlo-g",
        "robust-g-against-d",
        "benchmark-ecdf-b",
        "benchmark-ecdf-c",
        "benchmark-ecdf-d",
        "face-h-nominal",
        "face-d-p33",
    ] {
        assert!(ids.contains(id), "figure {id} missing; have {ids:?}");
    }
    let html = read(&out.join("index.html"));
    for table in [
        "cases",
        "settings",
        "inputs",
        "gears",
        "pair",
        "ste-summary",
        "table4",
        "objectives",
        "monte-carlo-f-summary",
        "bifurcations-a",
        "worst-stable-e_worst",
        "robust-g-quantiles",
        "robust-g-relief",
        "face-k-h-beta",
        "benchmark-finals",
        "benchmark-targets",
        "benchmark-tests",
        "paper-checks",
        "timings",
    ] {
        assert!(
            html.contains(&format!("id=\"tab-{table}\"")),
            "table {table} missing"
        );
    }
    // The paper's values stand beside ours: Table 2's base radius, Table 4's tip relief.
    assert!(html.contains("39.467") && html.contains("60.61"));
    assert!(html.contains("D (paper)") && html.contains("E (paper)"));
    // The face section says what the crowning does over the tilts and why K_Hβ departs from ISO.
    assert!(html.contains("K_Hβ goes from") && html.contains("Why K_Hβ departs from ISO 6336-1"));
    // The outline: a section per result of the paper (8), beyond the paper (6, the tooth
    // stresses and the face width last), appendices A–F.
    let sections = html.matches("<section id=\"sec-").count();
    assert_eq!(sections, 20, "20 sections");
    let at = |s: &str| html.find(s).unwrap_or_else(|| panic!("no {s}"));
    assert!(at("id=\"sec-1\"") < at("id=\"tab-paper-checks\""));
    assert!(at("id=\"tab-paper-checks\"") < at("id=\"sec-2\""));
    assert!(at("id=\"sec-8\"") < at("class=\"part\">Beyond the paper<"));
    assert!(at("class=\"part\">Beyond the paper<") < at("class=\"part\">Appendices<"));
    assert!(at("class=\"part\">Appendices<") < at("id=\"sec-A\""));
    assert!(at("id=\"sec-A\"") < at("id=\"tab-bifurcations-a\""));
    // One frequency response, its summary of every load and one continuation in the main text;
    // the others, the convergence figures and the robust design's k-charts in appendices.
    let appendices = at("class=\"part\">Appendices<");
    for main in [
        "fig-frf-a-nominal",
        "tab-frf-summary",
        "fig-continuation-a-nominal",
        "fig-benchmark-ecdf-b",
        "tab-benchmark-tests",
        "fig-face-h-nominal",
        "tab-face-k-h-beta",
    ] {
        assert!(
            at(&format!("id=\"{main}\"")) < appendices,
            "{main} in an appendix"
        );
    }
    for detail in [
        "fig-frf-a-p66",
        "fig-frf-d-p66",
        "fig-frf-e_worst-nominal",
        "fig-convergence-d",
        "fig-benchmark-ecdf-c",
        "tab-benchmark-targets",
        "fig-k-chart-g-pinion",
        "fig-face-d-nominal",
        "fig-face-h-p33",
    ] {
        assert!(
            at(&format!("id=\"{detail}\"")) > appendices,
            "{detail} in the main text"
        );
    }
    robust_design_is_stated_against_the_nominal_one(&out);
}

/// The type-7 quantile of the finite values of a results.json array.
fn quantile_of(values: &serde_json::Value, q: f64) -> f64 {
    let mut v: Vec<f64> = values
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|x| x.as_f64())
        .collect();
    v.sort_by(f64::total_cmp);
    let h = (v.len() - 1) as f64 * q;
    let i = h.floor() as usize;
    let j = (i + 1).min(v.len() - 1);
    v[i] + (h - i as f64) * (v[j] - v[i])
}

/// Case G (robust) against case D through their independent Monte-Carlo runs (G's own, and
/// F's of D's design): the report's table holds the P10/P50/P90 that results.json gives, and
/// the text says whether G's P90 is below D's.
fn robust_design_is_stated_against_the_nominal_one(out: &Path) {
    let r: serde_json::Value = serde_json::from_str(&read(&out.join("results.json"))).unwrap();
    let md = read(&out.join("report.md"));
    let row = |start: &str| -> Vec<f64> {
        let line = md
            .lines()
            .find(|l| l.starts_with(&format!("| {start}")))
            .unwrap_or_else(|| panic!("no row `{start}`"));
        line.split('|')
            .skip(2)
            .filter_map(|c| c.trim().parse().ok())
            .collect()
    };
    let mc = |case: &str| &r["cases"][case]["monte_carlo"];
    for (label, key) in [
        ("Speed-averaged RMS", "rms_mean".to_string()),
        (
            "the mean amplitude of the first 7",
            "ste_h7_loads_p90".to_string(),
        ),
    ] {
        let cells = row(label);
        assert_eq!(cells.len(), 6, "{label}: {cells:?}");
        for (k, case) in ["F", "G"].iter().enumerate() {
            let values = if key == "rms_mean" {
                &mc(case)["rms_mean"]
            } else {
                &mc(case)["sample_measures"][&key]
            };
            assert_eq!(values.as_array().unwrap().len(), 6, "every sample kept");
            for (j, q) in [0.1, 0.5, 0.9].iter().enumerate() {
                let want = quantile_of(values, *q);
                let got = cells[3 * k + j];
                assert!(
                    (got - want).abs() <= 5e-4 * want.abs(),
                    "{label} {case} P{}: report {got}, results.json {want}",
                    100.0 * q
                );
            }
        }
    }
    let (g, d) = (
        quantile_of(&mc("G")["sample_measures"]["ste_h7_loads_p90"], 0.9),
        quantile_of(&mc("F")["sample_measures"]["ste_h7_loads_p90"], 0.9),
    );
    let said = if g < d {
        "The robust design's P90 is lower"
    } else {
        "So G's independent P90 is not below D's. Why:"
    };
    assert!(md.contains(said), "the verdict `{said}` is missing");
    // The relief of G beside D's, as results.json has it.
    let tip = r["cases"]["G"]["modifications"]["pinion"]["tip_magnitude_mm"]
        .as_f64()
        .unwrap();
    assert!(md.contains(&format!("{:.3}", tip * 1e3)));
}

/// A study with other case names, one load each, no optimization, tolerances or published
/// values still gets a complete report: the sections without data are left out.
#[test]
fn report_of_a_study_without_the_papers_cases_leaves_out_what_it_lacks() {
    let paper = crate::util::paper_text();
    let head = &paper[..paper.find("\nobjectives:").expect("objectives block")];
    let head = head
        .replace("name: paper\n", "name: report-minimal\n")
        .replace("mesh: default", "mesh: coarse")
        .replace("speeds: 200", "speeds: 5");
    let text = format!(
        "{head}
objectives: {{}}
cases:
  involute:
    title: \"Pure involute\"
    modifications: none
    loads: [p33, nominal]
  tipped:
    title: \"Tip relief on both gears\"
    modifications:
      fixed:
        pinion: {{tip_start_roll_deg: 32.7, tip_magnitude_um: 20, root_start_roll_deg: 21.9, root_magnitude_um: 0}}
        gear: {{tip_start_roll_deg: 30.9, tip_magnitude_um: 20, root_start_roll_deg: 22.5, root_magnitude_um: 0}}
    loads: [p33]
    sweep: false
"
    );
    let study = scratch_study("report-minimal", &text);
    let (out, cache) = scratch("minimal");
    run(&study, &out, &cache);
    let ids = check_report(&out);
    assert!(
        ids.contains("mesh-pinion") && ids.contains("ste-p33"),
        "{ids:?}"
    );
    assert!(
        ids.contains("dte-involute-loads") && ids.contains("dte-cases-nominal"),
        "{ids:?}"
    );
    assert!(
        !ids.iter()
            .any(|i| i.starts_with("monte-carlo") || i.starts_with("convergence")),
        "{ids:?}"
    );
    let html = read(&out.join("index.html"));
    assert!(!html.contains("Manufacturing tolerances") && !html.contains("id=\"tab-table4\""));
    // Without published values: no claims, no "beyond the paper".
    assert!(!html.contains("id=\"tab-paper-checks\"") && !html.contains(">Beyond the paper<"));
}
