//! A mutational fuzz harness over everything `spurlab` reads: study files (numbers, types, keys,
//! nesting, `extends:` to special and outside files), the command line's counts and numbers,
//! and archives (manifest.json, results.json, the archived study, shard.json and units.cbor).
//!
//! Each case mutates a copy of `studies/paper-quick.yaml` (and the paper study it extends) or
//! of `reports/paper-quick`'s reproducible core, runs the built binary on it in its own folder
//! (working directory, TMPDIR and cache inside it) and asserts: an exit status of 0, 1 or 2
//! (no signal, no abort), no "panicked" on stderr, the end within [`CASE_TIMEOUT`], and no
//! byte of a canary file from outside the input in anything the case wrote. Every command is
//! one that must end fast: `check`, `geometry`, `init`, `ste`/`sweep`/`slurm` with a count
//! drawn out of bounds, `diff`, `reproduce ARCHIVE --out ARCHIVE` (refused only after every
//! check of the archive, before anything runs) and `merge` of parts whose payload cannot be
//! the one their manifest names.
//!
//! Fixed seed. `cargo test` runs [`DEFAULT_CASES`] cases; `SPURLAB_FUZZ_CASES=N` runs N (and
//! `SPURLAB_FUZZ_SEED=S` another stream), see the README.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::util::repo;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::Value;

/// Cases of the run in `cargo test` (≈ 12 s on a loaded 2-core machine).
const DEFAULT_CASES: usize = 300;
/// A case that runs longer hangs.
const CASE_TIMEOUT: Duration = Duration::from_secs(10);
/// The content of the file outside the input that no output may hold.
const CANARY: &str = "spurlab-fuzz-canary-7d1f";

/// Numbers, strings and structures that a field should not take.
const HOSTILE: &[&str] = &[
    "0",
    "-1",
    "-0.0",
    "1e300",
    "-1e300",
    "1e-300",
    ".nan",
    ".inf",
    "-.inf",
    "1e12",
    "18446744073709551615",
    "99999999999999999999999",
    "4294967296",
    "2",
    "0.5",
    "1001",
    "\"x\"",
    "\"é\u{1F980}\"",
    "[]",
    "[1, 2, 3]",
    "{}",
    "{a: 1}",
    "null",
    "~",
    "true",
    "*undefined_alias",
    "!!binary aGVsbG8=",
];

/// JSON values for archive fields.
fn hostile_json(rng: &mut ChaCha8Rng, canary: &Path) -> Value {
    let choices = [
        Value::Null,
        Value::from(0),
        Value::from(-1),
        Value::from(u64::MAX),
        Value::from(1e300),
        Value::from("é".repeat(20)),
        Value::from("\u{1F980}-dirty"),
        Value::from(""),
        Value::from("/etc/passwd"),
        Value::from(canary.display().to_string()),
        Value::from("../../canary.yaml"),
        Value::from("study/../../canary.yaml"),
        Value::from("study/link/canary.yaml"),
        serde_json::json!([]),
        serde_json::json!(["/etc/passwd"]),
        serde_json::json!(["../../canary.yaml", "study/given/paper.yaml"]),
        serde_json::json!({}),
        serde_json::json!({"index": 0, "count": 0}),
        serde_json::json!({"index": 3, "count": 1_000_000_000_000u64}),
        serde_json::json!({"A": [[0, 1_000_000_000_000u64]]}),
        serde_json::json!({"A": [[5, 2]]}),
    ];
    choices[rng.random_range(0..choices.len())].clone()
}

/// One mutation of study text.
fn mutate_text(rng: &mut ChaCha8Rng, text: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    if lines.is_empty() {
        return format!("{}\n", HOSTILE[rng.random_range(0..HOSTILE.len())]);
    }
    let i = rng.random_range(0..lines.len());
    let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    match rng.random_range(0..10) {
        // A value replaced: the text after the first `: ` of a line.
        0..=2 => {
            if let Some((key, _)) = lines[i].split_once(": ") {
                out[i] = format!("{key}: {}", HOSTILE[rng.random_range(0..HOSTILE.len())]);
            }
        }
        // A number inside a flow mapping replaced.
        3 => {
            let numbers: Vec<usize> = lines[i]
                .char_indices()
                .filter(|(_, c)| c.is_ascii_digit())
                .map(|(k, _)| k)
                .collect();
            if let Some(&k) = numbers.get(rng.random_range(0..numbers.len().max(1))) {
                let h = HOSTILE[rng.random_range(0..HOSTILE.len())];
                out[i] = format!("{}{h}{}", &lines[i][..k], &lines[i][k + 1..]);
            }
        }
        4 => {
            out.remove(i);
        }
        5 => out.insert(i, lines[rng.random_range(0..lines.len())].to_string()),
        6 => {
            let depth = [10, 70, 1000, 100_000][rng.random_range(0..4)];
            out.insert(
                i.min(out.len()),
                format!("title: {}x{}", "{a: ".repeat(depth), "}".repeat(depth)),
            );
        }
        7 => {
            let cut = rng.random_range(0..text.len());
            let cut = (0..=cut)
                .rev()
                .find(|&c| text.is_char_boundary(c))
                .unwrap_or(0);
            return text[..cut].to_string();
        }
        8 => out.insert(
            i,
            format!("{}{}", "  ".repeat(rng.random_range(0..4)), "- - - -"),
        ),
        // A name no file system holds.
        _ => out.insert(i, format!("name: {}", "n".repeat(250))),
    }
    out.join("\n") + "\n"
}

