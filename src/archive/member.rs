//! An archive read back, for `spurlab report ARCHIVE` and `spurlab ste|sweep|frf --from
//! ARCHIVE`: its manifest, the resolved study it records, and `results.json` at the schema
//! this spurlab reads. An archive is input from someone else: each member is a regular file
//! of bounded size, found inside the archive ([`crate::report::inside`]), and every failure
//! is a usage error naming the file.

use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde::de::DeserializeOwned;

use crate::error::{Error, Result};
use crate::report::{ArchivedStudy, Manifest, RESULTS_SCHEMA, inside};
use crate::study::{MAX_ARCHIVE_MEMBER_BYTES, read_regular};

/// A usage error about `path`.
pub(super) fn usage(path: &Path, message: impl std::fmt::Display) -> Error {
    Error::Usage(format!("{}: {message}", path.display()))
}

/// An archive member: a regular file of bounded size.
pub(super) fn read(path: &Path) -> Result<Vec<u8>> {
    read_regular(path, MAX_ARCHIVE_MEMBER_BYTES)
        .map_err(|e| usage(path, format!("cannot read: {e}")))
}

/// An archive's manifest and the study it archived.
pub(super) struct Recorded {
    pub(super) manifest: Manifest,
    pub(super) archived: ArchivedStudy,
    /// The resolved study's file, inside the archive.
    pub(super) resolved: PathBuf,
}

/// Reads the manifest of `archive` and finds the resolved study it records.
pub(super) fn recorded(archive: &Path) -> Result<Recorded> {
    let manifest_file = archive.join("manifest.json");
    let manifest: Manifest =
        serde_json::from_slice(&read(&manifest_file)?).map_err(|e| usage(&manifest_file, e))?;
    let archived = manifest.study_archived.clone().ok_or_else(|| {
        usage(
            &manifest_file,
            "the archive holds no study (it predates archived studies)",
        )
    })?;
    let resolved = inside(
        archive,
        Path::new(&archived.resolved),
        &manifest_file,
        "study_archived.resolved",
    )?;
    Ok(Recorded {
        manifest,
        archived,
        resolved,
    })
}

/// `ARCHIVE/results.json` read as `T`, once its schema is known to be this spurlab's (so that
/// an archive of another schema is named as such, not as a field that does not parse).
pub(super) fn results<T: DeserializeOwned>(archive: &Path) -> Result<(PathBuf, T)> {
    #[derive(Deserialize)]
    struct Schema {
        schema: u32,
    }
    let file = archive.join("results.json");
    let bytes = read(&file)?;
    let Schema { schema } = serde_json::from_slice(&bytes).map_err(|e| usage(&file, e))?;
    if schema != RESULTS_SCHEMA {
        return Err(usage(
            &file,
            format!("results of schema {schema}, this spurlab reads schema {RESULTS_SCHEMA}"),
        ));
    }
    let stored = serde_json::from_slice(&bytes).map_err(|e| usage(&file, e))?;
    Ok((file, stored))
}
