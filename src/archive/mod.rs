//! A study run into an archive, whole or distributed: `spurlab run`, `run --shard`, `merge` and
//! `reproduce`. It sits on top of the stages: [`crate::run`] computes, [`crate::document`] turns
//! the results into the report's content, [`crate::report`] renders it, and this module writes
//! it all down.
//!
//! [`run`] loads the study, sets up the run (threads, progress, FE cache, templates), lets
//! [`crate::run::run_cases`] compute every case, and writes, atomically, the archive
//! ([`write`]): `results.json` (every number, nothing that varies between identical runs),
//! `manifest.json` (study hash, version, revision, compiler, seed, threads, wall time per
//! stage), the study it ran (`study/`), `index.html`, `report.md`, `figures/*.svg` and
//! `data/*.csv`. [`reproduce`] runs an archive's study again and compares, and
//! [`archived_design`] reads back the design an archive holds for one optimized case.
//!
//! The same run can be split: `run_shard` computes one shard of the study's independent units
//! into a partial archive (`shard`), and `merge` assembles all shards into the archive that
//! `run` writes, byte for byte in `results.json`, through the same `write_archive`.

mod design;
mod member;
mod merge;
mod redocument;
mod reproduce;
mod shard;
mod whole;
pub mod write;

pub use design::{ArchivedDesign, archived_design};
pub use merge::{MergeOptions, merge};
pub use redocument::redocument;
pub use reproduce::{Reproduction, reproduce};
pub use shard::{
    MAX_SHARDS, ShardManifest, ShardOutcome, ShardSpec, UnitList, plan, run_shard, split,
};
pub use whole::{RunOptions, RunOutcome, run, run_study};
