//! `spurlab merge PART... --out DIR`: the archive of a sharded run, assembled from its partial
//! archives (`super::shard`).
//!
//! Before anything is computed or written, the parts must prove that they belong together:
//! 1. each is a partial archive of this format (`shard.json`);
//! 2. all are of one run: the same number of shards, study content, seed, spurlab version and
//!    revision, and selected cases; a part that differs from the most common values is named
//!    as foreign;
//! 3. every shard 0..N−1 is given exactly once (a missing or repeated one is named);
//! 4. the study file, read again, still has the content the shards ran;
//! 5. each part holds exactly the units that the split gives its shard, and its payload has
//!    its recorded hash and holds those units.
//!
//! Any failure is bad input (exit status 2) and leaves no archive. Then the runner runs the
//! study in the merge role: every case comes from its shard, the Monte-Carlo statistics are
//! computed from all samples, and the archive is written atomically by the same code as an
//! unsharded run's, so its `results.json` is the same, byte for byte. The manifest lists each
//! shard's stages (named as in an unsharded run, followed by `[shard K/N]`) before the merge's
//! own; its total wall time is the longest shard's plus the merge's (queueing not counted);
//! `shards.json` keeps every shard's manifest.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::error::{Error, Result};
use crate::report::{OutputFile, ProgressMode, StageTiming, blake3_hex};
use crate::study::{MAX_ARCHIVE_MEMBER_BYTES, read_regular};

use crate::run::{Payload, Role, run_cases};

use super::shard::{
    MANIFEST_FILE, MAX_LISTED_SAMPLES, PAYLOAD_FILE, SHARD_FORMAT, SHARD_SCHEMA, ShardManifest,
    UnitList, split,
};
use super::whole::{RunOptions, RunOutcome, Setup, write_archive};

/// What `spurlab merge` was asked to do.
#[derive(Debug, Clone, Default)]
pub struct MergeOptions {
    /// Output folder; default `reports/<study name>/`.
    pub out: Option<PathBuf>,
    /// Rayon threads; default all cores.
    pub threads: Option<usize>,
    /// FE cache folder; default the user's cache dir.
    pub cache: Option<PathBuf>,
    /// Progress display; default: a bar on a terminal, log lines otherwise.
    pub progress: Option<ProgressMode>,
}

/// One partial archive as given on the command line.
struct Part {
    path: PathBuf,
    manifest: ShardManifest,
}

impl Part {
    fn name(&self) -> String {
        format!("{} (shard {})", self.path.display(), self.manifest.shard)
    }
}

fn bad(message: String) -> Error {
    Error::Usage(message)
}

/// Reads `PART/shard.json`.
fn read_part(path: &Path) -> Result<Part> {
    let file = path.join(MANIFEST_FILE);
    let bytes = read_regular(&file, MAX_ARCHIVE_MEMBER_BYTES).map_err(|e| {
        bad(format!(
            "{}: not a partial archive of `spurlab run --shard` (reading {}: {e})",
            path.display(),
            file.display()
        ))
    })?;
    let manifest: ShardManifest = serde_json::from_slice(&bytes)
        .map_err(|e| bad(format!("{}: not a shard manifest: {e}", file.display())))?;
    if manifest.format != SHARD_FORMAT || manifest.schema != SHARD_SCHEMA {
        return Err(bad(format!(
            "{}: format {} schema {}, this spurlab reads {SHARD_FORMAT} schema {SHARD_SCHEMA}",
            file.display(),
            manifest.format,
            manifest.schema
        )));
    }
    manifest
        .shard
        .check()
        .map_err(|e| bad(format!("{}: shard: {e}", file.display())))?;
    manifest
        .units
        .check(MAX_LISTED_SAMPLES)
        .map_err(|e| bad(format!("{}: units: {e}", file.display())))?;
    Ok(Part {
        path: path.to_path_buf(),
        manifest,
    })
}