/// What a case runs, and in which folder.
struct Case {
    dir: PathBuf,
    args: Vec<String>,
}

/// Copies the quick study and the paper study it extends into `dir`, mutated.
fn study_case(rng: &mut ChaCha8Rng, dir: &Path) -> Case {
    let quick = std::fs::read_to_string(repo("studies/paper-quick.yaml")).unwrap();
    let paper = std::fs::read_to_string(repo("studies/paper.yaml")).unwrap();
    let (mut quick, mut paper) = (quick, paper);
    for _ in 0..rng.random_range(1..4) {
        if rng.random_bool(0.5) {
            quick = mutate_text(rng, &quick);
        } else {
            paper = mutate_text(rng, &paper);
        }
    }
    if rng.random_bool(0.15) {
        let target = [
            "/etc/passwd",
            "../canary.yaml",
            "special",
            "/dev/zero",
            "study.yaml",
        ][rng.random_range(0..5)];
        quick = quick.replacen("extends: paper.yaml", &format!("extends: {target}"), 1);
    }
    std::fs::write(dir.join("study.yaml"), &quick).unwrap();
    std::fs::write(dir.join("paper.yaml"), &paper).unwrap();
    std::fs::create_dir_all(dir.join("special")).unwrap();
    let study = dir.join("study.yaml").display().to_string();
    let target = ["--case", "A", "--load", "p66"].map(String::from);
    // Counts out of bounds only: a count within them would start the computation.
    let mut out_of_bounds = |bounds: [&str; 2]| {
        [bounds[0], bounds[1], "100000000000", "18446744073709551615"][rng.random_range(0..4)]
            .to_string()
    };
    let positions = out_of_bounds(["2", "1002"]);
    let speeds = out_of_bounds(["0", "10001"]);
    let args: Vec<String> = match rng.random_range(0..10) {
        0..=4 => vec!["check".into(), study],
        5..=6 => vec!["geometry".into(), study, "--json".into()],
        7 => [
            vec!["ste".into(), study, "--positions".into(), positions],
            target.to_vec(),
        ]
        .concat(),
        8 => [
            vec!["sweep".into(), study, "--speeds".into(), speeds],
            target.to_vec(),
        ]
        .concat(),
        _ => vec![
            "slurm".into(),
            study,
            "--shards".into(),
            ["0", "100001", "18446744073709551615"][rng.random_range(0..3)].into(),
        ],
    };
    Case {
        dir: dir.to_path_buf(),
        args,
    }
}

/// `spurlab init` with hostile numbers.
fn init_case(rng: &mut ChaCha8Rng, dir: &Path) -> Case {
    let mut pick = |normal: &str| {
        if rng.random_bool(0.4) {
            ["nan", "inf", "-inf", "0", "-3", "1e300", "1e-300", "1e12"][rng.random_range(0..8)]
                .to_string()
        } else {
            normal.to_string()
        }
    };
    let (z1, z2, m, b, t) = (pick("20"), pick("40"), pick("3"), pick("20"), pick("100"));
    let (x1, x2, a) = (pick("0.2"), pick("0.1"), pick("95"));
    let mut args: Vec<String> = [
        "init",
        &dir.join("new.yaml").display().to_string(),
        "--teeth",
        &format!("{z1},{z2}"),
        "--module",
        &m,
        "--face-width",
        &b,
        "--torque",
        &t,
    ]
    .map(String::from)
    .to_vec();
    if rng.random_bool(0.5) {
        args.extend(["--shift".to_string(), format!("{x1},{x2}")]);
    } else {
        args.extend(["--center-distance".to_string(), a]);
    }
    Case {
        dir: dir.to_path_buf(),
        args,
    }
}

