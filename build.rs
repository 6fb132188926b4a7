//! Records, for the run manifest, the compiler (`SPURLAB_RUSTC_VERSION`: `rustc -V`,
//! `spurlab::report::rustc_version`) and the git revision the crate is built from
//! (`spurlab::report::git_revision`): `SPURLAB_GIT_REVISION=<sha>` or `<sha>-dirty` when tracked
//! files other than the report archives under `reports/` differ from HEAD; empty outside a git
//! checkout or without git. Archives are outputs: regenerating one does not change the code.
//!
//! Build time rather than run time, because the manifest must name the code that was compiled,
//! not whatever checkout the binary happens to run in.

use std::path::PathBuf;
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=RUSTC");
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let version = Command::new(rustc)
        .arg("-V")
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default();
    println!("cargo:rustc-env=SPURLAB_RUSTC_VERSION={version}");
    let revision = git(&["rev-parse", "HEAD"]).unwrap_or_default();
    if !revision.is_empty() {
        let dirty = git(&[
            "status",
            "--porcelain",
            "--untracked-files=no",
            "--",
            ".",
            ":!reports",
        ])
        .is_some_and(|s| !s.is_empty());
        let revision = if dirty {
            format!("{revision}-dirty")
        } else {
            revision
        };
        println!("cargo:rustc-env=SPURLAB_GIT_REVISION={revision}");
        // Re-run when HEAD moves (commit, checkout) or the tracked sources change. Only existing
        // paths: cargo re-runs on every build for a missing one.
        let mut watch: Vec<PathBuf> = Vec::new();
        if let Some(dir) = git(&["rev-parse", "--git-dir"]) {
            watch.push(PathBuf::from(&dir).join("HEAD"));
            watch.push(PathBuf::from(&dir).join("index"));
        }
        if let Some(common) = git(&["rev-parse", "--git-common-dir"]) {
            watch.push(PathBuf::from(&common).join("refs").join("heads"));
            watch.push(PathBuf::from(&common).join("packed-refs"));
        }
        for p in [
            "src",
            "templates",
            "benches",
            "tests",
            "Cargo.toml",
            "Cargo.lock",
        ] {
            watch.push(PathBuf::from(p));
        }
        for p in watch.iter().filter(|p| p.exists()) {
            println!("cargo:rerun-if-changed={}", p.display());
        }
    } else {
        println!("cargo:rustc-env=SPURLAB_GIT_REVISION=");
    }
}
