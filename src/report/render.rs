//! Rendering a [`ReportContext`] into report files through minijinja templates.
//!
//! [`render_report`] places the detail each section hands to an appendix, numbers figures and
//! tables, resolves cross references, draws every figure to SVG and CSV and renders each
//! requested template with the [`ReportView`]. The result is a
//! [`RenderedReport`]: relative paths and contents. [`write_report`] renders and writes a whole
//! report folder atomically in one call.
//!
//! Templates are looked up by name first in a folder the caller gives (so a user can edit the
//! built-in templates or add new ones) and then among the built-in copies compiled into the
//! binary from `templates/`. Names ending in `.html.j2` (or `.html`, `.xml`) are HTML-escaped
//! automatically; inline SVG goes through `|safe`.

use super::context::{
    Block, BlockView, FigureView, Part, REF_END, REF_MID, REF_START, ReportContext, ReportView,
    Section, SectionView, Table, TableView,
};
use super::figure::FigureError;
use super::output::{OutputError, write_atomically};
use minijinja::{Environment, Value};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The built-in templates, by name.
const BUILTIN: [(&str, &str); 2] = [
    (
        "report.html.j2",
        include_str!("../../templates/report.html.j2"),
    ),
    ("report.md.j2", include_str!("../../templates/report.md.j2")),
];

/// Why a report could not be rendered.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// A figure failed validation or drawing.
    #[error(transparent)]
    Figure(#[from] FigureError),
    /// Two figures or two tables share an id.
    #[error("duplicate {what} id {id:?}")]
    DuplicateId {
        /// "figure" or "table".
        what: &'static str,
        /// The id.
        id: String,
    },
    /// A table id is not file-name safe.
    #[error("table id {id:?} must be non-empty and use only a-z, 0-9, '-' and '_'")]
    BadTableId {
        /// The id.
        id: String,
    },
    /// A table row does not match the header.
    #[error("table {table:?}: row {row} has {len} cells, the header {expected}")]
    TableShape {
        /// Table id.
        table: String,
        /// Row index.
        row: usize,
        /// Cells in the row.
        len: usize,
        /// Header length.
        expected: usize,
    },
    /// A `[[fig:ID]]` or `[[tab:ID]]` names nothing.
    #[error("unresolved cross reference [[{reference}]] in {place}")]
    UnknownReference {
        /// The reference text, e.g. `fig:dte`.
        reference: String,
        /// Where it occurred ("section 2 paragraph 1", "caption of figure dte").
        place: String,
    },
    /// The template folder given does not exist.
    #[error("template folder {path} does not exist")]
    TemplateDir {
        /// The folder.
        path: PathBuf,
    },
    /// A template was not found in the folder nor among the built-ins.
    #[error(
        "template {name:?} not found (folder: {folder}; built-in: report.html.j2, report.md.j2)"
    )]
    TemplateNotFound {
        /// The template name.
        name: String,
        /// The folder searched, or "none".
        folder: String,
    },
    /// A template failed to parse or render.
    #[error("template {name:?}: {message}")]
    Template {
        /// The template name.
        name: String,
        /// minijinja's message with line information.
        message: String,
    },
}

/// A set of templates: an optional user folder over the built-ins.
pub struct Templates {
    env: Environment<'static>,
    folder: Option<PathBuf>,
}

impl Templates {
    /// Only the built-in templates.
    pub fn builtin() -> Self {
        Self::make(None)
    }

    /// Templates from `folder`, falling back to the built-ins for names it lacks.
    pub fn with_folder(folder: impl Into<PathBuf>) -> Result<Self, RenderError> {
        let folder = folder.into();
        if !folder.is_dir() {
            return Err(RenderError::TemplateDir { path: folder });
        }
        Ok(Self::make(Some(folder)))
    }

