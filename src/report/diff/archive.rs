//! Reading a result archive for a diff: `results.json` (checked), `manifest.json` when there
//! is one, and the figures' data.
//!
//! An archive is a folder written by `spurlab run` or, for the numbers alone, a `results.json`
//! file given directly. Whatever is wrong with it is a [`DiffError`] naming the file, and the
//! CLI exits with [`DiffError::EXIT_CODE`].

use super::super::manifest::Manifest;
use super::super::style::FigureStyle;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The version of the layout of `results.json`, written as its `schema` key. An archive
/// without the key predates it and counts as schema 1.
pub const RESULTS_SCHEMA: u32 = 1;

/// Why an archive could not be read (the CLI exits with [`DiffError::EXIT_CODE`]).
#[derive(Debug, thiserror::Error)]
pub enum DiffError {
    /// The argument is neither a `results.json` file nor a folder holding one.
    #[error("{path}: no such results archive (expected a folder with results.json, or the file)")]
    Missing {
        /// The path given or looked up.
        path: PathBuf,
    },
    /// Reading failed.
    #[error("{path}: cannot read: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not valid JSON.
    #[error("{path}: invalid JSON: {source}")]
    Json {
        /// The file.
        path: PathBuf,
        /// The parser's error (with line and column).
        source: serde_json::Error,
    },
    /// The file is JSON but not what it should be.
    #[error("{path}: {message}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The manifest names a study outside the archive (the message names the key).
    #[error("{0}")]
    Outside(String),
    /// `results.json` of a schema this build does not read.
    #[error(
        "{path}: results of schema {found}, this spurlab reads schema {RESULTS_SCHEMA}; \
         compare it with the spurlab that wrote it, or run its study again"
    )]
    Schema {
        /// The file.
        path: PathBuf,
        /// Its schema.
        found: u64,
    },
    /// A tolerance is negative or not finite.
    #[error("invalid tolerance rtol={rtol}, atol={atol}: both must be finite and >= 0")]
    BadTolerance {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
    },
}

impl DiffError {
    /// The CLI's exit status on bad input.
    pub const EXIT_CODE: i32 = 2;
}

/// The `results.json` an argument names: the file itself, or `results.json` in a folder.
pub fn results_file(path: &Path) -> Result<PathBuf, DiffError> {
    let file = if path.is_dir() {
        path.join("results.json")
    } else {
        path.to_path_buf()
    };
    if file.is_file() {
        Ok(file)
    } else {
        Err(DiffError::Missing { path: file })
    }
}

fn read(path: &Path) -> Result<Vec<u8>, DiffError> {
    crate::study::read_regular(path, crate::study::MAX_ARCHIVE_MEMBER_BYTES).map_err(|source| {
        DiffError::Read {
            path: path.to_path_buf(),
            source,
        }
    })
}

/// The resolved study `relative` that `manifest` names, read inside the archive `root` only.
fn resolved_study(root: &Path, relative: &str, manifest: &Path) -> Result<Value, DiffError> {
    let invalid = |path: &Path, message: String| DiffError::Invalid {
        path: path.to_path_buf(),
        message,
    };
    let file = crate::report::inside(
        root,
        Path::new(relative),
        manifest,
        "study_archived.resolved",
    )
    .map_err(|e| DiffError::Outside(e.to_string()))?;
    let bytes =
        crate::study::read_regular(&file, crate::study::MAX_STUDY_BYTES).map_err(|source| {
            DiffError::Read {
                path: file.clone(),
                source,
            }
        })?;
    // As a study file: refused before the parser spends quadratic time on deep nesting.
    if let Some((line, column)) = std::str::from_utf8(&bytes)
        .ok()
        .and_then(crate::study::too_deep)
    {
        return Err(invalid(
            &file,
            format!(
                "nested more than {} levels deep at line {line} column {column}",
                crate::study::MAX_NESTING
            ),
        ));
    }
    serde_yaml::from_slice(&bytes)
        .map_err(|e| invalid(&file, format!("not a resolved study (YAML): {e}")))
}

/// An archive opened for comparison.
#[derive(Debug, Clone)]
pub struct Archive {
    /// The path given.
    pub path: PathBuf,
    /// The `results.json` read.
    pub results_file: PathBuf,
    /// Its bytes (reproduction compares them first).
    pub results_bytes: Vec<u8>,
    /// Its content.
    pub results: Value,
    /// `manifest.json` beside it, if there is one.
    pub manifest: Option<Manifest>,
    /// The resolved study that the manifest names (`study/resolved.yaml`), as a tree; none
    /// when the archive has no manifest or the manifest names none.
    pub study: Option<Value>,
}

impl Archive {
    /// Opens the archive at `path` (a folder, or its `results.json`).
    pub fn open(path: &Path) -> Result<Self, DiffError> {
        let results_file = results_file(path)?;
        let results_bytes = read(&results_file)?;
        let results: Value =
            serde_json::from_slice(&results_bytes).map_err(|source| DiffError::Json {
                path: results_file.clone(),
                source,
            })?;
        let Some(top) = results.as_object() else {
            return Err(DiffError::Invalid {
                path: results_file,
                message: "not a results file: the top level is not a JSON object".into(),
            });
        };
        match top.get("schema") {
            None => {}
            Some(v) => match v.as_u64() {
                Some(s) if s == u64::from(RESULTS_SCHEMA) => {}
                Some(found) => {
                    return Err(DiffError::Schema {
                        path: results_file,
                        found,
                    });
                }
                None => {
                    return Err(DiffError::Invalid {
                        path: results_file,
                        message: format!("`schema` must be a whole number, got {v}"),
                    });
                }
            },
        }
        let manifest_file = results_file.with_file_name("manifest.json");
        let manifest: Option<Manifest> = if manifest_file.is_file() {
            let bytes = read(&manifest_file)?;
            Some(
                serde_json::from_slice(&bytes).map_err(|source| DiffError::Json {
                    path: manifest_file.clone(),
                    source,
                })?,
            )
        } else {
            None
        };
        let study = match manifest.as_ref().and_then(|m| m.study_archived.as_ref()) {
            Some(archived) => Some(resolved_study(
                results_file.parent().unwrap_or(Path::new(".")),
                &archived.resolved,
                &manifest_file,
            )?),
            None => None,
        };
        Ok(Archive {
            path: path.to_path_buf(),
            results_file,
            results_bytes,
            results,
            manifest,
            study,
        })
    }

