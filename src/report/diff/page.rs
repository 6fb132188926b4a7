//! The diff as a page (`spurlab diff OLD NEW --report DIR`): what differs between the two
//! resolved studies (first, in the facts at the top and in the summary: the cause of all the
//! rest), the two manifests, the headline quantities, the changes by stage, the counters apart,
//! and every figure that both archives have redrawn with OLD over NEW, the most changed first.
//!
//! The page is a report like a run's ([`ReportContext`] through the built-in templates):
//! `DIR/index.html` self-contained, `DIR/report.md` with `figures/<id>.svg`, `data/<id>.csv`
//! holding both sides' data of each overlay, and `diff.json`, the summary of `--json`. It is
//! written atomically ([`write_report`]).

use super::archive::{Archive, short_revision};
use super::overlay::{Overlay, overlay, parse_csv};
use super::study::{LABELS, StudyChange};
use super::summary::{Diff, GroupSummary, StageSummary, cell, number, signed};
use crate::report::context::{ReportContext, Section, Table, format_sig};
use crate::report::manifest::Manifest;
use crate::report::render::{OutputFile, OutputSpec, ReportError, Templates, write_report};
use crate::report::{MetaItem, RenderedReport};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// The figures of the two archives, compared.
#[derive(Debug, Clone, Default)]
pub struct FigureComparison {
    /// Overlays of the figures both have, the largest change first.
    pub overlays: Vec<Overlay>,
    /// Figures only OLD has.
    pub only_old: Vec<String>,
    /// Figures only NEW has.
    pub only_new: Vec<String>,
    /// Figures that could not be read or drawn, with the reason.
    pub unreadable: Vec<(String, String)>,
}

/// Overlays every figure both archives hold data of, ordered by the size of the change.
pub fn compare_figures(old: &Archive, new: &Archive) -> FigureComparison {
    let (a, b) = (old.figure_ids(), new.figure_ids());
    let mut out = FigureComparison {
        only_old: a.iter().filter(|id| !b.contains(id)).cloned().collect(),
        only_new: b.iter().filter(|id| !a.contains(id)).cloned().collect(),
        ..FigureComparison::default()
    };
    let common: Vec<&String> = a.iter().filter(|id| b.contains(id)).collect();
    let made: Vec<(String, Result<Overlay, String>)> = common
        .par_iter()
        .map(|id| {
            let read = |arch: &Archive| -> Result<_, String> {
                let text = arch.figure_csv(id).map_err(|e| e.to_string())?;
                let style = arch.figure_style(id).map_err(|e| e.to_string())?;
                parse_csv(&text, style)
                    .map_err(|e| format!("{}: {e}", arch.folder().join("data").display()))
            };
            let title = new
                .figure_title(id)
                .or_else(|| old.figure_title(id))
                .unwrap_or_else(|| id.to_string());
            let ov = read(old).and_then(|o| {
                let ov = overlay(id, &title, &o, &read(new)?);
                ov.figure.validate().map_err(|e| e.to_string())?;
                Ok(ov)
            });
            (id.to_string(), ov)
        })
        .collect();
    for (id, ov) in made {
        match ov {
            Ok(ov) => out.overlays.push(ov),
            Err(e) => out.unreadable.push((id, e)),
        }
    }
    out.overlays.sort_by(|x, y| {
        y.change
            .total_cmp(&x.change)
            .then_with(|| x.figure.id.cmp(&y.figure.id))
    });
    out
}

/// A hash shortened for a table.
fn short_hash(h: &str) -> String {
    h[..h.len().min(16)].to_string()
}