    fn make(folder: Option<PathBuf>) -> Self {
        let mut env = Environment::new();
        let user = folder.clone().map(minijinja::path_loader);
        env.set_loader(move |name| {
            if let Some(load) = &user
                && let Some(source) = load(name)?
            {
                return Ok(Some(source));
            }
            Ok(BUILTIN
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, text)| minijinja::TemplateSource::new(text.to_string())))
        });
        env.set_syntax(
            minijinja::syntax::SyntaxConfig::builder()
                .trim_blocks(true)
                .lstrip_blocks(true)
                .keep_trailing_newline(true)
                .build()
                .expect("the default delimiters are valid"),
        );
        env.add_filter("md_text", md_text);
        env.add_filter("refs_html", refs_html);
        env.add_filter("refs_md", refs_md);
        env.add_filter("md_cell", md_cell);
        Templates { env, folder }
    }

    /// Renders template `name` with `view`.
    pub fn render(&self, name: &str, view: &ReportView) -> Result<String, RenderError> {
        let template = self.env.get_template(name).map_err(|e| {
            if e.kind() == minijinja::ErrorKind::TemplateNotFound {
                RenderError::TemplateNotFound {
                    name: name.to_string(),
                    folder: self
                        .folder
                        .as_ref()
                        .map_or_else(|| "none".to_string(), |f| f.display().to_string()),
                }
            } else {
                template_error(name, &e)
            }
        })?;
        template
            .render(Value::from(minijinja::value::Serde(view)))
            .map_err(|e| template_error(name, &e))
    }
}

fn template_error(name: &str, e: &minijinja::Error) -> RenderError {
    let mut message = e.to_string();
    let mut source = std::error::Error::source(e);
    while let Some(s) = source {
        message.push_str(&format!(": {s}"));
        source = s.source();
    }
    RenderError::Template {
        name: name.to_string(),
        message,
    }
}

/// HTML-escapes view text as minijinja does and turns its resolved cross references into
/// links: `<a href="#fig-dte">Fig. 3</a>`.
fn refs_html(value: String) -> Value {
    let mut out = String::with_capacity(value.len());
    for c in value.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#x27;"),
            '/' => out.push_str("&#x2f;"),
            REF_START => out.push_str("<a class=\"ref\" href=\"#"),
            REF_MID => out.push_str("\">"),
            REF_END => out.push_str("</a>"),
            c => out.push(c),
        }
    }
    Value::from_safe_string(out)
}

/// Turns the resolved cross references of (already escaped) Markdown text into links:
/// `[Fig. 3](#fig-dte)`.
fn refs_md(value: String) -> String {
    let mut out = String::with_capacity(value.len());
    let mut anchor = String::new();
    let mut in_anchor = false;
    for c in value.chars() {
        match c {
            REF_START => {
                in_anchor = true;
                anchor.clear();
                out.push('[');
            }
            REF_MID => in_anchor = false,
            REF_END => out.push_str(&format!("](#{anchor})")),
            // md_text escaped the anchor's underscores; an anchor is an id, unescaped.
            '\\' if in_anchor => {}
            c if in_anchor => anchor.push(c),
            c => out.push(c),
        }
    }
    out
}

/// Escapes plain text for Markdown: characters that would start emphasis, code, links or
/// HTML are backslash-escaped, so text reads the same in Markdown as in HTML.
fn md_text(value: String) -> String {
    let mut out = String::with_capacity(value.len());
    for c in value.chars() {
        if matches!(c, '\\' | '`' | '*' | '_' | '[' | ']' | '<' | '>') {
            out.push('\\');
        }
        out.push(c);
    }
    out
}

/// Escapes text for a Markdown table cell: as [`md_text`], and `|` and line breaks, which
/// would end the cell.
fn md_cell(value: String) -> String {
    md_text(value)
        .replace('|', "\\|")
        .replace(['\n', '\r'], " ")
}

/// One output: render `template` into `output` (relative to the report folder).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputSpec {
    /// Template name.
    pub template: String,
    /// Output path relative to the report folder.
    pub output: PathBuf,
}

impl OutputSpec {
    /// `report.html.j2` → `index.html` and `report.md.j2` → `report.md`.
    pub fn defaults() -> Vec<OutputSpec> {
        vec![
            OutputSpec {
                template: "report.html.j2".into(),
                output: "index.html".into(),
            },
            OutputSpec {
                template: "report.md.j2".into(),
                output: "report.md".into(),
            },
        ]
    }
}

