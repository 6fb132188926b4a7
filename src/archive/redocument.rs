//! `spurlab report ARCHIVE --out DIR`: the report of an archive written again from its
//! `results.json`, `manifest.json` and embedded study, without computing anything.
//!
//! What it is for: a report after a change of templates or of spurlab's report code (the
//! sections, the figures) costs seconds instead of the study's minutes. The results are read
//! back (the layout of [`crate::results`]); each case's relief is rebuilt from its Table 4
//! values and the pair's tip roll (the one landmark Table 4 omits), so every figure is drawn
//! from the same numbers (the relief's to the rounding of its trip through degrees). The archive
//! is written as a whole, atomically; its other top-level files (a merged run's `shards.json`)
//! are kept. `results.json` and `manifest.json` are written unchanged; the manifest
//! keeps the timings of the run that computed them.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

use super::member::{Recorded, read, recorded, results, usage};
use super::write;
use crate::error::{Error, Result};
use crate::gear::PairSummary;
use crate::report::{Manifest, OutputFile, Templates, inside};
use crate::results::{CaseBenchmark, CaseResult, CaseRun, RunData};
use crate::study::load_within;

/// The part of `results.json` that the report reads.
#[derive(Deserialize)]
struct Stored {
    study: String,
    title: String,
    seed: u64,
    cases: BTreeMap<String, CaseResult>,
    #[serde(default)]
    benchmark: BTreeMap<String, CaseBenchmark>,
}

/// An archive read back: what the report is made of.
struct Loaded {
    study: crate::study::Study,
    run: RunData,
    results: crate::results::Results,
    manifest: Manifest,
    archived: crate::report::ArchivedStudy,
}

fn load(archive: &Path) -> Result<Loaded> {
    let Recorded {
        manifest,
        archived,
        resolved,
    } = recorded(archive)?;
    let (_, stored): (_, Stored) = results(archive)?;
    let (mut study, _) = load_within(&resolved, Some(archive))?;
    // A template folder outside the archive is not used: the built-in templates are.
    if study
        .templates
        .as_ref()
        .is_some_and(|t| !(t.is_dir() && inside(archive, t, &resolved, "templates").is_ok()))
    {
        study.templates = None;
    }
    let (mut cases, mut benchmark) = (stored.cases, stored.benchmark);
    let run = RunData {
        study: stored.study,
        title: stored.title,
        seed: stored.seed,
        cases: study
            .cases
            .iter()
            .filter_map(|c| cases.remove_entry(&c.name))
            .map(|(name, result)| CaseRun {
                leads: crate::results::LeadTable::leads(result.lead.as_ref()),
                relief: result.modifications.reliefs(&study.pair),
                name,
                result,
            })
            .collect(),
        benchmark: study
            .cases
            .iter()
            .filter_map(|c| benchmark.remove(&c.name))
            .collect(),
    };
    let results = run.results_with(PairSummary::new(&study.pair));
    Ok(Loaded {
        study,
        run,
        results,
        manifest,
        archived,
    })
}

/// Writes the report of the archive `archive` into `out` (which may be `archive` itself).
pub fn redocument(archive: &Path, out: &Path) -> Result<()> {
    let Loaded {
        study,
        run,
        results,
        manifest,
        archived,
    } = load(archive)?;
    let context = crate::document::context(&study, &run, &results, &manifest)?;
    let manifest_file = archive.join("manifest.json");
    let mut files = Vec::new();
    for path in archived.given.iter().chain([&archived.resolved]) {
        let member = inside(archive, Path::new(path), &manifest_file, "study_archived")?;
        files.push(OutputFile {
            path: path.into(),
            contents: read(&member)?,
        });
    }
    // Files the report does not write (a merged run's shards.json) are kept: the new archive
    // replaces the folder as a whole.
    let written = ["index.html", "report.md", "results.json", "manifest.json"];
    for entry in std::fs::read_dir(archive).map_err(|e| usage(archive, e))? {
        let entry = entry.map_err(|e| usage(archive, e))?;
        let name = entry.file_name();
        if entry.file_type().is_ok_and(|t| t.is_file())
            && !written.iter().any(|w| name == std::ffi::OsStr::new(w))
        {
            files.push(OutputFile {
                path: name.clone().into(),
                contents: read(&entry.path())?,
            });
        }
    }
    let templates = match &study.templates {
        Some(dir) => Templates::with_folder(dir).map_err(|e| Error::Usage(e.to_string()))?,
        None => Templates::builtin(),
    };
    write::write(out, &context, &templates, &results, &manifest, files)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::{Block, Figure};

    fn context_of(archive: &str) -> crate::report::ReportContext {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(archive);
        let l = load(&dir).unwrap();
        crate::document::context(&l.study, &l.run, &l.results, &l.manifest).unwrap()
    }

    /// The figures whose caption names a figure of the paper, by its number.
    fn paper_figures(ctx: &crate::report::ReportContext) -> Vec<(u32, Figure)> {
        let mut out = Vec::new();
        for s in &ctx.sections {
            for b in &s.blocks {
                if let Block::Figure(f) = b
                    && let Some(rest) = f.caption.strip_prefix("Paper Fig. ")
                {
                    let n: String = rest.chars().take_while(char::is_ascii_digit).collect();
                    out.push((n.parse().unwrap(), (**f).clone()));
                }
            }
        }
        out
    }

    /// The committed archive of the quick study, regenerated with every change of its results
    /// (tests/pipeline.rs); reports/paper is regenerated only at the end of a session, so its
    /// results may lag the layout this spurlab reads. The same check passed on reports/paper's
    /// 200-speed results when this test was written.
    const QUICK: &str = "reports/paper-quick";

    #[test]
    fn every_curve_of_a_paper_figure_spans_a_fifth_of_its_height() {
        let figures = paper_figures(&context_of(QUICK));
        let mut numbers: Vec<u32> = figures.iter().map(|(n, _)| *n).collect();
        numbers.sort_unstable();
        assert_eq!(numbers, [3, 4, 5, 7], "paper figures");
        for (n, f) in &figures {
            for series in &f.series {
                let share =
                    f.y.share_of(series.points.iter().map(|p| p.1))
                        .unwrap_or_else(|| panic!("Fig. {n}: the y range is fitted"));
                assert!(
                    share >= 0.2,
                    "counterpart of paper Fig. {n} ({}): {:?} spans {:.0} % of the height",
                    f.id,
                    series.name,
                    100.0 * share
                );
            }
        }
    }

    #[test]
    fn a_linear_axis_from_zero_flattens_the_small_optima_of_fig_3() {
        // The check can fail: on the linear 0–2 axis the report used before, B (at most 0.14
        // in the quick study, 0.07 in the full one) lies flat near zero and fails it.
        let figures = paper_figures(&context_of(QUICK));
        let (_, fig3) = figures.iter().find(|(n, _)| *n == 3).unwrap();
        let linear = crate::report::Axis::new("RMS", "").range(0.0, 2.0);
        let b = fig3.series.iter().find(|s| s.name == "B").unwrap();
        assert!(linear.share_of(b.points.iter().map(|p| p.1)).unwrap() < 0.2);
    }
}