/// What parts of one run share, in words, field by field.
fn run_key(m: &ShardManifest) -> [(&'static str, String); 6] {
    [
        ("shard count", m.shard.count.to_string()),
        ("study (content BLAKE3)", m.study_blake3.clone()),
        ("seed", m.run.seed.to_string()),
        ("spurlab version", m.run.spurlab_version.clone()),
        (
            "revision",
            m.run
                .git_revision
                .clone()
                .unwrap_or_else(|| "unknown".into()),
        ),
        ("cases", m.cases.join(", ")),
    ]
}

/// Checks 2 and 3 of the module doc; returns the parts ordered by shard index.
fn check_together(mut parts: Vec<Part>) -> Result<Vec<Part>> {
    let keys: Vec<_> = parts.iter().map(|p| run_key(&p.manifest)).collect();
    // The most common run (the first of equals): the others are foreign.
    let reference = (0..keys.len())
        .max_by_key(|&i| {
            (
                keys.iter().filter(|k| **k == keys[i]).count(),
                usize::MAX - i,
            )
        })
        .expect("at least one part");
    let foreign: Vec<String> = (0..parts.len())
        .filter(|&i| keys[i] != keys[reference])
        .map(|i| {
            let what: Vec<String> = keys[i]
                .iter()
                .zip(&keys[reference])
                .filter(|(a, b)| a.1 != b.1)
                .map(|(a, b)| format!("{} {} against {}", a.0, a.1, b.1))
                .collect();
            format!("{}: {}", parts[i].name(), what.join("; "))
        })
        .collect();
    if !foreign.is_empty() {
        return Err(bad(format!(
            "not of the same run as {}: {}",
            parts[reference].name(),
            foreign.join(" | ")
        )));
    }
    let count = parts[0].manifest.shard.count;
    let mut by_index: BTreeMap<usize, Vec<&Part>> = BTreeMap::new();
    for p in &parts {
        by_index.entry(p.manifest.shard.index).or_default().push(p);
    }
    if let Some((index, twice)) = by_index.iter().find(|(_, v)| v.len() > 1) {
        return Err(bad(format!(
            "shard {index}/{count} given {} times: {}",
            twice.len(),
            twice
                .iter()
                .map(|p| p.path.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    let missing: Vec<String> = (0..count)
        .filter(|i| !by_index.contains_key(i))
        .map(|i| format!("{i}/{count}"))
        .collect();
    if !missing.is_empty() {
        return Err(bad(format!(
            "shard {} missing: a run of {count} shards needs all of them (given: {})",
            missing.join(", "),
            parts.iter().map(Part::name).collect::<Vec<_>>().join(", ")
        )));
    }
    parts.sort_by_key(|p| p.manifest.shard.index);
    Ok(parts)
}

/// What differs between the units `held` and those `expected` of shard `part`, in words.
fn unit_difference(held: &UnitList, expected: &UnitList) -> String {
    match held.first_difference(expected) {
        Some((unit, true)) => format!("it holds {unit}, which its shard of this study does not"),
        Some((unit, false)) => format!("it lacks {unit}, which its shard of this study holds"),
        None => "its units are listed in another order".into(),
    }
}

/// Reads and checks the payload of `part`, which must hold `expected`.
fn read_payload(part: &Part, expected: &UnitList) -> Result<Payload> {
    if &part.manifest.units != expected {
        return Err(bad(format!(
            "{}: {}",
            part.name(),
            unit_difference(&part.manifest.units, expected)
        )));
    }
    let file = part.path.join(PAYLOAD_FILE);
    let bytes = read_regular(&file, MAX_ARCHIVE_MEMBER_BYTES).map_err(|e| {
        bad(format!(
            "{}: cannot read {}: {e}",
            part.name(),
            file.display()
        ))
    })?;
    if blake3_hex(&bytes) != part.manifest.payload_blake3 {
        return Err(bad(format!(
            "{}: damaged ({} does not have the BLAKE3 its manifest records)",
            part.name(),
            file.display()
        )));
    }
    let payload: Payload = ciborium::from_reader(&bytes[..])
        .map_err(|e| bad(format!("{}: {}: {e}", part.name(), file.display())))?;
    if &payload.units() != expected {
        return Err(bad(format!(
            "{}: {} does not match its manifest: {}",
            part.name(),
            file.display(),
            unit_difference(&payload.units(), expected)
        )));
    }
    Ok(payload)
}

/// `spurlab merge`: checks the partial archives at `parts` and writes the run's archive.
pub fn merge(parts: &[PathBuf], options: &MergeOptions) -> Result<RunOutcome> {
    let started = Instant::now();
    if parts.is_empty() {
        return Err(bad("merge: no partial archives given".into()));
    }
    let parts = check_together(parts.iter().map(|p| read_part(p)).collect::<Result<_>>()?)?;
    let first = &parts[0].manifest;
    let run_options = RunOptions {
        out: options.out.clone(),
        only: Some(first.cases.clone()),
        threads: options.threads,
        seed: Some(first.run.seed),
        cache: options.cache.clone(),
        progress: options.progress,
    };
    let setup = Setup::load(&first.study_path, &run_options)?;
    if setup.study_hash != first.study_blake3 {
        return Err(bad(format!(
            "{}: the study has changed since the shards ran (content BLAKE3 {} now, {} then)",
            first.study_path.display(),
            setup.study_hash.chars().take(16).collect::<String>(),
            first.study_blake3.chars().take(16).collect::<String>()
        )));
    }
    let expected = split(&setup.study, &setup.selected, first.shard.count);
    let mut all = Payload::default();
    for (part, units) in parts.iter().zip(&expected) {
        let payload = read_payload(part, &UnitList::new(units))?;
        all.cases.extend(payload.cases);
        all.benchmarks.extend(payload.benchmarks);
        for (case, samples) in payload.samples {
            all.samples.entry(case).or_default().extend(samples);
        }
    }
    let out = options
        .out
        .clone()
        .unwrap_or_else(|| Path::new("reports").join(&setup.study.name));
    let mut role = Role::Merge(all);
    let run = setup.pool.install(|| {
        run_cases(
            &setup.study,
            &setup.selected,
            &setup.cache,
            &setup.progress,
            &mut role,
        )
    })?;
    let mut manifest = setup.manifest()?;
    let shard_stages: Vec<StageTiming> = parts
        .iter()
        .flat_map(|p| {
            let shard = p.manifest.shard;
            p.manifest.run.stages.iter().map(move |s| StageTiming {
                name: format!("{} [shard {shard}]", s.name),
                ..s.clone()
            })
        })
        .collect();
    let longest = parts
        .iter()
        .map(|p| p.manifest.run.total_wall_s)
        .fold(0.0, f64::max);
    manifest.finish(shard_stages, longest);
    let manifests: Vec<&ShardManifest> = parts.iter().map(|p| &p.manifest).collect();
    let shards_json = serde_json::to_string_pretty(&manifests).expect("manifests serialize") + "\n";
    let extra = vec![OutputFile {
        path: "shards.json".into(),
        contents: shards_json.into_bytes(),
    }];
    write_archive(&setup, &run, &out, manifest, started, extra)
}