/// The facts of both manifests side by side.
fn manifests_table(diff: &Diff) -> Table {
    type Field = fn(&Manifest) -> String;
    let fields: [(&str, Field); 10] = [
        ("Study file", |m| m.study_file.clone()),
        ("Study file BLAKE3", |m| short_hash(&m.study_file_blake3)),
        ("Resolved study BLAKE3", |m| {
            m.study_content_blake3
                .as_deref()
                .map_or("–".into(), short_hash)
        }),
        ("Seed", |m| m.seed.to_string()),
        ("spurlab", |m| m.spurlab_version.clone()),
        ("Revision", |m| {
            m.git_revision
                .as_deref()
                .map_or("unknown".into(), short_revision)
        }),
        ("rustc", |m| m.rustc.clone().unwrap_or_else(|| "–".into())),
        ("Cargo.lock BLAKE3", |m| {
            m.cargo_lock_blake3
                .as_deref()
                .map_or("–".into(), short_hash)
        }),
        ("Threads", |m| m.threads.to_string()),
        ("Wall time (s)", |m| format_sig(m.total_wall_s, 3)),
    ];
    let mut t = Table::new(
        "manifests",
        "The two archives: what produced them (manifest.json).",
        vec!["".into(), "OLD".into(), "NEW".into(), "Same".into()],
    )
    .row(vec![
        "Archive".into(),
        diff.old.path.display().to_string(),
        diff.new.path.display().to_string(),
        String::new(),
    ]);
    let (a, b) = (diff.old.manifest.as_ref(), diff.new.manifest.as_ref());
    for (name, get) in fields {
        let (x, y) = (a.map_or("–".into(), get), b.map_or("–".into(), get));
        let same = match name {
            "Threads" | "Wall time (s)" => String::new(),
            _ if x == "–" && y == "–" => String::new(),
            _ if x == y => "yes".into(),
            _ => "no".into(),
        };
        t = t.row(vec![name.into(), x, y, same]);
    }
    t.note("Threads and wall times may differ between runs of the same study; results may not.")
}

/// Wall time per stage, both sides.
fn timings_table(diff: &Diff) -> Option<Table> {
    let (a, b) = (diff.old.manifest.as_ref()?, diff.new.manifest.as_ref()?);
    let mut names: Vec<&str> = b.stages.iter().map(|s| s.name.as_str()).collect();
    for s in &a.stages {
        if !names.contains(&s.name.as_str()) {
            names.push(&s.name);
        }
    }
    let time = |m: &Manifest, n: &str| m.stages.iter().find(|s| s.name == n).map(|s| s.wall_s);
    let mut t = Table::new(
        "timings",
        "Wall time per stage.",
        vec![
            "Stage".into(),
            "OLD (s)".into(),
            "NEW (s)".into(),
            "NEW / OLD".into(),
        ],
    );
    for n in names {
        let (x, y) = (time(a, n), time(b, n));
        let ratio = match (x, y) {
            (Some(x), Some(y)) if x > 0.0 => format_sig(y / x, 3),
            _ => "–".into(),
        };
        let cell = |v: Option<f64>| v.map_or("–".into(), |v| format_sig(v, 3));
        t = t.row(vec![n.to_string(), cell(x), cell(y), ratio]);
    }
    let total = |m: &Manifest| format_sig(m.total_wall_s, 3);
    let ratio = if a.total_wall_s > 0.0 {
        format_sig(b.total_wall_s / a.total_wall_s, 3)
    } else {
        "–".into()
    };
    Some(t.row(vec!["total".into(), total(a), total(b), ratio]))
}

/// A table id from a group name.
fn slug(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect();
    s.trim_matches('-').to_string()
}

fn headline_tables(diff: &Diff) -> Vec<Table> {
    diff.summary
        .groups
        .iter()
        .filter(|g| !g.headlines.is_empty())
        .enumerate()
        .map(|(i, g)| {
            let mut t = Table::new(
                format!("headlines-{i}-{}", slug(&g.name)),
                format!("Headline quantities of {}.", g.name),
                vec!["Quantity".into(), "OLD".into(), "NEW".into(), "Δ %".into()],
            );
            for h in &g.headlines {
                t = t.row(vec![
                    h.label.clone(),
                    cell(h.old),
                    cell(h.new),
                    h.delta_text(),
                ]);
            }
            t.note("Δ % = 100 (NEW − OLD) / |OLD|; speed means over the speeds computed.")
        })
        .collect()
}

