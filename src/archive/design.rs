//! The design an archive holds for one case, for `spurlab ste|sweep|frf --from ARCHIVE`: the
//! archive's resolved study (`study/resolved.yaml`, read as `spurlab reproduce` reads it) and
//! the relief that `results.json` stores for an optimized case, its optimum's.
//!
//! Everything is read inside the archive ([`crate::report::inside`]): an archive is input from
//! someone else. The relief comes back from its Table 4 units (degrees, millimetres) as
//! `spurlab report` rebuilds it ([`crate::results::ReliefTable4::relief`]), so the STE of the
//! design is the archive's own to the rounding of that trip (a relative 1e-16 in a roll angle).

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;
use serde::de::IgnoredAny;

use super::member::{recorded, results, usage};
use crate::error::Result;
use crate::gear::Relief;
use crate::results::Modifications;
use crate::study::{Study, load_with_source, load_within};

/// What `results.json` must hold for a design: each case's relief, and whether an optimization
/// produced it.
#[derive(Deserialize)]
struct Stored {
    cases: BTreeMap<String, StoredCase>,
}

#[derive(Deserialize)]
struct StoredCase {
    modifications: Modifications,
    #[serde(default)]
    lead: Option<crate::results::LeadTable>,
    #[serde(default)]
    optimization: Option<IgnoredAny>,
}

/// A case's design from an archive: the study it ran in and the relief of both gears.
#[derive(Debug, Clone)]
pub struct ArchivedDesign {
    /// The archive's resolved study.
    pub study: Study,
    /// Pinion's and gear's relief, as results.json stores them.
    pub relief: [Relief; 2],
    /// Their lead modifications (none where results.json stores none).
    pub leads: [crate::gear::LeadModification; 2],
}

/// The design of the optimized case `case` in `archive`. With `study`, that study must be the
/// archive's (the same resolved study), so that the design is analysed on the gears it was
/// found for.
pub fn archived_design(archive: &Path, case: &str, study: Option<&Path>) -> Result<ArchivedDesign> {
    if !archive.is_dir() {
        return Err(usage(
            archive,
            "--from: no such archive (expected the folder `spurlab run` writes, with \
             manifest.json, results.json and study/)",
        ));
    }
    let resolved = recorded(archive)?.resolved;
    let (archived_study, source) = load_within(&resolved, Some(archive))?;
    if let Some(path) = study {
        let (_, given) = load_with_source(path)?;
        let value = |s: &crate::study::StudySource| serde_json::to_value(&s.resolved).ok();
        let (a, b) = (value(&given), value(&source));
        if a != b {
            let keys = |v: &Option<serde_json::Value>| {
                v.as_ref()
                    .and_then(|v| v.as_object().cloned())
                    .unwrap_or_default()
            };
            let (ka, kb) = (keys(&a), keys(&b));
            let differing: Vec<&str> = ka
                .keys()
                .chain(kb.keys())
                .filter(|k| ka.get(*k) != kb.get(*k))
                .map(String::as_str)
                .collect::<std::collections::BTreeSet<_>>()
                .into_iter()
                .collect();
            return Err(usage(
                path,
                format!(
                    "not the study of the archive {} (they differ in {}); leave the study \
                     out to use the archive's",
                    archive.display(),
                    differing.join(", ")
                ),
            ));
        }
    }
    let (results_file, stored): (_, Stored) = results(archive)?;
    let Some(result) = stored.cases.get(case) else {
        let names: Vec<&str> = stored.cases.keys().map(String::as_str).collect();
        return Err(usage(
            &results_file,
            format!(
                "--case: the archive has no case `{case}` (it has {})",
                names.join(", ")
            ),
        ));
    };
    if result.optimization.is_none() {
        return Err(usage(
            &results_file,
            format!(
                "--case {case}: not optimized in this archive, its modifications are the \
                 study's own; leave --from out"
            ),
        ));
    }
    Ok(ArchivedDesign {
        relief: result.modifications.reliefs(&archived_study.pair),
        study: archived_study,
        leads: crate::results::LeadTable::leads(result.lead.as_ref()),
    })
}
