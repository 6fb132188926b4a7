//! `spurlab slurm`: a sharded run as Slurm means it to be run, a job array of the shards and a
//! merge job that depends on it, and no scheduler of our own.
//!
//! [`write_job`] writes, in the job folder `<DIR>.slurm/` beside the archive `DIR`:
//! - `shards.sbatch`: `#SBATCH --array=0-(N-1)`; task K runs
//!   `spurlab run STUDY --shard K/N --out parts/shard-K --threads <cpus per task>`, with the
//!   given `--seed`, `--only` and `--cache`;
//! - `merge.sbatch`: `spurlab merge parts/shard-0 … parts/shard-(N-1) --out DIR`, every part
//!   named, so that a missing one is reported by name;
//! - `submit.sh`: submits the array, then the merge with `--dependency=afterok:<array>` and
//!   `--kill-on-invalid-dep=yes` (a failed shard cancels the merge instead of leaving it
//!   pending forever);
//! - `logs/`: `shard-K.txt` and `merge.txt`, the jobs' output, with a progress line per stage
//!   (`SPURLAB_PROGRESS=log`: a job's output is no terminal, where spurlab would be quiet).
//!
//! Every path in the scripts is absolute, the spurlab binary included (this one), because the
//! jobs run on other nodes: the study, the binary and the output must be on a file system that
//! the nodes share, as is usual on clusters. [`submit`] does what `submit.sh` does and returns
//! the two job ids.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::error::{Error, Result};

/// What `spurlab slurm` was asked to do.
#[derive(Debug, Clone, Default)]
pub struct SlurmOptions {
    /// Number of shards (array tasks), ≥ 1.
    pub shards: usize,
    /// `--partition` of both jobs (default: the cluster's default partition).
    pub partition: Option<String>,
    /// `--time` of each job (default: the partition's limit).
    pub time: Option<String>,
    /// `--cpus-per-task`, also the threads of each shard (default 1).
    pub cpus_per_task: Option<usize>,
    /// The archive; default `reports/<study name>`.
    pub out: Option<PathBuf>,
    /// Passed to every shard: `--seed`.
    pub seed: Option<u64>,
    /// Passed to every shard: `--only` (the merge takes the selection from the parts).
    pub only: Option<Vec<String>>,
    /// Passed to every shard and the merge: `--cache`, a folder the nodes share.
    pub cache: Option<PathBuf>,
}

/// The files of a written job.
#[derive(Debug, Clone)]
pub struct Job {
    /// The job folder.
    pub dir: PathBuf,
    pub shards_script: PathBuf,
    pub merge_script: PathBuf,
    pub submit_script: PathBuf,
    /// The archive the merge writes.
    pub out: PathBuf,
}

/// The job ids of a submitted job.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Submitted {
    pub array: String,
    pub merge: String,
}

/// `s` quoted for a POSIX shell.
fn quote(s: &str) -> String {
    if !s.is_empty()
        && s.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"/._-+=:,@%".contains(&b))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

fn path_arg(p: &Path) -> String {
    quote(&p.display().to_string())
}

/// `path` made absolute against the working directory, without touching the file system.
fn absolute(path: &Path) -> Result<PathBuf> {
    std::path::absolute(path).map_err(|e| Error::io(format!("resolving {}", path.display()), e))
}

/// An `#SBATCH` option line, when the option is set.
fn directive(name: &str, value: Option<&str>) -> String {
    value.map_or(String::new(), |v| {
        format!("#SBATCH --{name}={}\n", quote(v))
    })
}

/// Writes the job folder for `study` (see the module doc).
pub fn write_job(study_path: &Path, options: &SlurmOptions) -> Result<Job> {
    let max = crate::archive::MAX_SHARDS;
    if !(1..=max).contains(&options.shards) {
        return Err(Error::Usage(format!(
            "--shards {}: must lie in 1..={max}",
            options.shards
        )));
    }
    if options.cpus_per_task == Some(0) {
        return Err(Error::Usage("--cpus-per-task: at least 1".into()));
    }
    let study = crate::study::load(study_path)?;
    if let Some(name) = options
        .only
        .iter()
        .flatten()
        .find(|c| study.case(c).is_none())
    {
        return Err(Error::Usage(format!(
            "--only: the study has no case `{name}`"
        )));
    }
    let study_path = std::fs::canonicalize(study_path)
        .map_err(|e| Error::io(format!("resolving {}", study_path.display()), e))?;
    let out = absolute(
        &options
            .out
            .clone()
            .unwrap_or_else(|| Path::new("reports").join(&study.name)),
    )?;
    let name = out
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or_else(|| {
            Error::Usage(format!(
                "--out {}: must end in a folder name",
                out.display()
            ))
        })?
        .to_string();
    let dir = out.with_file_name(format!("{name}.slurm"));
    let logs = dir.join("logs");
    // The topmost folder this call creates: removed again if a later write fails, so that no
    // half-written job is left.
    let created = logs
        .ancestors()
        .take_while(|a| !a.exists())
        .last()
        .map(Path::to_path_buf);
    std::fs::create_dir_all(&logs)
        .map_err(|e| Error::io(format!("creating {}", logs.display()), e))?;
    let job = write_scripts(&study, &study_path, options, out, dir, &logs);
    if job.is_err()
        && let Some(created) = created
    {
        let _ = std::fs::remove_dir_all(created);
    }
    job
}