fn stage_tables(diff: &Diff) -> Vec<Table> {
    diff.summary
        .groups
        .iter()
        .filter(|g| !g.stages.is_empty())
        .enumerate()
        .map(|(i, g)| stage_table(diff, i, g))
        .collect()
}

/// The studies' differences key by key, or none when they were not compared or agree.
fn study_table(changes: &[StudyChange]) -> Option<Table> {
    if changes.is_empty() {
        return None;
    }
    let mut t = Table::new(
        "study-changes",
        "The keys of the resolved studies (study/resolved.yaml) that differ.",
        vec!["Key".into(), "OLD".into(), "NEW".into(), "Note".into()],
    );
    for c in changes {
        let side = |v: &Option<String>| v.clone().unwrap_or_else(|| "–".into());
        let note = c
            .swapped_with
            .as_ref()
            .map_or(String::new(), |o| format!("swapped with {o}"));
        t = t.row(vec![c.key.clone(), side(&c.old), side(&c.new), note]);
    }
    Some(t)
}

/// The studies' differences in a line: the physics in full, the labels by key.
fn study_brief(changes: &[StudyChange]) -> String {
    let (labels, physics): (Vec<&StudyChange>, Vec<&StudyChange>) = changes
        .iter()
        .partition(|c| LABELS.contains(&c.key.as_str()));
    let mut parts: Vec<String> = physics.iter().map(|c| c.text()).collect();
    if !labels.is_empty() {
        let keys: Vec<&str> = labels.iter().map(|c| c.key.as_str()).collect();
        parts.push(format!("labels: {}", keys.join(", ")));
    }
    if parts.is_empty() {
        "none".into()
    } else {
        parts.join("; ")
    }
}

/// The counters of every group that has some, one row a group, apart from the physics.
fn counter_table(diff: &Diff) -> Option<Table> {
    let mut t = Table::new(
        "counters",
        "Counters and bookkeeping per case: solver iterations, integrator statistics, \
         evaluations, failures, seeds, and the indices by which list entries point at each \
         other.",
        vec![
            "Case".into(),
            "Numbers".into(),
            "Beyond".into(),
            "Other".into(),
            "First change".into(),
        ],
    );
    let mut any = false;
    for g in diff
        .summary
        .groups
        .iter()
        .filter(|g| !g.counters.is_empty())
    {
        any = true;
        let sum = |f: fn(&StageSummary) -> usize| g.counters.iter().map(f).sum::<usize>();
        let first = g.counters.iter().find_map(|s| s.first_other.clone());
        t = t.row(vec![
            g.name.clone(),
            sum(|s| s.numbers).to_string(),
            sum(|s| s.beyond).to_string(),
            sum(|s| s.other).to_string(),
            first.unwrap_or_else(|| "–".into()),
        ]);
    }
    any.then(|| {
        t.note(
            "They measure how hard the solvers worked, not the gears: they differ whenever \
             the physics does, and never count as a largest change. diff.json lists them \
             per stage.",
        )
    })
}

fn stage_table(diff: &Diff, i: usize, g: &GroupSummary) -> Table {
    let mut t = Table::new(
        format!("stages-{i}-{}", slug(&g.name)),
        format!(
            "Stages of {}: {} numbers compared, {} beyond tolerance ({}), {} other differences.",
            g.name, g.numbers, g.beyond, diff.summary.tolerance, g.other
        ),
        vec![
            "Stage".into(),
            "Numbers".into(),
            "Beyond".into(),
            "Other".into(),
            "Largest change (%)".into(),
            "At".into(),
        ],
    );
    for s in &g.stages {
        let (pct, at) = match (&s.largest, &s.first_other) {
            (Some(l), _) => (
                signed(100.0 * l.relative),
                format!("{} ({} → {})", l.path, number(l.old), number(l.new)),
            ),
            (None, Some(o)) => ("–".into(), o.clone()),
            (None, None) => ("–".into(), String::new()),
        };
        t = t.row(vec![
            s.name.clone(),
            s.numbers.to_string(),
            s.beyond.to_string(),
            s.other.to_string(),
            pct,
            at,
        ]);
    }
    t
}

