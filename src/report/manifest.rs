//! The run manifest (`manifest.json`): what produced a report, and how long it took.
//!
//! Everything here varies legitimately between runs of the same study (timings, threads) or
//! identifies the inputs (hashes, version, revision); `results.json` holds only results, so
//! `spurlab diff` compares results alone.
//!
//! The git revision is taken at **build time**: `build.rs` runs `git rev-parse HEAD` (plus
//! `git status --porcelain` for a `-dirty` suffix) and passes it as `SPURLAB_GIT_REVISION`. It
//! names the code that was compiled, wherever the binary later runs; a run-time `git` call
//! would name whatever checkout the working directory happens to be in. Built outside a git
//! checkout (e.g. from a crate tarball) it is `None`. The compiler (`rustc -V`, also from
//! `build.rs`) and the BLAKE3 of the `Cargo.lock` compiled in name the rest of what built the
//! binary: the same revision under another compiler or other dependency versions may round
//! differently.

use super::context::{MetaItem, Table, format_sig};
use super::progress::StageTiming;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The manifest schema version, bumped when fields change meaning.
pub const MANIFEST_SCHEMA: u32 = 1;

/// The git revision the binary was built from (`<sha>` or `<sha>-dirty`), if known.
pub fn git_revision() -> Option<&'static str> {
    option_env!("SPURLAB_GIT_REVISION").filter(|r| !r.is_empty())
}

/// The compiler the binary was built with (`rustc -V`), if known.
pub fn rustc_version() -> Option<&'static str> {
    option_env!("SPURLAB_RUSTC_VERSION").filter(|r| !r.is_empty())
}

/// BLAKE3 of the `Cargo.lock` the binary was built with: the exact dependency versions.
pub fn cargo_lock_blake3() -> String {
    blake3_hex(include_bytes!("../../Cargo.lock"))
}

/// BLAKE3 hash of `bytes`, as 64 hex digits.
pub fn blake3_hex(bytes: &[u8]) -> String {
    blake3::hash(bytes).to_hex().to_string()
}

/// BLAKE3 hash of a canonical serialisation of `value`: its JSON with object keys sorted,
/// prefixed by `schema` so a schema change changes the hash. Two studies that parse to the
/// same content hash the same, whatever their YAML formatting and comments.
pub fn canonical_hash<T: Serialize>(value: &T, schema: u32) -> Result<String, serde_json::Error> {
    // Going through Value sorts keys (serde_json's Map is a BTreeMap without the
    // preserve_order feature, which this crate does not enable).
    let v = serde_json::to_value(value)?;
    let mut bytes = format!("spurlab-schema-{schema}\n").into_bytes();
    bytes.extend(serde_json::to_vec(&v)?);
    Ok(blake3_hex(&bytes))
}

/// Where an archive holds the study it ran, paths relative to the archive.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ArchivedStudy {
    /// The study file as given, then each file it extends, byte for byte, at their paths
    /// relative to the folder that holds them all (`study/given/paper-quick.yaml`, …).
    pub given: Vec<String>,
    /// The study as resolved: `extends` merged and every default filled in
    /// (`study/resolved.yaml`); `spurlab reproduce` runs this one.
    pub resolved: String,
}

/// The content of `manifest.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// [`MANIFEST_SCHEMA`].
    pub schema: u32,
    /// spurlab's version (`CARGO_PKG_VERSION`).
    pub spurlab_version: String,
    /// Build-time git revision, see [`git_revision`].
    pub git_revision: Option<String>,
    /// The compiler, see [`rustc_version`] (none in archives before it was recorded).
    pub rustc: Option<String>,
    /// BLAKE3 of the build's `Cargo.lock`, see [`cargo_lock_blake3`].
    pub cargo_lock_blake3: Option<String>,
    /// The study file as given on the command line.
    pub study_file: String,
    /// BLAKE3 of the study file's bytes.
    pub study_file_blake3: String,
    /// BLAKE3 of the parsed study ([`canonical_hash`]), when the caller sets it.
    pub study_content_blake3: Option<String>,
    /// Where the archive holds its study (none in archives before they did).
    pub study_archived: Option<ArchivedStudy>,
    /// The study seed.
    pub seed: u64,
    /// Worker threads (rayon).
    pub threads: usize,
    /// Wall time per stage, in order.
    pub stages: Vec<StageTiming>,
    /// Wall time of the whole run in seconds.
    pub total_wall_s: f64,
}

impl Manifest {
    /// A manifest for a run of the study at `study_file` with contents `study_bytes`; stages
    /// and the total are filled in at the end with [`Manifest::finish`].
    pub fn new(study_file: &Path, study_bytes: &[u8], seed: u64, threads: usize) -> Self {
        Manifest {
            schema: MANIFEST_SCHEMA,
            spurlab_version: env!("CARGO_PKG_VERSION").to_string(),
            git_revision: git_revision().map(str::to_string),
            rustc: rustc_version().map(str::to_string),
            cargo_lock_blake3: Some(cargo_lock_blake3()),
            study_file: study_file.display().to_string(),
            study_file_blake3: blake3_hex(study_bytes),
            study_content_blake3: None,
            study_archived: None,
            seed,
            threads,
            stages: Vec::new(),
            total_wall_s: 0.0,
        }
    }

