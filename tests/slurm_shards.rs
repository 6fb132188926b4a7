use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

use crate::util::spurlab;

fn quick_study() -> &'static str {
    concat!(env!("CARGO_MANIFEST_DIR"), "/studies/paper-quick.yaml")
}

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("shards");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    let _ = std::fs::remove_dir_all(&path);
    path
}

fn assert_ok(o: &Output, what: &str) {
    assert!(
        o.status.success(),
        "{what}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// The quick study run whole (once).
fn unsharded() -> &'static Path {
    static RUN: OnceLock<PathBuf> = OnceLock::new();
    RUN.get_or_init(|| {
        let out = scratch("unsharded");
        let o = spurlab(&["run", quick_study(), "--out", out.to_str().unwrap()]);
        assert_ok(&o, "unsharded run");
        out
    })
}

/// Shard `k` of `n` of the quick study (with `extra` arguments) into `part`, one thread.
fn shard_command(k: usize, n: usize, part: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_spurlab"));
    c.args(["run", quick_study(), "--threads", "1", "--shard"])
        .arg(format!("{k}/{n}"))
        .arg("--out")
        .arg(part)
        .args(extra);
    c
}

/// The `n` shards of the quick study, run at once as separate processes.
fn run_shards(n: usize) -> Vec<PathBuf> {
    let parts: Vec<PathBuf> = (0..n)
        .map(|k| scratch(&format!("part-{k}-of-{n}")))
        .collect();
    std::thread::scope(|scope| {
        let runs: Vec<_> = parts
            .iter()
            .enumerate()
            .map(|(k, part)| scope.spawn(move || shard_command(k, n, part, &[]).output()))
            .collect();
        for (k, run) in runs.into_iter().enumerate() {
            assert_ok(&run.join().unwrap().unwrap(), &format!("shard {k}/{n}"));
        }
    });
    parts
}

/// The shards of the quick study in `n` parts (once per `n`).
fn shards(n: usize) -> &'static [PathBuf] {
    static SHARDS: [OnceLock<Vec<PathBuf>>; 8] = [const { OnceLock::new() }; 8];
    SHARDS[n].get_or_init(|| run_shards(n))
}

fn merge(parts: &[PathBuf], out: &Path) -> Output {
    let mut args: Vec<&str> = vec!["merge"];
    args.extend(parts.iter().map(|p| p.to_str().unwrap()));
    args.extend(["--out", out.to_str().unwrap()]);
    spurlab(&args)
}

fn manifest(part: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(part.join("shard.json")).unwrap()).unwrap()
}

/// Units a shard holds: case names and sample indices.
fn units(part: &Path) -> (Vec<String>, Vec<(String, usize)>) {
    let m = manifest(part);
    let cases = m["units"]["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap().to_string())
        .collect();
    let mut samples = Vec::new();
    for (case, ranges) in m["units"]["samples"].as_object().into_iter().flatten() {
        for r in ranges.as_array().unwrap() {
            let (a, b) = (r[0].as_u64().unwrap(), r[1].as_u64().unwrap());
            samples.extend((a as usize..b as usize).map(|s| (case.clone(), s)));
        }
    }
    (cases, samples)
}

#[test]
fn merged_results_are_byte_identical_to_the_unsharded_run_for_1_2_3_and_7_shards() {
    let whole = std::fs::read(unsharded().join("results.json")).unwrap();
    // Every unit in exactly one shard: the cases of the unsharded run and the samples of each
    // Monte-Carlo in it.
    let results: serde_json::Value = serde_json::from_slice(&whole).unwrap();
    let mut expected: Vec<String> = results["cases"]
        .as_object()
        .unwrap()
        .keys()
        .cloned()
        .collect();
    expected.sort();
    let mut expected_samples: Vec<(String, usize)> = results["cases"]
        .as_object()
        .unwrap()
        .iter()
        .filter_map(|(c, v)| Some((c.clone(), v["monte_carlo"]["samples"].as_u64()?)))
        .flat_map(|(c, n)| (0..n as usize).map(move |s| (c.clone(), s)))
        .collect();
    expected_samples.sort();
    assert!(expected_samples.len() >= 6, "{expected_samples:?}");
    for n in [1, 2, 3, 7] {
        let parts = shards(n);
        let mut cases = Vec::new();
        let mut samples = Vec::new();
        for p in parts {
            let (c, s) = units(p);
            cases.extend(c);
            samples.extend(s);
        }
        cases.sort();
        samples.sort();
        assert_eq!(cases, expected, "{n} shards");
        assert_eq!(samples, expected_samples, "{n} shards");

        let out = scratch(&format!("merged-{n}"));
        let o = merge(parts, &out);
        assert_ok(&o, &format!("merge of {n}"));
        let merged = std::fs::read(out.join("results.json")).unwrap();
        assert!(
            merged == whole,
            "{n} shards: results.json differs from the unsharded run's"
        );
        // The report is rendered from the same numbers: every figure and its data alike.
        for folder in ["figures", "data"] {
            for entry in std::fs::read_dir(unsharded().join(folder)).unwrap() {
                let path = entry.unwrap().path();
                let name = path.file_name().unwrap();
                assert!(
                    std::fs::read(&path).unwrap()
                        == std::fs::read(out.join(folder).join(name)).unwrap(),
                    "{n} shards: {folder}/{} differs",
                    name.to_string_lossy()
                );
            }
        }
        // The manifest tells the shards apart; shards.json keeps theirs.
        let m: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("manifest.json")).unwrap()).unwrap();
        let stages: Vec<&str> = m["stages"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["name"].as_str().unwrap())
            .collect();
        assert!(
            stages.contains(&format!("optimize E (ga) [shard {}/{n}]", which(parts, "E")).as_str()),
            "{stages:?}"
        );
        let listed: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("shards.json")).unwrap()).unwrap();
        assert_eq!(listed.as_array().unwrap().len(), n);
    }
}