/// One file of a rendered report.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputFile {
    /// Path relative to the report folder.
    pub path: PathBuf,
    /// Contents.
    pub contents: Vec<u8>,
}

/// The files of a rendered report: `figures/<id>.svg`, `figures/<id>.style.json`,
/// `data/<id>.csv` and one per template.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RenderedReport {
    /// Files in a fixed order: figures, data, then template outputs.
    pub files: Vec<OutputFile>,
}

impl RenderedReport {
    /// Writes every file under `dir`, creating subfolders.
    pub fn write_into(&self, dir: &Path) -> Result<(), OutputError> {
        write_files(dir, &self.files)
    }

    /// The contents of the file at relative `path`, if rendered.
    pub fn file(&self, path: impl AsRef<Path>) -> Option<&[u8]> {
        self.files
            .iter()
            .find(|f| f.path == path.as_ref())
            .map(|f| f.contents.as_slice())
    }
}

/// Writes `files` under `dir`, creating subfolders.
fn write_files(dir: &Path, files: &[OutputFile]) -> Result<(), OutputError> {
    for f in files {
        let path = dir.join(&f.path);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent)
                .map_err(|e| OutputError::new("create folder", parent, e))?;
        }
        std::fs::write(&path, &f.contents).map_err(|e| OutputError::new("write", &path, e))?;
    }
    Ok(())
}

/// Why a report folder could not be produced.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// Rendering failed; nothing was written.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// Writing or moving the folder failed; the previous report is intact.
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// Renders `ctx` and writes the report folder `dir` atomically (see [`write_atomically`]): the
/// rendered files plus `extra` (`results.json`, `manifest.json` …, paths relative to `dir`).
/// Rendering happens before anything touches the disk; an existing `dir` is replaced only by
/// a complete report.
pub fn write_report(
    dir: &Path,
    ctx: &ReportContext,
    templates: &Templates,
    outputs: &[OutputSpec],
    extra: &[OutputFile],
) -> Result<RenderedReport, ReportError> {
    let report = render_report(ctx, templates, outputs)?;
    write_atomically(dir, |staging| -> Result<(), ReportError> {
        write_files(staging, &report.files)?;
        write_files(staging, extra)?;
        Ok(())
    })?;
    Ok(report)
}

fn id_is_safe(id: &str) -> bool {
    !id.is_empty()
        && id
            .bytes()
            .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-' || b == b'_')
}

/// Replaces `[[fig:ID]]` and `[[tab:ID]]` with "Fig. N" and "Table N".
fn resolve_refs(
    text: &str,
    figs: &HashMap<String, usize>,
    tabs: &HashMap<String, usize>,
    place: &dyn Fn() -> String,
) -> Result<String, RenderError> {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(start) = rest.find("[[") {
        out.push_str(&rest[..start]);
        let after = &rest[start + 2..];
        let Some(end) = after.find("]]") else {
            out.push_str(&rest[start..]);
            return Ok(out);
        };
        let reference = &after[..end];
        let resolved = match reference.split_once(':') {
            Some(("fig", id)) => figs
                .get(id)
                .map(|n| format!("{REF_START}fig-{id}{REF_MID}Fig. {n}{REF_END}")),
            Some(("tab", id)) => tabs
                .get(id)
                .map(|n| format!("{REF_START}tab-{id}{REF_MID}Table {n}{REF_END}")),
            _ => None,
        };
        match resolved {
            Some(r) => out.push_str(&r),
            None => {
                return Err(RenderError::UnknownReference {
                    reference: reference.to_string(),
                    place: place(),
                });
            }
        }
        rest = &after[end + 2..];
    }
    out.push_str(rest);
    Ok(out)
}

/// Whether a table cell reads as a number (for right alignment): digits with an optional
/// sign, decimal point, exponent, thousands separators or a trailing %, or a dash for "none".
fn is_numeric_cell(cell: &str) -> bool {
    let t = cell
        .trim()
        .trim_end_matches('%')
        .trim()
        .replace(['\u{202f}', ','], "");
    let t = t.replace('−', "-");
    t == "–" || t == "-" || (!t.is_empty() && t.parse::<f64>().is_ok())
}

