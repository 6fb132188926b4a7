//! A run split over N processes (a Slurm job array): the study's independent work units, their
//! deterministic split into shards, and the partial archive that one shard writes.
//!
//! **Units.** A run is made of
//! - one unit per case, [`Unit::Case`]: its modifications (none, fixed, another case's, or the
//!   optimization with its `compare` runs), every objective on them, and at each load whatever
//!   the runner computes there (STE, reference-model STE, sweeps): all of the case but its
//!   Monte-Carlo;
//! - one unit per Monte-Carlo sample, [`Unit::Sample`]: the perturbed contact analysis and sweep
//!   of that sample;
//! - one unit per case of the study's optimizer benchmark, [`Unit::Benchmark`]: every optimizer
//!   at every budget from every seed on that case's objective (its runs repeat the case's own
//!   optimization, not its results, so it needs nothing from the case's unit).
//!
//! An optimization stays one unit: each generation needs every evaluation of the one before (the
//! tolerance samples of a robust objective inside it included). A case or a Monte-Carlo added
//! to the runner is covered without code here: the plan lists the study's cases and the
//! samples of those with `monte_carlo`.
//!
//! **What crosses units, and who computes it.**
//! - A case that takes its modifications from another (F from D) and every sample of a
//!   Monte-Carlo need a *design* computed elsewhere. The shard recomputes it: a design is the
//!   main optimizer's run alone (no `compare`, no analysis), remembered within the shard. The
//!   paper's static optimum D costs 0.1 s; the split charges a design to every shard that needs
//!   it, so the samples of an expensive design stay together unless spreading them pays.
//! - The Monte-Carlo statistics need every sample and the unmodified case's sweep: the merge
//!   computes them ([`crate::tolerance::MonteCarlo::summarize`]) from the parts.
//!
//! **The split** depends on the study, the selected cases and N alone, so the merge recomputes
//! it to check the parts. Longest processing time first (Graham 1969): units by decreasing
//! estimated cost, each to the shard whose load after taking it is least (ties: the lower
//! shard), where a design the unit would have to recompute there counts twice, as time and as
//! duplicated work. So a shard recomputes a design only when that shortens the longest shard by
//! more than the design costs. The costs are rough single-core seconds ([`cost`]); they balance
//! the shards and affect no number.
//!
//! **A partial archive** is a folder, written atomically: `shard.json` ([`ShardManifest`]: the
//! run's manifest, the study's content hash, shard K/N, the selected cases, the units it holds,
//! the payload's hash) and `units.cbor` ([`Payload`]: the finished cases and the sample
//! outcomes, in CBOR, which keeps every `f64` exactly, NaN and infinities included).

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::report::{Manifest, write_atomically};
use crate::study::{CaseProfile, ObjectiveKind, Study};

use crate::run::{Payload, Role, Unit};

use super::whole::{RunOptions, Setup};

/// Format name in `shard.json`.
pub const SHARD_FORMAT: &str = "spurlab-shard";
/// `shard.json` schema version, bumped when its fields change meaning.
pub const SHARD_SCHEMA: u32 = 1;
/// File names inside a partial archive.
pub const MANIFEST_FILE: &str = "shard.json";
pub const PAYLOAD_FILE: &str = "units.cbor";

/// Most shards a run may have: far more than a cluster array job runs at once, and few enough
/// that the split's per-shard tables stay small.
pub const MAX_SHARDS: usize = 10_000;

/// Most Monte-Carlo samples a `shard.json` may list in all, checked before its ranges are
/// expanded (ten cases at the study's largest `tolerance.samples`).
pub const MAX_LISTED_SAMPLES: usize = 1_000_000;

/// Shard K of N (K from 0), as `--shard K/N` gives it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct ShardSpec {
    pub index: usize,
    pub count: usize,
}

impl fmt::Display for ShardSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for ShardSpec {
    type Err = String;

    fn from_str(s: &str) -> std::result::Result<Self, String> {
        let parse = |t: &str| t.trim().parse::<usize>().ok();
        match s.split_once('/').map(|(k, n)| (parse(k), parse(n))) {
            Some((Some(index), Some(count))) => ShardSpec { index, count }
                .check()
                .map_err(|e| format!("`{s}`: {e}")),
            _ => Err(format!(
                "`{s}`: expected K/N with 1 ≤ N ≤ {MAX_SHARDS} and 0 ≤ K < N (shard K of N, \
                 counted from 0)"
            )),
        }
    }
}

