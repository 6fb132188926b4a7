//! Running a study: the physics chain of a design ([`Engine`]: relief → loaded contact → dynamic
//! model → sweep, and the objectives on top), the study's cases stage by stage
//! ([`run_cases`]: modifications, objectives, STE, sweeps, frequency responses, Monte-Carlo),
//! the optimizer benchmark, and the checks of bad input that only a later stage would show
//! ([`check_contact`], [`check_meshes`]).
//!
//! In: a validated [`Study`](crate::study::Study) and its FE compliance. Out: the
//! [`RunData`](crate::results::RunData) of [`crate::results`]. Which units a run computes (all,
//! one shard's, none in a merge) is its [`Role`]; splitting and archiving are
//! [`crate::archive`]'s, the report's content [`crate::document`]'s.

mod benchmark;
mod cases;
mod constraints;
mod design;
mod engine;
mod preflight;
mod units;

pub use benchmark::{benchmark_only, run_case as run_benchmark};
pub use cases::run as run_cases;
pub use design::Design;
pub use engine::{Engine, profiles};
pub use preflight::{check_contact, check_meshes};
pub use units::{Payload, Role, Unit};