    /// The folder holding `results.json` (and the figures, when there are any).
    pub fn folder(&self) -> &Path {
        self.results_file.parent().unwrap_or(Path::new("."))
    }

    /// The ids of the figures whose data the archive holds (`data/<id>.csv`), sorted.
    pub fn figure_ids(&self) -> Vec<String> {
        let Ok(entries) = std::fs::read_dir(self.folder().join("data")) else {
            return Vec::new();
        };
        let mut ids: Vec<String> = entries
            .filter_map(|e| e.ok())
            .filter_map(|e| {
                e.file_name()
                    .to_str()
                    .and_then(|n| n.strip_suffix(".csv"))
                    .map(str::to_string)
            })
            .collect();
        ids.sort();
        ids
    }

    /// The data of figure `id`.
    pub fn figure_csv(&self, id: &str) -> Result<String, DiffError> {
        let path = self.folder().join("data").join(format!("{id}.csv"));
        String::from_utf8(read(&path)?).map_err(|_| DiffError::Invalid {
            path,
            message: "not UTF-8 text".into(),
        })
    }

    /// The style record of figure `id` (`figures/<id>.style.json`), `None` when the archive
    /// has none (it was written before style records).
    pub fn figure_style(&self, id: &str) -> Result<Option<FigureStyle>, DiffError> {
        let path = self
            .folder()
            .join("figures")
            .join(format!("{id}.style.json"));
        if !path.is_file() {
            return Ok(None);
        }
        let bytes = read(&path)?;
        serde_json::from_slice(&bytes)
            .map(Some)
            .map_err(|source| DiffError::Json { path, source })
    }

    /// The title of figure `id`: the `<title>` of its SVG, if the archive has it.
    pub fn figure_title(&self, id: &str) -> Option<String> {
        use std::io::Read as _;
        let path = self.folder().join("figures").join(format!("{id}.svg"));
        let mut head = Vec::with_capacity(4096);
        std::fs::File::open(path)
            .ok()?
            .take(4096)
            .read_to_end(&mut head)
            .ok()?;
        let text = String::from_utf8_lossy(&head);
        let start = text.find("<title>")? + "<title>".len();
        let end = start + text[start..].find("</title>")?;
        Some(
            text[start..end]
                .replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&amp;", "&"),
        )
    }

    /// A short description: the path, and from the manifest the study, seed and revision.
    pub fn label(&self) -> String {
        let mut s = self.path.display().to_string();
        if let Some(m) = &self.manifest {
            let rev = m
                .git_revision
                .as_deref()
                .map_or("unknown".to_string(), short_revision);
            s += &format!(" ({}, seed {}, revision {rev})", m.study_file, m.seed);
        }
        s
    }
}

/// The first 10 hex digits of a revision, and its `-dirty` mark.
pub fn short_revision(rev: &str) -> String {
    let (sha, dirty) = match rev.strip_suffix("-dirty") {
        Some(s) => (s, "-dirty"),
        None => (rev, ""),
    };
    // Characters, not bytes: a manifest is input, and its revision need not be ASCII.
    format!("{}{dirty}", sha.chars().take(10).collect::<String>())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("spurlab-archive-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn bad_archives_are_errors_naming_the_file() {
        let dir = scratch("bad");
        let missing = Archive::open(&dir.join("nope"));
        assert!(matches!(missing, Err(DiffError::Missing { .. })));
        let bad = dir.join("bad.json");
        std::fs::write(&bad, "{\"a\": [1, 2,").unwrap();
        let e = Archive::open(&bad).unwrap_err();
        assert!(matches!(e, DiffError::Json { .. }));
        assert!(e.to_string().starts_with(&bad.display().to_string()), "{e}");
        std::fs::write(&bad, "{\"schema\": 99, \"cases\": {}}").unwrap();
        let e = Archive::open(&bad).unwrap_err();
        assert!(matches!(e, DiffError::Schema { found: 99, .. }), "{e}");
        assert!(e.to_string().contains("schema 99"), "{e}");
        std::fs::write(&bad, "[1, 2]").unwrap();
        assert!(matches!(
            Archive::open(&bad),
            Err(DiffError::Invalid { .. })
        ));
        // A folder whose manifest is broken names the manifest.
        std::fs::write(dir.join("results.json"), "{\"schema\": 1}").unwrap();
        std::fs::write(dir.join("manifest.json"), "{").unwrap();
        let e = Archive::open(&dir).unwrap_err();
        assert!(e.to_string().contains("manifest.json"), "{e}");
        std::fs::remove_file(dir.join("manifest.json")).unwrap();
        let a = Archive::open(&dir).unwrap();
        assert!(a.manifest.is_none() && a.figure_ids().is_empty());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn revisions_are_shortened_keeping_the_dirty_mark() {
        assert_eq!(
            short_revision("f1ac5cabd31b750b7b9656866dcdea83228db8d0-dirty"),
            "f1ac5cabd3-dirty"
        );
        assert_eq!(short_revision("abc"), "abc");
    }
}
