//! The report document: the results of a run mapped onto sections of text, figures and tables,
//! in the order a reader with the paper (Barbieri et al., "Optimization methods for spur gear
//! dynamics") beside it wants them. [`OUTLINE`] lists the sections once, each a function from
//! the run to a [`Section`] in one file:
//!
//! * main text: the paper's claims checked (`claims.rs`), then one section per result of the
//!   paper: the gear pair, paper Table 2 (`geometry.rs`); the STE and mesh stiffness
//!   (`ste.rs`); the static optima A, B, C, paper Fig. 3 (`dynamics.rs`); case D at its loads,
//!   paper Fig. 4, and case E, paper Fig. 5 (`dynamics.rs`); the optimal relief, paper Table 4
//!   (`optimization.rs`); manufacturing errors, paper Fig. 7 (`tolerance.rs`);
//! * beyond the paper, marked as such: the STE on a second compliance model
//!   (`ste_models.rs`), the frequency responses and the other cases at their loads
//!   (`dynamics.rs`, `frf.rs`), the optimizers over many seeds (`benchmark.rs`), a design
//!   robust to manufacturing errors (`robust.rs`), the load across the face width with lead
//!   crowning against misalignment (`face.rs`);
//! * appendices ([`Appendix`]), which the sections above hand their detail to: the frequency
//!   responses at every load with their bifurcation tables, the optimizers' convergence and
//!   benchmark detail, the robust design's tolerance bands; then the study, its settings and
//!   provenance (`run.rs`) with the timings.
//!
//! Every sentence that states a result is computed from the data. A section, figure or table
//! whose data the study does not have (no case F, no paper values, other case names, a single
//! load) is left out or adapts; nothing here fails on a missing case. The paper's own case
//! letters (A–F) and figure numbers are used only where the study has cases of those names and
//! published values (`study.paper`); a study without them has no "beyond the paper" part.

mod appendix;
pub mod benchmark;
mod claims;
mod constrained;
mod doc;
mod dynamics;
mod face;
mod fourier;
mod frf;
mod geometry;
mod optimization;
mod plots;
mod robust;
mod run;
mod ste;
mod ste_models;
mod stress;
mod tolerance;

use crate::error::{Error, Result};
use crate::report::{Manifest, Part, ReportContext, Section};
use crate::results::{Results, RunData};
use crate::study::Study;

use appendix::Appendix;
use doc::Doc;

/// A section of the outline: its part and the function that writes it (`None`: the study has
/// nothing for it).
type Writer = fn(&Doc) -> Option<Section>;

/// One entry of the outline.
enum Entry {
    /// A section written from the run.
    Written(Part, Writer),
    /// An appendix that the sections hand detail to, placed here.
    Appendix(Appendix),
}

/// The report's sections in reading order (the claims, built last so that they can link to
/// every figure, are placed first).
const OUTLINE: [Entry; 19] = [
    Entry::Written(Part::Main, |d| Some(geometry::section(d))),
    Entry::Written(Part::Main, ste::section),
    Entry::Written(Part::Main, dynamics::section),
    Entry::Written(Part::Main, |d| dynamics::paper_load_section(d, "D")),
    Entry::Written(Part::Main, |d| dynamics::paper_load_section(d, "E")),
    Entry::Written(Part::Main, optimization::section),
    Entry::Written(Part::Main, tolerance::section),
    Entry::Written(Part::Beyond, |d| {
        let s = ste_models::part(d, Section::new("The STE on a second compliance model"));
        (!s.is_empty()).then_some(s)
    }),
    Entry::Written(Part::Beyond, dynamics::beyond_section),
    Entry::Written(Part::Beyond, optimization::benchmark_section),
    Entry::Written(Part::Beyond, tolerance::robust_section),
    Entry::Written(Part::Beyond, stress::section),
    Entry::Written(Part::Beyond, face::section),
    Entry::Appendix(Appendix::Responses),
    Entry::Appendix(Appendix::Optimizers),
    Entry::Appendix(Appendix::Tolerances),
    Entry::Appendix(Appendix::Stress),
    Entry::Appendix(Appendix::Face),
    Entry::Written(Part::Appendix, |d| {
        Some(claims::timings(d, run::section(d)))
    }),
];

/// The report of a run.
pub fn context(
    study: &Study,
    run: &RunData,
    results: &Results,
    manifest: &Manifest,
) -> Result<ReportContext> {
    let doc = Doc::new(study, run, results, manifest);
    let paper = study.paper.is_some();
    let on_paper = |part: Part| if paper { part } else { Part::Main };
    let mut sections: Vec<Section> = Vec::new();
    for entry in &OUTLINE {
        match entry {
            Entry::Appendix(a) => {
                sections.push(Section::new(a.title()).in_part(on_paper(Part::Appendix)));
            }
            Entry::Written(part, write) => {
                if let Some(s) = write(&doc) {
                    sections.push(s.in_part(on_paper(*part)));
                }
            }
        }
    }
    if let Some(claims) = claims::section(&doc) {
        sections.insert(0, claims);
    }
    if sections.iter().all(Section::is_empty) {
        return Err(Error::Usage("the run has nothing to report".into()));
    }
    Ok(ReportContext {
        title: study.title.clone(),
        subtitle: format!("spurlab study {}", study.name),
        summary: claims::summary(&doc),
        meta: manifest.meta_items(),
        sections,
    })
}