fn read_json(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

/// A random path of object keys in `v` and the slot it leads to.
fn random_slot<'v>(rng: &mut ChaCha8Rng, v: &'v mut Value, depth: usize) -> &'v mut Value {
    if depth == 0 {
        return v;
    }
    let keys: Vec<String> = match v.as_object() {
        Some(m) if !m.is_empty() => m.keys().cloned().collect(),
        _ => return v,
    };
    let key = keys[rng.random_range(0..keys.len())].clone();
    let next = rng.random_range(0..depth + 1);
    random_slot(rng, &mut v[key.as_str()], next)
}

/// The quick archive's reproducible core in `dir/archive`, its manifest, results or study
/// mutated; `diff` or `reproduce --out` itself.
fn archive_case(rng: &mut ChaCha8Rng, dir: &Path, canary: &Path, results: &Value) -> Case {
    let archive = dir.join("archive");
    std::fs::create_dir_all(archive.join("study/given")).unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(canary.parent().unwrap(), archive.join("study/link")).unwrap();
    let from = repo("reports/paper-quick");
    for f in [
        "manifest.json",
        "study/resolved.yaml",
        "study/given/paper-quick.yaml",
        "study/given/paper.yaml",
    ] {
        std::fs::copy(from.join(f), archive.join(f)).unwrap();
    }
    let mut results = results.clone();
    let mut manifest = read_json(&archive.join("manifest.json"));
    match rng.random_range(0..6) {
        0..=1 => {
            let value = hostile_json(rng, canary);
            *random_slot(rng, &mut manifest, 2) = value;
        }
        2 => {
            let value = hostile_json(rng, canary);
            let key = ["given", "resolved"][rng.random_range(0..2)];
            manifest["study_archived"][key] = value;
        }
        3 => {
            let cases = results["cases"].as_object_mut().unwrap();
            let names: Vec<String> = cases.keys().cloned().collect();
            for n in names {
                if rng.random_bool(0.3) {
                    cases.remove(&n);
                }
            }
            if rng.random_bool(0.5) {
                results.as_object_mut().unwrap().remove("benchmark");
            }
        }
        4 => {
            let value = hostile_json(rng, canary);
            *random_slot(rng, &mut results, 1) = value;
        }
        _ => {
            let resolved = archive.join("study/resolved.yaml");
            let text = std::fs::read_to_string(&resolved).unwrap();
            let mut text = mutate_text(rng, &text);
            if rng.random_bool(0.3) {
                text = format!("extends: ../../canary.yaml\n{text}");
            }
            std::fs::write(&resolved, text).unwrap();
        }
    }
    std::fs::write(archive.join("manifest.json"), manifest.to_string()).unwrap();
    std::fs::write(archive.join("results.json"), results.to_string()).unwrap();
    let a = archive.display().to_string();
    let args = if rng.random_bool(0.3) {
        vec![
            "diff".into(),
            repo("reports/paper-quick").display().to_string(),
            a,
        ]
    } else {
        vec!["reproduce".into(), a.clone(), "--out".into(), a]
    };
    Case {
        dir: dir.to_path_buf(),
        args,
    }
}

/// Two partial archives of the quick study's case A, their shard.json mutated, their payload
/// random bytes (its hash recorded, or not).
fn shard_case(rng: &mut ChaCha8Rng, dir: &Path, canary: &Path) -> Case {
    let run = read_json(&repo("reports/paper-quick/manifest.json"));
    let mut parts = Vec::new();
    for k in 0..2 {
        let part = dir.join(format!("part{k}"));
        std::fs::create_dir_all(&part).unwrap();
        let payload: Vec<u8> = (0..rng.random_range(0..64)).map(|_| rng.random()).collect();
        std::fs::write(part.join("units.cbor"), &payload).unwrap();
        let mut v = serde_json::json!({
            "format": "spurlab-shard",
            "schema": 1,
            "shard": {"index": k, "count": 2},
            "study_path": repo("studies/paper-quick.yaml"),
            "study_blake3": "0".repeat(64),
            "cases": ["A"],
            "units": {"cases": ["A"], "samples": {}},
            "payload_blake3": blake3::hash(&payload).to_hex().to_string(),
            "host": null,
            "slurm_job": null,
            "run": run.clone(),
        });
        for _ in 0..rng.random_range(1..3) {
            let value = hostile_json(rng, canary);
            *random_slot(rng, &mut v, 2) = value;
        }
        std::fs::write(part.join("shard.json"), v.to_string()).unwrap();
        parts.push(part.display().to_string());
    }
    let mut args = vec!["merge".to_string()];
    args.extend(parts);
    args.extend(["--out".into(), dir.join("merged").display().to_string()]);
    Case {
        dir: dir.to_path_buf(),
        args,
    }
}

