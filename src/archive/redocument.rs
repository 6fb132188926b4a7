//! `spurlab report ARCHIVE --out DIR`: the report of an archive written again from its
//! `results.json`, `manifest.json` and embedded study, without computing anything.
//!
//! What it is for: a report after a change of templates or of spurlab's report code (the
//! sections, the figures) costs seconds instead of the study's minutes. The results are read
//! back (the layout of [`crate::results`]); each case's relief is rebuilt from its Table 4
//! values and the pair's tip roll (the one landmark Table 4 omits), so every figure is drawn
//! from the same numbers (the relief's to the rounding of its trip through degrees). `results.json` and `manifest.json` are written unchanged; the manifest
//! keeps the timings of the run that computed them.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

use crate::error::{Error, Result};
use crate::gear::{Pair, PairSummary, Relief};
use crate::report::{Manifest, OutputFile, RESULTS_SCHEMA, Templates};
use crate::results::{CaseBenchmark, CaseResult, CaseRun, ReliefTable4, RunData};
use crate::study::load_with_source;

use super::write;

/// The part of `results.json` that the report reads.
#[derive(Deserialize)]
struct Stored {
    schema: u32,
    study: String,
    title: String,
    seed: u64,
    cases: BTreeMap<String, CaseResult>,
    #[serde(default)]
    benchmark: BTreeMap<String, CaseBenchmark>,
}

fn usage(path: &Path, message: impl std::fmt::Display) -> Error {
    Error::Usage(format!("{}: {message}", path.display()))
}

fn read(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| usage(path, format!("cannot read: {e}")))
}

/// Gear `i`'s relief from its Table 4 values (degrees, millimetres) on `pair`.
fn relief(pair: &Pair, i: usize, t: &ReliefTable4) -> Relief {
    Relief {
        tip_start_roll: t.tip_start_roll_deg.to_radians(),
        tip_end_roll: pair.tip_roll(i),
        tip_magnitude: t.tip_magnitude_mm * 1e-3,
        root_start_roll: t.root_start_roll_deg.to_radians(),
        root_end_roll: t.root_end_roll_deg.to_radians(),
        root_magnitude: t.root_magnitude_mm * 1e-3,
        tip_shape: t.tip_shape,
        root_shape: t.root_shape,
    }
}

/// Writes the report of the archive `archive` into `out` (which may be `archive` itself).
pub fn redocument(archive: &Path, out: &Path) -> Result<()> {
    let manifest_file = archive.join("manifest.json");
    let manifest_bytes = read(&manifest_file)?;
    let manifest: Manifest =
        serde_json::from_slice(&manifest_bytes).map_err(|e| usage(&manifest_file, e))?;
    let archived = manifest.study_archived.clone().ok_or_else(|| {
        usage(
            &manifest_file,
            "the archive holds no study (it predates archived studies)",
        )
    })?;
    let results_file = archive.join("results.json");
    let stored: Stored =
        serde_json::from_slice(&read(&results_file)?).map_err(|e| usage(&results_file, e))?;
    if stored.schema != RESULTS_SCHEMA {
        return Err(usage(
            &results_file,
            format!(
                "results of schema {}, this spurlab reads schema {RESULTS_SCHEMA}",
                stored.schema
            ),
        ));
    }
    let (study, _) = load_with_source(&archive.join(&archived.resolved))?;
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
                relief: [
                    relief(&study.pair, 0, &result.modifications.pinion),
                    relief(&study.pair, 1, &result.modifications.gear),
                ],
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
    let context = crate::document::context(&study, &run, &results, &manifest)?;
    let mut files = Vec::new();
    for path in archived.given.iter().chain([&archived.resolved]) {
        files.push(OutputFile {
            path: path.into(),
            contents: read(&archive.join(path))?,
        });
    }
    let templates = match &study.templates {
        Some(dir) if dir.is_dir() => {
            Templates::with_folder(dir).map_err(|e| Error::Usage(e.to_string()))?
        }
        _ => Templates::builtin(),
    };
    write::write(out, &context, &templates, &results, &manifest, files)
}
