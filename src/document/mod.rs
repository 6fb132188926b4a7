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
//!   robust to manufacturing errors (`robust.rs`);
//! * appendices: the bifurcation tables, the convergence of each optimizer, the study, its
//!   settings and provenance (`run.rs`) with the timings.
//!
//! Every sentence that states a result is computed from the data. A section, figure or table
//! whose data the study does not have (no case F, no paper values, other case names, a single
//! load) is left out or adapts; nothing here fails on a missing case. The paper's own case
//! letters (A–F) and figure numbers are used only where the study has cases of those names and
//! published values (`study.paper`); a study without them has no "beyond the paper" part.

pub mod benchmark;
mod claims;
mod doc;
mod dynamics;
mod fourier;
mod frf;
mod geometry;
mod optimization;
mod plots;
mod robust;
mod run;
mod ste;
mod ste_models;
mod tolerance;

use crate::error::{Error, Result};
use crate::report::{Block, Manifest, Part, ReportContext, Section, Table};
use crate::results::{Results, RunData};
use crate::study::Study;

use doc::Doc;

/// A section of the outline: its part and the function that writes it (`None`: the study has
/// nothing for it).
type Writer = fn(&Doc) -> Option<Section>;

/// One entry of the outline.
enum Entry {
    /// A section written from the run.
    Written(Part, Writer),
    /// The tables that [`moves`] takes out of the sections before it, under this title.
    Moved(Part, &'static str),
}

/// The report's sections in reading order (the claims, built last so that they can link to
/// every figure, are placed first).
const OUTLINE: [Entry; 14] = [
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
    Entry::Moved(Part::Appendix, "Bifurcations of the frequency responses"),
    Entry::Written(Part::Appendix, optimization::convergence_section),
    Entry::Written(Part::Appendix, |d| {
        Some(claims::timings(d, run::section(d)))
    }),
];

/// Tables that go from their section to an appendix: the bifurcation lists of the frequency
/// responses, which the text refers to (`frf.rs` writes them beside their figures).
fn moves(t: &Table) -> bool {
    t.id.starts_with("bifurcations-")
}

/// The report of a run.
pub fn context(
    study: &Study,
    run: &RunData,
    results: &Results,
    manifest: &Manifest,
) -> Result<ReportContext> {
    let doc = Doc::new(study, run, results, manifest);
    let paper = study.paper.is_some();
    let mut sections: Vec<Section> = Vec::new();
    let mut moved: Vec<Table> = Vec::new();
    for entry in &OUTLINE {
        let on_paper = |part: Part| if paper { part } else { Part::Main };
        match entry {
            Entry::Moved(part, title) => {
                if !moved.is_empty() {
                    let mut s = Section::new(*title).in_part(on_paper(*part));
                    for t in moved.drain(..) {
                        s = s.table(t);
                    }
                    sections.push(s);
                }
            }
            Entry::Written(part, write) => {
                let Some(mut s) = write(&doc) else { continue };
                let mut kept = Vec::new();
                for b in s.blocks {
                    match b {
                        Block::Table(t) if moves(&t) => moved.push(t),
                        b => kept.push(b),
                    }
                }
                s.blocks = kept;
                sections.push(s.in_part(on_paper(*part)));
            }
        }
    }
    if let Some(claims) = claims::section(&doc) {
        sections.insert(0, claims);
    }
    if sections.is_empty() {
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