fn table_view(
    t: &Table,
    number: usize,
    caption: String,
    note: String,
    rows: Vec<Vec<String>>,
) -> Result<TableView, RenderError> {
    if !id_is_safe(&t.id) {
        return Err(RenderError::BadTableId { id: t.id.clone() });
    }
    for (i, row) in t.rows.iter().enumerate() {
        if row.len() != t.header.len() {
            return Err(RenderError::TableShape {
                table: t.id.clone(),
                row: i,
                len: row.len(),
                expected: t.header.len(),
            });
        }
    }
    let numeric = (0..t.header.len())
        .map(|c| {
            let mut cells = t
                .rows
                .iter()
                .map(|r| r[c].as_str())
                .filter(|s| !s.trim().is_empty());
            let mut any = false;
            let all = cells.all(|s| {
                any = true;
                is_numeric_cell(s)
            });
            any && all
        })
        .collect();
    Ok(TableView {
        number,
        id: t.id.clone(),
        anchor: format!("tab-{}", t.id),
        short: first_sentence(&plain(&caption)),
        caption,
        header: t.header.clone(),
        rows,
        numeric,
        note,
    })
}

/// View text with each resolved reference reduced to its label ("Fig. 3").
fn plain(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut in_anchor = false;
    for c in text.chars() {
        match c {
            REF_START => in_anchor = true,
            REF_MID => in_anchor = false,
            REF_END => {}
            c if !in_anchor => out.push(c),
            _ => {}
        }
    }
    out
}

/// Text up to its first full stop that ends a sentence (followed by a space and a capital,
/// not after an abbreviation such as "Fig." or "eq."), or all of it; without the stop.
fn first_sentence(text: &str) -> String {
    let end = text
        .match_indices(". ")
        .map(|(i, _)| i)
        .find(|&i| {
            let word = text[..i].rsplit([' ', '(']).next().unwrap_or("");
            let next = text[i + 2..].chars().next();
            !matches!(word, "Fig" | "Figs" | "eq" | "eqs" | "No" | "e.g" | "i.e")
                && next.is_some_and(char::is_uppercase)
        })
        .unwrap_or(text.len());
    text[..end].trim_end_matches('.').to_string()
}

/// The sections with each one's [`Section::detail`] placed at the end of the section titled as
/// its appendix (a new appendix after the last section if none is), in reading order; sections
/// left without content are dropped, so an appendix that nothing was handed to does not print.
fn place_detail(sections: &[Section]) -> Vec<Section> {
    let mut placed: Vec<Section> = sections
        .iter()
        .map(|s| Section {
            detail: Vec::new(),
            ..s.clone()
        })
        .collect();
    for (appendix, block) in sections.iter().flat_map(|s| &s.detail) {
        let at = match placed.iter().position(|s| s.title == *appendix) {
            Some(at) => at,
            None => {
                placed.push(Section::new(appendix.clone()).in_part(Part::Appendix));
                placed.len() - 1
            }
        };
        placed[at].blocks.push(block.clone());
    }
    placed.retain(|s| !s.blocks.is_empty());
    placed
}