impl ShardSpec {
    /// The spec when 1 ≤ N ≤ [`MAX_SHARDS`] and K < N; a shard.json is input too.
    pub fn check(self) -> std::result::Result<Self, String> {
        if (1..=MAX_SHARDS).contains(&self.count) && self.index < self.count {
            Ok(self)
        } else {
            Err(format!(
                "shard {self}: expected K/N with 1 ≤ N ≤ {MAX_SHARDS} and 0 ≤ K < N"
            ))
        }
    }
}

/// The units of the `selected` cases (in execution order): each case, then its samples; then
/// the benchmark of each selected case the study benchmarks.
pub fn plan(study: &Study, selected: &[String]) -> Vec<Unit> {
    let mut units = Vec::new();
    for case in study.cases.iter().filter(|c| selected.contains(&c.name)) {
        units.push(Unit::Case(case.name.clone()));
        if case.monte_carlo {
            let samples = study.tolerance.map_or(0, |t| t.samples);
            units.extend((0..samples).map(|s| Unit::Sample(case.name.clone(), s)));
        }
    }
    if let Some(b) = &study.benchmark {
        units.extend(
            b.cases
                .iter()
                .filter(|c| selected.contains(c))
                .map(|c| Unit::Benchmark(c.clone())),
        );
    }
    units
}

/// Rough single-core wall times (s) of the paper's pair at the default mesh (BENCHMARKS.md):
/// one contact analysis at one load, and one speed of a sweep.
const STE_S: f64 = 3e-5;
const SPEED_S: f64 = 2e-3;
/// A frequency response (continuation of the branches its sweeps seed) costs about as much as
/// this many sweeps of the same speeds (BENCHMARKS.md, group `frf`).
const FRF_SWEEPS: f64 = 4.0;

/// Estimated cost (s) of one evaluation of the objective named `name`: a contact analysis per
/// load for the static kinds, and for any other kind a sweep per load too.
fn objective_cost(study: &Study, name: &str) -> f64 {
    let objective = &study.objectives[name];
    let sweep = objective.sweep.speeds as f64 * SPEED_S;
    let per_load = match objective.kind {
        ObjectiveKind::StePeakToPeak
        | ObjectiveKind::SteHarmonicMean
        | ObjectiveKind::RootStressMax
        | ObjectiveKind::ContactStressMax => STE_S,
        ObjectiveKind::DteRmsMean | ObjectiveKind::DynamicFactorMean => STE_S + sweep,
        ObjectiveKind::DteRmsWorstStable => STE_S + (1.0 + FRF_SWEEPS) * sweep,
    };
    // A robust objective evaluates every tolerance sample of every design.
    let samples = objective.quantile.map_or(1, |q| q.samples);
    per_load * objective.loads.len() as f64 * samples as f64
}

/// Estimated cost (s) of the optimizer named `optimizer` on `objective`.
fn optimization_cost(study: &Study, objective: &str, optimizer: &str) -> f64 {
    study.optimizers[optimizer].budget() as f64 * objective_cost(study, objective)
}

/// Estimated cost (s) of computing the design of case `name` (its main optimizer alone).
fn design_cost(study: &Study, name: &str) -> f64 {
    match study.case(name).map(|c| &c.profile) {
        Some(CaseProfile::Optimize {
            objective,
            optimizer,
            ..
        }) => optimization_cost(study, objective, optimizer),
        _ => 0.0,
    }
}

/// Estimated cost (s) of the benchmark on case `name`'s objective.
fn benchmark_cost(study: &Study, name: &str) -> f64 {
    let (Some(b), Some(CaseProfile::Optimize { objective, .. })) =
        (&study.benchmark, study.case(name).map(|c| &c.profile))
    else {
        return 0.0;
    };
    let points: usize = b.budgets.iter().sum();
    (b.optimizers.len() * b.seeds * points) as f64 * objective_cost(study, objective)
}