    /// Records the stage timings and the total wall time.
    pub fn finish(&mut self, stages: Vec<StageTiming>, total_wall_s: f64) {
        self.stages = stages;
        self.total_wall_s = total_wall_s;
    }

    /// Pretty JSON with a trailing newline.
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("a manifest always serializes");
        s.push('\n');
        s
    }

    /// The facts for the top of a report: study, hash, seed, version, revision, threads,
    /// total wall time.
    pub fn meta_items(&self) -> Vec<MetaItem> {
        vec![
            MetaItem::new("Study", &self.study_file),
            MetaItem::new(
                "Study BLAKE3",
                self.study_file_blake3.chars().take(16).collect::<String>(),
            ),
            MetaItem::new("Seed", self.seed.to_string()),
            MetaItem::new("spurlab", &self.spurlab_version),
            MetaItem::new(
                "Revision",
                self.git_revision.as_deref().unwrap_or("unknown"),
            ),
            MetaItem::new("rustc", self.rustc.as_deref().unwrap_or("unknown")),
            MetaItem::new("Threads", self.threads.to_string()),
            MetaItem::new(
                "Wall time",
                format!("{} s", format_sig(self.total_wall_s, 3)),
            ),
        ]
    }

    /// Table of the stage timings.
    pub fn timings_table(&self) -> Table {
        let mut t = Table::new(
            "timings",
            "Wall time per stage.",
            vec![
                "Stage".into(),
                "Steps".into(),
                "Wall time (s)".into(),
                "Share (%)".into(),
            ],
        );
        for s in &self.stages {
            let share = if self.total_wall_s > 0.0 {
                100.0 * s.wall_s / self.total_wall_s
            } else {
                0.0
            };
            t = t.row(vec![
                s.name.clone(),
                s.steps.to_string(),
                format_sig(s.wall_s, 3),
                format!("{share:.1}"),
            ]);
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    #[test]
    fn manifest_round_trips_through_json() {
        let mut m = Manifest::new(Path::new("studies/paper.yaml"), b"seed: 1\n", 1, 2);
        m.finish(
            vec![StageTiming {
                name: "fe".into(),
                steps: 10,
                wall_s: 0.5,
            }],
            1.0,
        );
        let back: Manifest = serde_json::from_str(&m.to_json()).unwrap();
        assert_eq!(back, m);
        assert_eq!(m.spurlab_version, env!("CARGO_PKG_VERSION"));
        assert_eq!(m.study_file_blake3, blake3_hex(b"seed: 1\n"));
        assert_eq!(m.study_file_blake3.len(), 64);
        assert_eq!(m.timings_table().rows[0], ["fe", "10", "0.500", "50.0"]);
    }

    #[test]
    fn canonical_hash_ignores_map_order_and_sees_content_and_schema() {
        let a: HashMap<&str, f64> = [("module_mm", 3.0), ("teeth", 28.0)].into();
        let b: HashMap<&str, f64> = [("teeth", 28.0), ("module_mm", 3.0)].into();
        let c: HashMap<&str, f64> = [("teeth", 29.0), ("module_mm", 3.0)].into();
        assert_eq!(
            canonical_hash(&a, 1).unwrap(),
            canonical_hash(&b, 1).unwrap()
        );
        assert_ne!(
            canonical_hash(&a, 1).unwrap(),
            canonical_hash(&c, 1).unwrap()
        );
        assert_ne!(
            canonical_hash(&a, 1).unwrap(),
            canonical_hash(&a, 2).unwrap()
        );
    }

    #[test]
    fn manifests_of_older_archives_still_read() {
        // reports/paper's manifest predates the compiler, Cargo.lock and embedded study.
        let old = r#"{"schema": 1, "spurlab_version": "0.1.0", "git_revision": null,
            "study_file": "studies/paper.yaml", "study_file_blake3": "ab",
            "study_content_blake3": null, "seed": 1, "threads": 2, "stages": [],
            "total_wall_s": 1.0}"#;
        let m: Manifest = serde_json::from_str(old).unwrap();
        assert_eq!(
            (m.rustc, m.cargo_lock_blake3, m.study_archived),
            (None, None, None)
        );
        let now = Manifest::new(Path::new("s.yaml"), b"", 1, 1);
        assert_eq!(now.cargo_lock_blake3.unwrap().len(), 64);
        if let Some(r) = now.rustc {
            assert!(r.starts_with("rustc "), "{r}");
        }
    }

    #[test]
    fn git_revision_is_a_sha_when_built_in_a_checkout() {
        if let Some(rev) = git_revision() {
            let sha = rev.trim_end_matches("-dirty");
            assert_eq!(sha.len(), 40, "{rev}");
            assert!(sha.bytes().all(|b| b.is_ascii_hexdigit()));
        }
    }
}