fn caption(diff: &Diff, o: &Overlay) -> String {
    let mut c = format!(
        "OLD ({}) dashed in a lighter shade of each series' colour, markers as crosses, over \
         NEW ({}) as the report drew it. ",
        diff.old.path.display(),
        diff.new.path.display()
    );
    if !o.styled {
        c += "Neither archive holds this figure's style record (written before there were \
               any): the axes are fitted to the data and the series take the palette in order. ";
    }
    if o.change == 0.0 {
        c += "The two agree: every plotted number is the same.";
    } else {
        c += &format!(
            "Largest change: {} % of the axis span",
            format_sig(100.0 * o.change, 3)
        );
        match o.changed_series.as_deref() {
            Some("(unnamed)") => c += ", in an unnamed series.",
            Some(s) if !s.is_empty() => c += &format!(", in {s}."),
            _ => c += ".",
        }
    }
    if !o.only_old.is_empty() {
        c += &format!(" Only in OLD: {}.", o.only_old.join(", "));
    }
    if !o.only_new.is_empty() {
        c += &format!(" Only in NEW: {}.", o.only_new.join(", "));
    }
    c
}

/// The page of a diff, and the files beside it (both sides' data of each overlay,
/// `diff.json`).
pub fn diff_page(diff: &Diff) -> (ReportContext, Vec<OutputFile>) {
    let figures = compare_figures(&diff.old, &diff.new);
    let s = &diff.summary;
    let mut summary = vec![
        format!("{}.", capitalize(&s.study_text())),
        format!("{}.", capitalize(&s.totals())),
    ];
    let differing: Vec<&str> = s
        .groups
        .iter()
        .filter(|g| g.differs())
        .map(|g| g.name.as_str())
        .collect();
    if !differing.is_empty() {
        summary.push(format!("What differs: {}.", differing.join(", ")));
    }
    let biggest = s
        .groups
        .iter()
        .flat_map(|g| g.headlines.iter().map(move |h| (g, h)))
        .filter_map(|(g, h)| h.delta_percent.map(|d| (g, h, d)))
        .filter(|(_, _, d)| *d != 0.0)
        .max_by(|x, y| x.2.abs().total_cmp(&y.2.abs()));
    if let Some((g, h, d)) = biggest {
        summary.push(format!(
            "The largest change of a headline quantity: {} of {}, {} % ({} → {}).",
            h.label,
            g.name,
            signed(d),
            cell(h.old),
            cell(h.new)
        ));
    }
    let changed = figures.overlays.iter().filter(|o| o.change > 0.0).count();
    let n = figures.overlays.len();
    summary.push(match figures.overlays.first() {
        Some(o) if o.change > 0.0 => format!(
            "{changed} of the {n} figures both archives have differ; the largest change is in \
             [[fig:{}]], {} % of its axis span.",
            o.figure.id,
            format_sig(100.0 * o.change, 3)
        ),
        _ if n > 0 => format!("All {n} figures both archives have agree."),
        _ => "The archives have no figures in common.".into(),
    });

    let mut studies = Section::new("Studies").text(
        "The two resolved studies (each archive's study/resolved.yaml: extends merged, \
         every default filled in), key by key. Every number below follows from these.",
    );
    match &s.study {
        Some(changes) => match study_table(changes) {
            Some(t) => studies = studies.table(t),
            None => studies = studies.text("They are the same."),
        },
        None => studies = studies.text(format!("{}.", capitalize(&s.study_text()))),
    }
    let mut archives = Section::new("Archives").table(manifests_table(diff));
    if let Some(t) = timings_table(diff) {
        archives = archives.table(t);
    }
    let mut headlines = Section::new("Headline quantities").text(
        "The quantities a reader looks at first, per case: objectives, mean mesh stiffness k₀ \
         and STE peak-to-peak per load, the DTE RMS averaged over the speeds, the optimum and \
         the relief it found, the Monte-Carlo percentiles.",
    );
    for t in headline_tables(diff) {
        headlines = headlines.table(t);
    }
    let mut stages = Section::new("Changes by stage").text(
        "Per case and stage: the numbers compared, those beyond tolerance, the other \
         differences (values, lengths or keys), and the largest change with where it is. The \
         largest change is relative to the magnitude of the quantity: the largest |value| on \
         either side at the same path up to list indices (a whole curve, a list of harmonics), \
         so that a value crossing zero does not read as a change of 200 %.",
    );
    for t in stage_tables(diff) {
        stages = stages.table(t);
    }
    let mut counters = Section::new("Counters").text(
        "Numbers that count solver effort or point at list entries, kept apart from the \
         physics above.",
    );
    match counter_table(diff) {
        Some(t) => counters = counters.table(t),
        None => counters = counters.text("None were compared."),
    }
    let mut figs = Section::new("Figures").text(format!(
        "Every figure that both archives have, redrawn from both data/<id>.csv files, the \
         largest change first, on the axes of the report's figure (from its style record, \
         figures/<id>.style.json). NEW is drawn as in its report, OLD over it dashed in a \
         lighter shade of the same colour; the legend names NEW's series. The change of a \
         figure is the largest distance between matched points as a share of the axis span \
         as drawn (in decades on a log axis); markers, such as bifurcations, are matched by \
         nearest speed. {changed} of {n} differ."
    ));
    let list = |v: &[String]| {
        if v.is_empty() {
            "none".to_string()
        } else {
            v.join(", ")
        }
    };
    figs = figs.text(format!(
        "Figures only OLD has: {}. Figures only NEW has: {}.",
        list(&figures.only_old),
        list(&figures.only_new)
    ));
    for (id, why) in &figures.unreadable {
        figs = figs.text(format!("Figure {id} could not be compared: {why}"));
    }
    let mut files = vec![OutputFile {
        path: "diff.json".into(),
        contents: s.to_json().into_bytes(),
    }];
    for o in &figures.overlays {
        figs = figs.figure(o.figure.clone().caption(caption(diff, o)));
        files.push(OutputFile {
            path: PathBuf::from(format!("data/{}.csv", o.figure.id)),
            contents: o.csv.clone().into_bytes(),
        });
    }
    let ctx = ReportContext {
        title: "What changed between two spurlab archives".into(),
        subtitle: format!(
            "OLD {} · NEW {}",
            diff.old.path.display(),
            diff.new.path.display()
        ),
        summary,
        meta: vec![
            MetaItem::new("OLD", &s.old.label),
            MetaItem::new("NEW", &s.new.label),
            MetaItem::new(
                "Studies differ in",
                s.study
                    .as_deref()
                    .map_or("(not compared)".into(), study_brief),
            ),
            MetaItem::new("Tolerance", s.tolerance.to_string()),
            MetaItem::new("Numbers compared", s.numbers_compared.to_string()),
            MetaItem::new("Beyond tolerance", s.beyond.to_string()),
            MetaItem::new("Other differences", s.other.to_string()),
            MetaItem::new("Figures compared", n.to_string()),
        ],
        sections: vec![studies, archives, headlines, stages, counters, figs],
    };
    (ctx, files)
}

fn capitalize(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().collect::<String>() + c.as_str())
        .unwrap_or_default()
}

/// Writes the page of `diff` into `dir`, atomically.
pub fn write_page(diff: &Diff, dir: &Path) -> Result<RenderedReport, ReportError> {
    let (ctx, files) = diff_page(diff);
    write_report(
        dir,
        &ctx,
        &Templates::builtin(),
        &OutputSpec::defaults(),
        &files,
    )
}