/// Every file under `dir` (not following links).
fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries.flatten() {
            let t = e.file_type().unwrap();
            if t.is_dir() {
                out.extend(files(&e.path()));
            } else if t.is_file() {
                out.push(e.path());
            }
        }
    }
    out
}

/// Runs a case; its exit status, or what went wrong.
fn run(case: &Case, inputs: &[PathBuf]) -> Result<i32, String> {
    let cwd = case.dir.join("cwd");
    let tmp = case.dir.join("tmp");
    std::fs::create_dir_all(&cwd).unwrap();
    std::fs::create_dir_all(&tmp).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_spurlab"))
        .args(&case.args)
        .current_dir(&cwd)
        .env("TMPDIR", &tmp)
        .env("HOME", &tmp)
        .env("XDG_CACHE_HOME", tmp.join("cache"))
        .env("SPURLAB_PROGRESS", "off")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Read stderr while the case runs: a long message must not block it.
    let mut pipe = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = std::io::Read::read_to_string(&mut pipe, &mut text);
        text
    });
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if started.elapsed() > CASE_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!("no end within {CASE_TIMEOUT:?}"));
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let stderr = reader.join().unwrap();
    if stderr.contains("panicked") {
        return Err(format!("panic: {stderr}"));
    }
    let code = match status.code() {
        Some(c @ 0..=2) => c,
        _ => return Err(format!("exit status {status}: {stderr}")),
    };
    for f in files(&case.dir) {
        if inputs.contains(&f) {
            continue;
        }
        if std::fs::read(&f).is_ok_and(|b| b.windows(CANARY.len()).any(|w| w == CANARY.as_bytes()))
        {
            return Err(format!(
                "{} holds the canary from outside the input",
                f.display()
            ));
        }
    }
    Ok(code)
}

#[test]
fn hostile_inputs_end_in_a_documented_status_without_panic_hang_or_leak() {
    let cases: usize = std::env::var("SPURLAB_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(DEFAULT_CASES);
    let seed: u64 = std::env::var("SPURLAB_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(24);
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("fuzz-{seed}"));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(&root).unwrap();
    let canary = root.join("canary.yaml");
    std::fs::write(&canary, format!("# {CANARY}\nname: canary\n")).unwrap();
    let results = read_json(&repo("reports/paper-quick/results.json"));
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut failures = Vec::new();
    let mut kinds = [0usize; 4];
    let mut statuses = [0usize; 3];
    let started = Instant::now();
    for n in 0..cases {
        if n > 0 && n % 1000 == 0 {
            eprintln!(
                "fuzz: {n} cases in {:.0} s, {} failures so far",
                started.elapsed().as_secs_f64(),
                failures.len()
            );
        }
        let dir = root.join(format!("case-{n}"));
        std::fs::create_dir_all(&dir).unwrap();
        let kind = match rng.random_range(0..10) {
            0..=4 => 0,
            5 => 1,
            6..=7 => 2,
            _ => 3,
        };
        kinds[kind] += 1;
        let case = match kind {
            0 => study_case(&mut rng, &dir),
            1 => init_case(&mut rng, &dir),
            2 => archive_case(&mut rng, &dir, &canary, &results),
            _ => shard_case(&mut rng, &dir, &canary),
        };
        let inputs = files(&dir);
        match run(&case, &inputs) {
            Ok(code) => {
                statuses[code as usize] += 1;

                let _ = std::fs::remove_dir_all(&dir);
            }
            Err(what) => {
                failures.push(format!("case {n}: spurlab {}: {what}", case.args.join(" ")))
            }
        }
    }
    let leaked: Vec<_> = std::fs::read_dir(&root)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with("case-") && n != "canary.yaml")
        .collect();
    assert!(leaked.is_empty(), "written beside the cases: {leaked:?}");
    eprintln!(
        "fuzz: {cases} cases (seed {seed}; studies {}, init {}, archives {}, shards {}) in {:.1} s: \
         exit 0 {}, 1 {}, 2 {}; {} failures",
        kinds[0],
        kinds[1],
        kinds[2],
        kinds[3],
        started.elapsed().as_secs_f64(),
        statuses[0],
        statuses[1],
        statuses[2],
        failures.len()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    // Mutants that still check and mutants refused: the harness reaches past the parser.
    if cases >= 100 {
        assert!(statuses[0] > 0 && statuses[2] > statuses[0], "{statuses:?}");
    }
}
