//! The appendices of the report that sections hand their detail to, in their own module so
//! that the section files and the outline (`mod.rs`) both use it and neither uses the other.

/// The appendices that sections hand detail to (per-load figures, long tables) so that the
/// main text keeps one summary figure per result and the page budget: a section writes
/// `s.figure_in(Appendix::Responses, fig)` (or `table_in`, `text_in`) and refers to the block
/// by its number, `[[fig:ID]]`, which stays a link. The report places the blocks in reading
/// order at the end of the appendix of that title; an appendix nothing is handed to is left
/// out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Appendix {
    /// The frequency responses at every load, their bifurcations and the continuations.
    Responses,
    /// The optimizers over many seeds and the convergence of each.
    Optimizers,
    /// The tolerance bands of the designs beyond the paper's.
    Tolerances,
    /// The tooth stress and the mesh orders of the force at every load and case.
    Stress,
    /// The contact patterns across the face at every load.
    Face,
}

impl Appendix {
    /// The appendix's heading.
    pub(super) fn title(self) -> &'static str {
        match self {
            Appendix::Responses => "Frequency responses at every load",
            Appendix::Optimizers => "The optimizers in detail",
            Appendix::Tolerances => "Tolerance bands of the robust design",
            Appendix::Stress => "Tooth stress and mesh orders at every load",
            Appendix::Face => "Contact patterns across the face at every load",
        }
    }
}

impl From<Appendix> for String {
    fn from(a: Appendix) -> String {
        a.title().into()
    }
}