/// Estimated cost (s) of a unit, without the designs it needs from other cases.
pub fn cost(study: &Study, unit: &Unit) -> f64 {
    let sweep = study.dynamics.sweep.speeds as f64 * SPEED_S;
    let (name, sample) = match unit {
        Unit::Case(c) => (c, false),
        Unit::Sample(c, _) => (c, true),
        Unit::Benchmark(c) => return benchmark_cost(study, c),
    };
    let Some(case) = study.case(name) else {
        return 0.0;
    };
    if sample {
        return STE_S + sweep;
    }
    let mut total = design_cost(study, name);
    if let CaseProfile::Optimize {
        objective, compare, ..
    } = &case.profile
    {
        total += compare
            .iter()
            .map(|o| optimization_cost(study, objective, o))
            .sum::<f64>();
    }
    total += study
        .objectives
        .keys()
        .map(|o| objective_cost(study, o))
        .sum::<f64>();
    let stes = if study.ste.reference.is_some() {
        2.0
    } else {
        1.0
    };
    let per_load = stes * STE_S
        + if case.sweep { sweep } else { 0.0 }
        + if case.continuation { 2.0 * sweep } else { 0.0 }
        + if case.frf { FRF_SWEEPS * sweep } else { 0.0 };
    total + per_load * case.loads.len() as f64
}

/// The optimized cases whose designs a unit needs from elsewhere: for a case, those of the
/// chain it takes its modifications from; for a sample, its case's own design or that chain.
fn needed_designs(study: &Study, unit: &Unit) -> Vec<String> {
    let (mut next, own) = match unit {
        Unit::Case(c) => (c.clone(), false),
        Unit::Sample(c, _) => (c.clone(), true),
        Unit::Benchmark(_) => return Vec::new(),
    };
    let mut out = Vec::new();
    let mut first = true;
    while let Some(case) = study.case(&next) {
        match &case.profile {
            CaseProfile::FromCase(other) => next = other.clone(),
            CaseProfile::Optimize { .. } if own || !first => {
                out.push(next);
                break;
            }
            _ => break,
        }
        first = false;
    }
    out
}

/// The units of each of `count` shards, each in plan order (see the module doc).
pub fn split(study: &Study, selected: &[String], count: usize) -> Vec<Vec<Unit>> {
    let units = plan(study, selected);
    let costs: Vec<f64> = units.iter().map(|u| cost(study, u)).collect();
    let mut order: Vec<usize> = (0..units.len()).collect();
    order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]));
    let mut load = vec![0.0; count];
    let mut designs: Vec<BTreeSet<String>> = vec![BTreeSet::new(); count];
    let mut owner = vec![0; units.len()];
    for i in order {
        let needed = needed_designs(study, &units[i]);
        let extra = |s: usize| -> f64 {
            needed
                .iter()
                .filter(|d| !designs[s].contains(*d))
                .map(|d| design_cost(study, d))
                .sum()
        };
        // A recomputed design counts twice in the choice: once as the shard's time, once as
        // the work it duplicates.
        let score = |s: usize| load[s] + costs[i] + 2.0 * extra(s);
        let mut best = 0;
        for s in 1..count {
            if score(s) < score(best) {
                best = s;
            }
        }
        load[best] += costs[i] + extra(best);
        designs[best].extend(needed);
        if let Unit::Case(c) = &units[i] {
            designs[best].insert(c.clone());
        }
        owner[i] = best;
    }
    let mut shards = vec![Vec::new(); count];
    for (unit, s) in units.into_iter().zip(owner) {
        shards[s].push(unit);
    }
    shards
}

/// A set of units as `shard.json` lists them: case names, per case the sample indices as
/// half-open ranges `[start, end)`, and the cases whose benchmark it holds.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct UnitList {
    pub cases: Vec<String>,
    pub samples: BTreeMap<String, Vec<[usize; 2]>>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub benchmarks: Vec<String>,
}

impl UnitList {
    pub fn new(units: &[Unit]) -> Self {
        let mut list = UnitList::default();
        for unit in units {
            match unit {
                Unit::Case(c) => list.cases.push(c.clone()),
                Unit::Sample(c, s) => {
                    let ranges = list.samples.entry(c.clone()).or_default();
                    match ranges.last_mut() {
                        Some(r) if r[1] == *s => r[1] += 1,
                        _ => ranges.push([*s, s + 1]),
                    }
                }
                Unit::Benchmark(c) => list.benchmarks.push(c.clone()),
            }
        }
        list
    }