/// Writes the job's three scripts into `dir` (its `logs` folder made).
fn write_scripts(
    study: &crate::study::Study,
    study_path: &Path,
    options: &SlurmOptions,
    out: PathBuf,
    dir: PathBuf,
    logs: &Path,
) -> Result<Job> {
    let exe = std::env::current_exe()
        .map_err(|e| Error::io("locating the spurlab binary".to_string(), e))?;
    let n = options.shards;
    let cpus = options.cpus_per_task.unwrap_or(1);
    let part = |k: &str| dir.join("parts").join(format!("shard-{k}"));
    let common = format!(
        "{}{}#SBATCH --cpus-per-task={cpus}\n",
        directive("partition", options.partition.as_deref()),
        directive("time", options.time.as_deref()),
    );
    let seed = options
        .seed
        .map_or(String::new(), |s| format!(" --seed {s}"));
    let only = options.only.as_ref().map_or(String::new(), |o| {
        format!(" --only {}", quote(&o.join(",")))
    });
    let cache = match &options.cache {
        Some(c) => format!(" --cache {}", path_arg(&absolute(c)?)),
        None => String::new(),
    };
    let shards = format!(
        "#!/bin/bash\n\
         # Shard K of {n} of {study}, one array task each (written by `spurlab slurm`).\n\
         #SBATCH --job-name={job}\n\
         #SBATCH --array=0-{last}\n\
         {common}\
         #SBATCH --output={log}\n\
         set -euo pipefail\n\
         export SPURLAB_PROGRESS=log\n\
         exec {exe} run {study}{seed}{only}{cache} --shard \"$SLURM_ARRAY_TASK_ID/{n}\" \\\n    \
         --threads \"${{SLURM_CPUS_PER_TASK:-{cpus}}}\" --out {part}\"$SLURM_ARRAY_TASK_ID\"\n",
        study = path_arg(study_path),
        job = quote(&format!("spurlab-{}", study.name)),
        last = n - 1,
        log = path_arg(&logs.join("shard-%a.txt")),
        exe = path_arg(&exe),
        part = path_arg(&part("")),
    );
    let parts: Vec<String> = (0..n).map(|k| path_arg(&part(&k.to_string()))).collect();
    let merge = format!(
        "#!/bin/bash\n\
         # Merges the {n} shards of {study} into {out} (written by `spurlab slurm`).\n\
         #SBATCH --job-name={job}\n\
         {common}\
         #SBATCH --output={log}\n\
         set -euo pipefail\n\
         export SPURLAB_PROGRESS=log\n\
         exec {exe} merge \\\n    {parts} \\\n    --out {out}{cache} --threads \"${{SLURM_CPUS_PER_TASK:-{cpus}}}\"\n",
        study = path_arg(study_path),
        out = path_arg(&out),
        job = quote(&format!("spurlab-{}-merge", study.name)),
        log = path_arg(&logs.join("merge.txt")),
        exe = path_arg(&exe),
        parts = parts.join(" \\\n    "),
    );
    let submit = "#!/bin/sh\n\
         # Submits the shards as a job array and the merge to run after all of them succeed.\n\
         set -eu\n\
         cd \"$(dirname \"$0\")\"\n\
         array=$(sbatch --parsable shards.sbatch)\n\
         array=${array%%;*}\n\
         merge=$(sbatch --parsable --dependency=afterok:\"$array\" --kill-on-invalid-dep=yes merge.sbatch)\n\
         echo \"array job $array, merge job ${merge%%;*}\"\n";
    let job = Job {
        shards_script: dir.join("shards.sbatch"),
        merge_script: dir.join("merge.sbatch"),
        submit_script: dir.join("submit.sh"),
        dir,
        out,
    };
    for (path, text) in [
        (&job.shards_script, shards.as_str()),
        (&job.merge_script, merge.as_str()),
        (&job.submit_script, submit),
    ] {
        std::fs::write(path, text)
            .map_err(|e| Error::io(format!("writing {}", path.display()), e))?;
        make_executable(path)?;
    }
    Ok(job)
}