/// The index of the shard among `parts` that holds case `case`.
fn which(parts: &[PathBuf], case: &str) -> usize {
    parts
        .iter()
        .position(|p| units(p).0.iter().any(|c| c == case))
        .unwrap()
}

/// A merge that must fail: exit 2, a message that contains `says`, no archive.
fn refused(parts: &[PathBuf], says: &[&str], name: &str) {
    let out = scratch(&format!("refused-{name}"));
    let o = merge(parts, &out);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{name}: {stderr}");
    for s in says {
        assert!(stderr.contains(s), "{name}: `{s}` not in: {stderr}");
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!out.exists(), "{name}: an archive was written");
    let leftovers: Vec<_> = std::fs::read_dir(out.parent().unwrap())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| {
            e.file_name()
                .to_string_lossy()
                .starts_with(&format!(".refused-{name}"))
        })
        .collect();
    assert!(leftovers.is_empty(), "{name}: staging left behind");
}

#[test]
fn a_missing_repeated_or_foreign_shard_gives_exit_2_naming_it_and_no_archive() {
    let parts = shards(3);
    let path = |p: &PathBuf| p.to_str().unwrap().to_string();
    // Shard 1 missing.
    refused(
        &[parts[0].clone(), parts[2].clone()],
        &["shard 1/3 missing"],
        "missing",
    );
    // Shard 1 twice.
    refused(
        &[
            parts[0].clone(),
            parts[1].clone(),
            parts[1].clone(),
            parts[2].clone(),
        ],
        &["shard 1/3 given 2 times", &path(&parts[1])],
        "twice",
    );
    // Shard 1 of a run with another seed: named, with the seed that differs.
    let foreign = scratch("seed-7-part-1-of-3");
    let o = shard_command(1, 3, &foreign, &["--seed", "7"])
        .output()
        .unwrap();
    assert_ok(&o, "shard 1/3 with seed 7");
    refused(
        &[parts[0].clone(), foreign.clone(), parts[2].clone()],
        &[&path(&foreign), "seed 7 against 20081001"],
        "foreign-seed",
    );
    // A shard of another split (2 shards, not 3).
    let other_split = &shards(2)[1];
    refused(
        &[parts[0].clone(), other_split.clone(), parts[2].clone()],
        &[&path(other_split), "shard count 2 against 3"],
        "foreign-split",
    );
    // A folder that is no partial archive, and a damaged payload.
    refused(
        &[
            parts[0].clone(),
            unsharded().to_path_buf(),
            parts[2].clone(),
        ],
        &[&unsharded().display().to_string(), "not a partial archive"],
        "not-a-part",
    );
    let damaged = scratch("damaged-1-of-3");
    std::fs::create_dir_all(&damaged).unwrap();
    for f in ["shard.json", "units.cbor"] {
        std::fs::copy(parts[1].join(f), damaged.join(f)).unwrap();
    }
    let mut bytes = std::fs::read(damaged.join("units.cbor")).unwrap();
    let middle = bytes.len() / 2;
    bytes[middle] ^= 1;
    std::fs::write(damaged.join("units.cbor"), bytes).unwrap();
    refused(
        &[parts[0].clone(), damaged.clone(), parts[2].clone()],
        &[&path(&damaged), "damaged"],
        "damaged",
    );
    // A manifest that leaves out one of its shard's cases.
    let edited = scratch("edited-1-of-3");
    std::fs::create_dir_all(&edited).unwrap();
    std::fs::copy(parts[1].join("units.cbor"), edited.join("units.cbor")).unwrap();
    let mut m = manifest(&parts[1]);
    let case = m["units"]["cases"].as_array_mut().unwrap().remove(0);
    std::fs::write(edited.join("shard.json"), m.to_string()).unwrap();
    refused(
        &[parts[0].clone(), edited.clone(), parts[2].clone()],
        &[
            &path(&edited),
            &format!("lacks case {}", case.as_str().unwrap()),
        ],
        "edited",
    );
}

#[test]
fn a_bad_shard_argument_is_refused() {
    for bad in ["3/3", "1/0", "x"] {
        let o = spurlab(&["run", quick_study(), "--shard", bad]);
        assert_eq!(o.status.code(), Some(2), "--shard {bad}");
        assert!(
            String::from_utf8_lossy(&o.stderr).contains("K/N"),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
}