    /// The units: cases, samples, benchmarks.
    pub fn units(&self) -> Vec<Unit> {
        let mut out: Vec<Unit> = self.cases.iter().cloned().map(Unit::Case).collect();
        for (case, ranges) in &self.samples {
            for r in ranges {
                out.extend((r[0]..r[1]).map(|s| Unit::Sample(case.clone(), s)));
            }
        }
        out.extend(self.benchmarks.iter().cloned().map(Unit::Benchmark));
        out
    }

    /// The first unit that only one of `self` and `other` holds, and whether it is `self`.
    pub fn first_difference(&self, other: &UnitList) -> Option<(Unit, bool)> {
        let (a, b): (BTreeSet<Unit>, BTreeSet<Unit>) = (
            self.units().into_iter().collect(),
            other.units().into_iter().collect(),
        );
        let only_a = a.difference(&b).next().map(|u| (u.clone(), true));
        only_a.or_else(|| b.difference(&a).next().map(|u| (u.clone(), false)))
    }

    /// Checks what a `shard.json` lists before its ranges are expanded: each range of samples
    /// non-empty and ascending, and no more samples than `max_samples` in all.
    pub fn check(&self, max_samples: usize) -> std::result::Result<(), String> {
        let mut total = 0usize;
        for (case, ranges) in &self.samples {
            for r in ranges {
                if r[0] >= r[1] {
                    return Err(format!(
                        "samples of {case}: range {r:?} is empty or reversed"
                    ));
                }
                total = total.saturating_add(r[1] - r[0]);
            }
        }
        if total > max_samples {
            return Err(format!(
                "lists {total} samples, more than the {max_samples} a study may have"
            ));
        }
        Ok(())
    }

