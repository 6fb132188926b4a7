use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// Set (to anything but `0` or empty) where a Slurm must answer: CI, after
/// `scripts/slurm-local.sh start`. Unset, the test is skipped when none does.
const REQUIRED: &str = "SPURLAB_SLURM_REQUIRED";

/// Longest wait for the submitted jobs; the quick study's shards and merge take seconds.
const WAIT: Duration = Duration::from_secs(600);

const REPO: &str = env!("CARGO_MANIFEST_DIR");

/// Why no Slurm answers here, if none does: `sinfo` must run and show a node that can take jobs.
fn no_slurm() -> Option<String> {
    let o = match Command::new("sinfo").args(["-h", "-o", "%T"]).output() {
        Ok(o) => o,
        Err(e) => return Some(format!("cannot run sinfo: {e}")),
    };
    let states = String::from_utf8_lossy(&o.stdout);
    let usable = ["idle", "mixed", "allocated", "completing"];
    if !o.status.success() {
        Some(format!(
            "sinfo failed: {}",
            String::from_utf8_lossy(&o.stderr).trim()
        ))
    } else if !states
        .lines()
        .any(|s| usable.iter().any(|u| s.starts_with(u)))
    {
        Some(format!("no node takes jobs (sinfo: {})", states.trim()))
    } else {
        None
    }
}

/// The command lines of the README's "On a cluster" block, comments removed.
fn readme_commands() -> Vec<String> {
    let readme = std::fs::read_to_string(Path::new(REPO).join("README.md")).unwrap();
    let section = readme
        .split("\n## On a cluster\n")
        .nth(1)
        .expect("the README has a section \"On a cluster\"");
    let block = section
        .split("```sh\n")
        .nth(1)
        .and_then(|b| b.split("```").next())
        .expect("the section starts with a sh block");
    block
        .lines()
        .map(|l| l.split(" #").next().unwrap().trim().to_string())
        .filter(|l| !l.is_empty())
        .collect()
}

/// Cancels the submitted jobs unless disarmed (on timeout, and when the test panics).
struct Submitted(Vec<String>);

impl Drop for Submitted {
    fn drop(&mut self) {
        if !self.0.is_empty() {
            let _ = Command::new("scancel").args(&self.0).status();
        }
    }
}

/// Whether any of `ids` is still queued or running.
fn queued(ids: &[String]) -> bool {
    let o = Command::new("squeue")
        .args(["-h", "-o", "%i %T", "-j", &ids.join(",")])
        .output()
        .unwrap();
    // squeue fails on ids it has already forgotten: then they are done.
    o.status.success() && !String::from_utf8_lossy(&o.stdout).trim().is_empty()
}

fn logs(dir: &Path) -> String {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return format!("(no logs in {})", dir.display());
    };
    let mut out = String::new();
    for e in entries.flatten() {
        out += &format!(
            "--- {}\n{}\n",
            e.path().display(),
            std::fs::read_to_string(e.path()).unwrap_or_default()
        );
    }
    out
}

fn run(program: &str, args: &[String]) -> Output {
    Command::new(program)
        .args(args)
        .current_dir(REPO)
        .output()
        .unwrap_or_else(|e| panic!("{program}: {e}"))
}

#[test]
fn the_readme_cluster_run_gives_the_unsharded_archive() {
    if let Some(why) = no_slurm() {
        let required = std::env::var(REQUIRED).is_ok_and(|v| !v.is_empty() && v != "0");
        assert!(
            !required,
            "{REQUIRED} is set, but no Slurm answers: {why} (scripts/slurm-local.sh start)"
        );
        eprintln!(
            "skipped: no Slurm answers here ({why}); `scripts/slurm-local.sh start` starts a \
             local one, and {REQUIRED}=1 makes this a failure"
        );
        return;
    }
    let scratch = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("slurm");
    let _ = std::fs::remove_dir_all(&scratch);
    std::fs::create_dir_all(&scratch).unwrap();
    // `reports/…` of the README goes to the scratch folder.
    let arg = |a: &str| -> String {
        match a.strip_prefix("reports/") {
            Some(rest) => scratch.join(rest).display().to_string(),
            None => a.to_string(),
        }
    };
    let mut submitted = Submitted(Vec::new());
    let mut ran = Vec::new();
    for line in readme_commands() {
        let words: Vec<&str> = line.split_whitespace().collect();
        let args: Vec<String> = words[1..].iter().map(|a| arg(a)).collect();
        let output = match words[0] {
            "spurlab" => run(env!("CARGO_BIN_EXE_spurlab"), &args),
            "cmp" => run("cmp", &args),
            "scripts/slurm-local.sh" => run(&format!("{REPO}/{}", words[0]), &args),
            "squeue" => {
                let start = Instant::now();
                while queued(&submitted.0) {
                    assert!(
                        start.elapsed() < WAIT,
                        "the jobs {:?} did not end within {WAIT:?} (cancelled)",
                        submitted.0
                    );
                    std::thread::sleep(Duration::from_millis(500));
                }
                ran.push(line);
                continue;
            }
            other => panic!("the README's cluster block runs `{other}`, unknown to this test"),
        };
        let stdout = String::from_utf8_lossy(&output.stdout).to_string();
        assert!(
            output.status.success(),
            "`{line}` failed:\n{stdout}\n{}\n{}",
            String::from_utf8_lossy(&output.stderr),
            logs(&scratch.join("paper-quick-cluster.slurm/logs"))
        );
        if line.starts_with("spurlab slurm") {
            // "array job 12: 3 shards; merge job 13: …"
            let ids: Vec<String> = stdout
                .split("job ")
                .skip(1)
                .filter_map(|s| s.split(':').next())
                .map(str::to_string)
                .collect();
            assert_eq!(ids.len(), 2, "job ids in: {stdout}");
            submitted.0 = ids;
        }
        ran.push(line);
    }
    // The block submitted, waited, ran unsharded, compared byte for byte and with diff.
    for what in [
        "spurlab slurm",
        "squeue",
        "spurlab run",
        "cmp",
        "spurlab diff",
    ] {
        assert!(
            ran.iter().any(|l| l.starts_with(what)),
            "the README's cluster block no longer runs `{what}`: {ran:?}"
        );
    }
    let archive = scratch.join("paper-quick-cluster");
    let shards: serde_json::Value =
        serde_json::from_slice(&std::fs::read(archive.join("shards.json")).unwrap()).unwrap();
    let jobs: Vec<&str> = shards
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["slurm_job"].as_str().unwrap_or(""))
        .collect();
    assert!(
        jobs.iter()
            .all(|j| j.starts_with(&format!("{}_", submitted.0[0]))),
        "every shard ran as a task of the array job {}: {jobs:?}",
        submitted.0[0]
    );
    submitted.0.clear();
}