#[cfg(unix)]
fn make_executable(path: &Path) -> Result<()> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755))
        .map_err(|e| Error::io(format!("making {} executable", path.display()), e))
}

#[cfg(not(unix))]
fn make_executable(_: &Path) -> Result<()> {
    Ok(())
}

/// Runs `sbatch --parsable ARGS` in the job folder; the job id.
fn sbatch(dir: &Path, args: &[&str]) -> Result<String> {
    let output = Command::new("sbatch")
        .arg("--parsable")
        .args(args)
        .current_dir(dir)
        .output()
        .map_err(|e| Error::Stage {
            stage: "slurm",
            message: format!("running sbatch (is Slurm installed, is sbatch on the PATH?): {e}"),
        })?;
    if !output.status.success() {
        return Err(Error::Stage {
            stage: "slurm",
            message: format!(
                "sbatch {}: {}",
                args.join(" "),
                String::from_utf8_lossy(&output.stderr).trim()
            ),
        });
    }
    let id = String::from_utf8_lossy(&output.stdout);
    // `--parsable` prints `id` or `id;cluster`.
    Ok(id.trim().split(';').next().unwrap_or_default().to_string())
}

/// Submits a written job: the array, then the merge after it.
pub fn submit(job: &Job) -> Result<Submitted> {
    let array = sbatch(&job.dir, &["shards.sbatch"])?;
    let dependency = format!("--dependency=afterok:{array}");
    let merge = sbatch(
        &job.dir,
        &[&dependency, "--kill-on-invalid-dep=yes", "merge.sbatch"],
    )?;
    Ok(Submitted { array, merge })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shell_quoting_leaves_plain_paths_and_quotes_the_rest() {
        assert_eq!(quote("/work/a-b/c_d.yaml"), "/work/a-b/c_d.yaml");
        assert_eq!(quote("my study.yaml"), "'my study.yaml'");
        assert_eq!(quote("it's"), r"'it'\''s'");
        assert_eq!(quote(""), "''");
    }

    #[test]
    fn the_job_is_an_array_of_shards_and_a_merge_of_all_of_them() {
        let dir = std::env::temp_dir().join(format!("spurlab-slurm-{}", std::process::id()));
        let out = dir.join("my archive");
        let options = SlurmOptions {
            shards: 3,
            partition: Some("debug".into()),
            time: Some("0:10:00".into()),
            cpus_per_task: Some(2),
            out: Some(out.clone()),
            seed: Some(7),
            only: Some(vec!["A".into(), "D".into()]),
            cache: Some(dir.join("cache")),
        };
        let study = Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/studies/paper-quick.yaml"
        ));
        let job = write_job(study, &options).unwrap();
        assert_eq!(job.dir, dir.join("my archive.slurm"));
        let shards = std::fs::read_to_string(&job.shards_script).unwrap();
        let shard_line = format!(
            "--seed 7 --only A,D --cache {} --shard \"$SLURM_ARRAY_TASK_ID/3\"",
            dir.join("cache").display()
        );
        for line in [
            "#SBATCH --array=0-2",
            "#SBATCH --partition=debug",
            "#SBATCH --time=0:10:00",
            "#SBATCH --cpus-per-task=2",
            &shard_line,
            "shard-%a.txt",
        ] {
            assert!(shards.contains(line), "{line} in\n{shards}");
        }
        let merge = std::fs::read_to_string(&job.merge_script).unwrap();
        for k in 0..3 {
            assert!(merge.contains(&format!("parts/shard-{k}")), "{merge}");
        }
        assert!(!merge.contains("--array"));
        assert!(merge.contains(&format!("--cache {}", dir.join("cache").display())));
        assert!(
            merge.contains(&format!("--out '{}'", out.display())),
            "{merge}"
        );
        let submit = std::fs::read_to_string(&job.submit_script).unwrap();
        assert!(
            submit.contains("--dependency=afterok:\"$array\""),
            "{submit}"
        );
        // The scripts are valid shell.
        for script in [&job.shards_script, &job.merge_script, &job.submit_script] {
            let status = Command::new("bash").arg("-n").arg(script).status().unwrap();
            assert!(status.success(), "{}", script.display());
        }
        // A case the study does not have is named before anything is written.
        let wrong = SlurmOptions {
            only: Some(vec!["Z".into()]),
            out: Some(dir.join("other")),
            ..options
        };
        let err = write_job(study, &wrong).unwrap_err().to_string();
        assert!(err.contains("--only") && err.contains("`Z`"), "{err}");
        assert!(!dir.join("other.slurm").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