    /// Number of units.
    pub fn len(&self) -> usize {
        self.cases.len()
            + self.benchmarks.len()
            + self
                .samples
                .values()
                .flatten()
                .map(|r| r[1].saturating_sub(r[0]))
                .sum::<usize>()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

impl Payload {
    /// The units it holds.
    pub fn units(&self) -> UnitList {
        let mut units: Vec<Unit> = self
            .cases
            .iter()
            .map(|c| Unit::Case(c.name.clone()))
            .collect();
        for (case, samples) in &self.samples {
            units.extend(samples.iter().map(|(s, _)| Unit::Sample(case.clone(), *s)));
        }
        units.extend(
            self.benchmarks
                .iter()
                .map(|b| Unit::Benchmark(b.case.clone())),
        );
        UnitList::new(&units)
    }
}

/// `shard.json`: what a partial archive is part of, and what it holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardManifest {
    /// [`SHARD_FORMAT`].
    pub format: String,
    /// [`SHARD_SCHEMA`].
    pub schema: u32,
    pub shard: ShardSpec,
    /// The study file, absolute: the merge reads it from there.
    pub study_path: PathBuf,
    /// [`crate::report::canonical_hash`] of the study as loaded, before `--seed`.
    pub study_blake3: String,
    /// The run's selected cases, in execution order.
    pub cases: Vec<String>,
    pub units: UnitList,
    /// BLAKE3 of `units.cbor`.
    pub payload_blake3: String,
    /// The machine that computed the shard, and its Slurm job, when known.
    pub host: Option<String>,
    pub slurm_job: Option<String>,
    /// The shard's own run manifest: version, revision, study file, seed, threads, timings.
    pub run: Manifest,
}

#[derive(Debug)]
pub struct ShardOutcome {
    pub out: PathBuf,
    pub manifest: ShardManifest,
}

/// `spurlab run STUDY --shard K/N`: computes the units of shard `spec` and writes the partial
/// archive (default `reports/<name>.shard-K-of-N`).
pub fn run_shard(study_path: &Path, options: &RunOptions, spec: ShardSpec) -> Result<ShardOutcome> {
    let started = Instant::now();
    // The merge reads the study from here, and it must load to the same content.
    let study_path = std::fs::canonicalize(study_path)
        .map_err(|e| Error::Usage(format!("{}: {e}", study_path.display())))?;
    let setup = Setup::load(&study_path, options)?;
    let units = split(&setup.study, &setup.selected, spec.count).swap_remove(spec.index);
    let listed = UnitList::new(&units);
    let out = options.out.clone().unwrap_or_else(|| {
        Path::new("reports").join(format!(
            "{}.shard-{}-of-{}",
            setup.study.name, spec.index, spec.count
        ))
    });
    let mut role = Role::Shard {
        holds: units.into_iter().collect(),
        samples: BTreeMap::new(),
    };
    let run = setup.pool.install(|| {
        crate::run::run_cases(
            &setup.study,
            &setup.selected,
            &setup.cache,
            &setup.progress,
            &mut role,
        )
    })?;
    let Role::Shard { samples, .. } = role else {
        unreachable!("the role stays a shard's")
    };
    let payload = Payload {
        cases: run.cases,
        samples,
        benchmarks: run.benchmark,
    };
    debug_assert_eq!(payload.units(), listed);
    let mut bytes = Vec::new();
    ciborium::into_writer(&payload, &mut bytes).map_err(|e| Error::Stage {
        stage: "output",
        message: format!("encoding the shard's units: {e}"),
    })?;
    let mut run_manifest = setup.manifest()?;
    run_manifest.finish(setup.progress.timings(), started.elapsed().as_secs_f64());
    let manifest = ShardManifest {
        format: SHARD_FORMAT.into(),
        schema: SHARD_SCHEMA,
        shard: spec,
        study_path,
        study_blake3: setup.study_hash.clone(),
        cases: setup.selected.clone(),
        units: listed,
        payload_blake3: crate::report::blake3_hex(&bytes),
        host: std::fs::read_to_string("/proc/sys/kernel/hostname")
            .ok()
            .map(|h| h.trim().to_string()),
        slurm_job: slurm_job(),
        run: run_manifest,
    };
    let json = serde_json::to_string_pretty(&manifest).expect("a shard manifest serializes") + "\n";
    write_atomically(&out, |dir| -> std::result::Result<(), Error> {
        let write = |name: &str, contents: &[u8]| {
            std::fs::write(dir.join(name), contents)
                .map_err(|e| Error::io(format!("writing {}", dir.join(name).display()), e))
        };
        write(PAYLOAD_FILE, &bytes)?;
        write(MANIFEST_FILE, json.as_bytes())
    })?;
    Ok(ShardOutcome { out, manifest })
}

/// The Slurm job and array task this process runs in, as `job_task`, when it does.
fn slurm_job() -> Option<String> {
    let var = |k: &str| std::env::var(k).ok().filter(|v| !v.is_empty());
    match (var("SLURM_ARRAY_JOB_ID"), var("SLURM_ARRAY_TASK_ID")) {
        (Some(job), Some(task)) => Some(format!("{job}_{task}")),
        _ => var("SLURM_JOB_ID"),
    }
}

impl From<crate::report::OutputError> for Error {
    fn from(e: crate::report::OutputError) -> Self {
        Error::Stage {
            stage: "output",
            message: e.to_string(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_specs_parse_and_reject_what_is_not_k_of_n() {
        assert_eq!(
            "2/7".parse::<ShardSpec>(),
            Ok(ShardSpec { index: 2, count: 7 })
        );
        assert_eq!("0/1".parse::<ShardSpec>().unwrap().to_string(), "0/1");
        for bad in ["3/3", "1/0", "-1/2", "1", "a/b", "1/2/3"] {
            assert!(bad.parse::<ShardSpec>().is_err(), "{bad}");
        }
    }

    #[test]
    fn unit_lists_compress_sample_runs_into_ranges() {
        let s = |i| Unit::Sample("F".into(), i);
        let units = [Unit::Case("A".into()), s(0), s(1), s(2), s(5), s(7), s(8)];
        let list = UnitList::new(&units);
        assert_eq!(list.cases, ["A"]);
        assert_eq!(list.samples["F"], [[0, 3], [5, 6], [7, 9]]);
        assert_eq!(list.len(), units.len());
        assert_eq!(list.units(), units);
        let fewer = UnitList::new(&units[..6]);
        assert_eq!(list.first_difference(&fewer), Some((s(8), true)));
        assert_eq!(fewer.first_difference(&list), Some((s(8), false)));
        assert_eq!(list.first_difference(&list), None);
    }

    /// The paper's study with the cases these tests describe: the optimizations A–E, D_tip,
    /// F's Monte-Carlo of D and the paper's two designs (not the robust case G's).
    fn study() -> Study {
        let mut study = crate::study::load(Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/studies/paper.yaml"
        )))
        .unwrap();
        let kept = ["A", "B", "C", "D", "E", "D_tip", "F", "D_paper", "E_paper"];
        study.cases.retain(|c| kept.contains(&c.name.as_str()));
        study
    }

    #[test]
    fn every_unit_lands_in_exactly_one_shard() {
        let study = study();
        let selected: Vec<String> = study.cases.iter().map(|c| c.name.clone()).collect();
        let all = plan(&study, &selected);
        let benchmarks = study.benchmark.as_ref().map_or(0, |b| b.cases.len());
        assert!(
            benchmarks > 0,
            "the paper's study benchmarks its optimizers"
        );
        assert_eq!(
            all.len(),
            selected.len() + 200 + benchmarks,
            "cases, F's 200 samples and the benchmarked cases"
        );
        for n in [1, 2, 3, 7, 300] {
            let shards = split(&study, &selected, n);
            assert_eq!(shards.len(), n);
            let mut seen: Vec<Unit> = shards.concat();
            seen.sort();
            let mut expected = all.clone();
            expected.sort();
            assert_eq!(seen, expected, "{n} shards");
            assert_eq!(split(&study, &selected, n), shards, "deterministic");
        }
    }

    #[test]
    fn the_split_balances_the_estimated_cost() {
        // The paper's study: case E's dynamic optimization outweighs everything else, so with
        // two shards one computes E and the other all the rest.
        let study = study();
        let selected: Vec<String> = study.cases.iter().map(|c| c.name.clone()).collect();
        let shards = split(&study, &selected, 2);
        let with_e = shards
            .iter()
            .position(|s| s.contains(&Unit::Case("E".into())))
            .unwrap();
        assert_eq!(shards[with_e], [Unit::Case("E".into())]);
        // With many shards, F's samples spread out, each shard recomputing the cheap static
        // optimum D that F takes its modifications from.
        let shards = split(&study, &selected, 8);
        let with_samples = shards
            .iter()
            .filter(|s| s.iter().any(|u| matches!(u, Unit::Sample(..))))
            .count();
        assert_eq!(with_samples, 7, "every shard but E's");
        let load = |s: &[Unit]| s.iter().map(|u| cost(&study, u)).sum::<f64>();
        let loads: Vec<f64> = shards
            .iter()
            .filter(|s| !s.contains(&Unit::Case("E".into())))
            .map(|s| load(s))
            .collect();
        let (lo, hi) = loads
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |(a, b), &l| (a.min(l), b.max(l)));
        let slack = cost(&study, &Unit::Sample("F".into(), 0)) + 2.0 * design_cost(&study, "D");
        assert!(hi - lo <= slack, "{loads:?}");
    }

    #[test]
    fn an_expensive_design_keeps_its_samples_together() {
        // F takes E's (dynamic, expensive) optimum instead of D's: recomputing E in every shard
        // that holds samples would cost more than the samples, so they stay with E's shard.
        let mut study = study();
        let f = study.cases.iter_mut().find(|c| c.name == "F").unwrap();
        f.profile = CaseProfile::FromCase("E".into());
        let selected: Vec<String> = study.cases.iter().map(|c| c.name.clone()).collect();
        let shards = split(&study, &selected, 4);
        let holding: Vec<usize> = (0..4)
            .filter(|&s| shards[s].iter().any(|u| matches!(u, Unit::Sample(..))))
            .collect();
        let with_e: Vec<usize> = (0..4)
            .filter(|&s| shards[s].contains(&Unit::Case("E".into())))
            .collect();
        assert_eq!(holding, with_e, "{shards:?}");
    }
}
