//! Reports: figures, templates, result diffs, atomic output, progress and the run manifest.
//!
//! In: the results of a run, turned by the caller into a [`ReportContext`] (title, facts of the
//! run, sections of paragraphs, [`Figure`]s and [`Table`]s). Out: a report folder
//!
//! ```text
//! DIR/index.html        one self-contained file: CSS and every figure's SVG inline, no network
//! DIR/report.md         the same in Markdown, figures linked as figures/<id>.svg
//! DIR/figures/<id>.svg  each figure (plotters' SVG backend, sans-serif text, no fonts needed)
//! DIR/figures/<id>.style.json  how each figure is drawn, without its data ([`FigureStyle`])
//! DIR/data/<id>.csv     every plotted series of each figure
//! DIR/results.json      (written by the caller) the numbers that `diff` compares
//! DIR/manifest.json     [`Manifest`]: study hash, version, revision, compiler, seed, threads,
//!                       timings, where the archived study is
//! DIR/study/            (written by the caller) the study as given and as resolved
//! ```
//!
//! The principal pieces:
//! - [`Figure`] → [`Figure::to_svg`], [`Figure::to_csv`]: journal-style line, marker, band, bar,
//!   stem and equal-aspect geometry plots with units, legend, grid and log axes.
//! - [`render_report`] with [`Templates`] (a user folder over the built-in `templates/`):
//!   numbering, cross references (`[[fig:id]]`, `[[tab:id]]`) and the files of the report;
//!   [`write_report`] renders and writes the folder in one call.
//! - [`write_atomically`]: the report folder appears complete or not at all.
//! - [`diff_archives`]: two archives' `results.json`, number by number within a [`Tolerance`],
//!   summarized per case and stage by a [`Layout`]; [`write_page`]: the same as a page with
//!   the figures of both archives overlaid.
//! - [`Progress`]: a progress bar on a terminal, plain lines otherwise, stage wall times.
//!
//! The generic types know nothing of gears: the runner maps its results onto them.

mod context;
mod diff;
mod figure;
mod inside;
mod manifest;
mod output;
mod progress;
mod render;
mod style;
mod svg;

pub use context::{
    Block, BlockView, FigureView, MetaItem, Part, ReportContext, ReportView, Section, SectionView,
    Table, TableView, format_sig,
};
pub use diff::{
    Archive, Change, Comparison, CsvFigure, CsvKind, CsvSeries, Diff, DiffError, Difference,
    FigureComparison, GroupSummary, Headline, HeadlineRule, LargestChange, Layout, Matching,
    OLD_GREY, OTHER_STAGE, Overlay, Pattern, RESULTS_SCHEMA, Reduce, Rule, Side, StageStats,
    StageSummary, Step, StudyChange, Summary, Tolerance, WHOLE_STAGE, compare, compare_figures,
    diff_archives, diff_opened, diff_page, diff_values, overlay, parse_csv, results_file,
    short_revision, write_page,
};
pub use figure::{
    Aspect, Axis, Band, BandPoint, DEFAULT_SIZE, Dash, Figure, FigureError, LegendPosition, Marker,
    PALETTE, Rgb, Scale, Series, SeriesKind,
};
pub use inside::inside;
pub use manifest::{
    ArchivedStudy, FromScratch, MANIFEST_SCHEMA, Manifest, blake3_hex, canonical_hash,
    cargo_lock_blake3, git_revision, rustc_version,
};
pub use output::{OutputError, clean_stale, staging_dir, write_atomically};
pub use progress::{LOG_INTERVAL, Progress, ProgressMode, Stage, StageTiming};
pub use render::{
    OutputFile, OutputSpec, RenderError, RenderedReport, ReportError, Templates, build_view,
    render_report, write_report,
};
pub use style::{BandStyle, FigureStyle, Look, SeriesStyle};

#[cfg(test)]
mod tests;