/// Numbers, draws and resolves `ctx` into the view templates see, plus the figure files.
pub fn build_view(ctx: &ReportContext) -> Result<(ReportView, Vec<OutputFile>), RenderError> {
    let placed = place_detail(&ctx.sections);
    // First pass: numbers, so references may point forward.
    let mut figs = HashMap::new();
    let mut tabs = HashMap::new();
    for block in placed.iter().flat_map(|s| &s.blocks) {
        match block {
            Block::Figure(f) => {
                let n = figs.len() + 1;
                if figs.insert(f.id.clone(), n).is_some() {
                    return Err(RenderError::DuplicateId {
                        what: "figure",
                        id: f.id.clone(),
                    });
                }
            }
            Block::Table(t) => {
                let n = tabs.len() + 1;
                if tabs.insert(t.id.clone(), n).is_some() {
                    return Err(RenderError::DuplicateId {
                        what: "table",
                        id: t.id.clone(),
                    });
                }
            }
            Block::Paragraph(_) => {}
        }
    }
    let mut files = Vec::new();
    let mut data = Vec::new();
    let mut all_figures = Vec::new();
    let mut all_tables = Vec::new();
    let mut sections = Vec::new();
    let (mut numbered, mut appendix) = (0usize, 0usize);
    for (si, s) in placed.iter().enumerate() {
        let mut blocks = Vec::new();
        let mut paragraph = 0;
        for block in &s.blocks {
            match block {
                Block::Paragraph(text) => {
                    paragraph += 1;
                    let place = || format!("section {} paragraph {paragraph}", si + 1);
                    blocks.push(BlockView::Paragraph {
                        text: resolve_refs(text, &figs, &tabs, &place)?,
                    });
                }
                Block::Figure(f) => {
                    let svg = f.to_svg()?;
                    let csv = f.to_csv()?;
                    let place = || format!("caption of figure {}", f.id);
                    let view = FigureView {
                        number: figs[&f.id],
                        id: f.id.clone(),
                        anchor: format!("fig-{}", f.id),
                        title: f.title.clone(),
                        caption: resolve_refs(&f.caption, &figs, &tabs, &place)?,
                        svg_path: format!("figures/{}.svg", f.id),
                        csv_path: format!("data/{}.csv", f.id),
                        svg,
                    };
                    files.push(OutputFile {
                        path: PathBuf::from(&view.svg_path),
                        contents: view.svg.clone().into_bytes(),
                    });
                    files.push(OutputFile {
                        path: PathBuf::from(format!("figures/{}.style.json", f.id)),
                        contents: f.style().to_json(),
                    });
                    data.push(OutputFile {
                        path: PathBuf::from(&view.csv_path),
                        contents: csv.into_bytes(),
                    });
                    all_figures.push(view.clone());
                    blocks.push(BlockView::Figure(view));
                }
                Block::Table(t) => {
                    let place = || format!("table {}", t.id);
                    let caption = resolve_refs(&t.caption, &figs, &tabs, &place)?;
                    let note = resolve_refs(&t.note, &figs, &tabs, &place)?;
                    let rows = t
                        .rows
                        .iter()
                        .map(|r| {
                            r.iter()
                                .map(|c| resolve_refs(c, &figs, &tabs, &place))
                                .collect::<Result<Vec<_>, _>>()
                        })
                        .collect::<Result<Vec<_>, _>>()?;
                    let view = table_view(t, tabs[&t.id], caption, note, rows)?;
                    all_tables.push(view.clone());
                    blocks.push(BlockView::Table(view));
                }
            }
        }
        let number = match s.part {
            Part::Appendix => {
                appendix += 1;
                char::from(b'A' + ((appendix - 1) % 26) as u8).to_string()
            }
            _ => {
                numbered += 1;
                numbered.to_string()
            }
        };
        let opens = placed[..si].iter().all(|p| p.part != s.part);
        sections.push(SectionView {
            anchor: format!("sec-{number}"),
            number,
            part: s.part,
            part_heading: if opens { s.part.heading() } else { "" }.to_string(),
            title: s.title.clone(),
            blocks,
        });
    }
    let place = || "the summary".to_string();
    let summary = ctx
        .summary
        .iter()
        .map(|p| resolve_refs(p, &figs, &tabs, &place))
        .collect::<Result<_, _>>()?;
    files.extend(data);
    let view = ReportView {
        title: ctx.title.clone(),
        subtitle: ctx.subtitle.clone(),
        summary,
        meta: ctx.meta.clone(),
        sections,
        figures: all_figures,
        tables: all_tables,
        generator: format!("spurlab {}", env!("CARGO_PKG_VERSION")),
    };
    Ok((view, files))
}

/// Renders `ctx` with `templates` into the files of `outputs` plus every figure's SVG and CSV.
pub fn render_report(
    ctx: &ReportContext,
    templates: &Templates,
    outputs: &[OutputSpec],
) -> Result<RenderedReport, RenderError> {
    let (view, mut files) = build_view(ctx)?;
    for spec in outputs {
        let text = templates.render(&spec.template, &view)?;
        files.push(OutputFile {
            path: spec.output.clone(),
            contents: text.into_bytes(),
        });
    }
    Ok(RenderedReport { files })
}
