//! Overlays: a figure that both archives have, redrawn from both `data/<id>.csv` files on one
//! plot, NEW as its report drew it and OLD over it, dashed in a lighter shade of the same
//! colour.
//!
//! The CSV (see [`crate::report::Figure::to_csv`]) holds every plotted number with its series
//! name and kind, and the axis titles. How the report drew it is in the figure's style record
//! (`figures/<id>.style.json`, [`FigureStyle`]): axis scales, fixed ranges and marks, and each
//! series' colour, dash, marker and point count. With it (NEW's, else OLD's) the overlay keeps
//! the original's axes, a fixed range widened to cover both records', and each series' look.
//! Archives written before style records have none: NEW's series then take the palette in
//! order (an unnamed series, such as the markers of the computed positions under a fitted
//! curve, takes the colour of the series before it), the axes are fitted to both sides' data,
//! and a figure whose axes share a unit is drawn at equal aspect (geometry).
//!
//! Series are matched by name, kind and occurrence. With a style record the CSV's rows are
//! split into series by its point counts. Without one, consecutive series with the same name
//! and kind are told apart by the CSV's `part`; archives written before it did hold them as
//! one run of rows, which is split where x jumps back to (or past) where it started, where the
//! next curve of a family begins (e.g. several drawn profiles).
//!
//! The size of a change is the largest distance between matched points as a share of the axis
//! span as drawn (the fixed range where there is one, else both sides' data; in decades on a
//! log axis): max over points of max(|Δx| / span x, |Δy| / span y). Markers (bifurcations,
//! samples) are matched point by point with the other side's nearest in x (speed), both ways,
//! so that a bifurcation found on one side only does not shift the pairing of the rest. Other
//! series of different lengths are compared on OLD's abscissae by linear interpolation of NEW
//! when both are monotonic in x, and count as changed through and through (1) otherwise, as do
//! series that only one side has.

use crate::report::figure::{Aspect, Axis, Band, Dash, Figure, Marker, PALETTE, Rgb, Series};
use crate::report::figure::{LegendPosition, Scale, SeriesKind};
use crate::report::style::{FigureStyle, Look};

/// What a CSV row belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CsvKind {
    /// A plotted series.
    Series(SeriesKind),
    /// A shaded band (low and high).
    Band,
}

/// One series or band read back from a CSV.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvSeries {
    /// Legend name (may be empty).
    pub name: String,
    /// Its kind.
    pub kind: CsvKind,
    /// (x, y, unused) for series, (x, low, high) for bands.
    pub points: Vec<[f64; 3]>,
    /// How the report drew it, from the figure's style record (a band's fill in `color`).
    pub look: Option<Look>,
}

/// A figure read back from its CSV.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvFigure {
    /// Title of the x axis, with its unit.
    pub x_title: String,
    /// Title of the y axis, with its unit.
    pub y_title: String,
    /// Series and bands in file order.
    pub series: Vec<CsvSeries>,
    /// The figure's style record, when the archive has one that fits the data.
    pub style: Option<FigureStyle>,
}

/// Splits one CSV record (RFC 4180: quoted fields, doubled quotes).
fn fields(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut field = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (true, '"') if chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            (true, '"') => quoted = false,
            (false, '"') if field.is_empty() => quoted = true,
            (false, ',') => out.push(std::mem::take(&mut field)),
            _ => field.push(c),
        }
    }
    out.push(field);
    out
}

/// Record boundaries: newlines outside quotes.
fn records(text: &str) -> impl Iterator<Item = &str> {
    let mut start = 0;
    let mut quoted = false;
    let bytes = text.as_bytes();
    let mut ends = Vec::new();
    for (i, &b) in bytes.iter().enumerate() {
        match b {
            b'"' => quoted = !quoted,
            b'\n' if !quoted => {
                ends.push((start, i));
                start = i + 1;
            }
            _ => {}
        }
    }
    if start < bytes.len() {
        ends.push((start, bytes.len()));
    }
    ends.into_iter()
        .map(move |(a, b)| text[a..b].trim_end_matches('\r'))
}

fn kind_of(name: &str) -> Option<CsvKind> {
    Some(match name {
        "band" => CsvKind::Band,
        "line" => CsvKind::Series(SeriesKind::Line),
        "markers" => CsvKind::Series(SeriesKind::Markers),
        "line_markers" => CsvKind::Series(SeriesKind::LineMarkers),
        "bars" => CsvKind::Series(SeriesKind::Bars),
        "stems" => CsvKind::Series(SeriesKind::Stems),
        "segments" => CsvKind::Series(SeriesKind::Segments),
        "cells" => CsvKind::Series(SeriesKind::Cells),
        _ => return None,
    })
}

/// Whether a new row starts the next curve of a run: x back at or beyond where the run began,
/// against the direction it has been going.
fn restarts(points: &[[f64; 3]], x: f64) -> bool {
    let (Some(first), Some(last)) = (points.first(), points.last()) else {
        return false;
    };
    let dir = last[0] - first[0];
    (dir > 0.0 && x <= first[0]) || (dir < 0.0 && x >= first[0])
}

/// One CSV row: the series it belongs to and its point.
struct Row {
    name: String,
    kind: CsvKind,
    part: usize,
    point: [f64; 3],
}

/// The axis titles and the rows of a figure's CSV.
fn read_rows(text: &str) -> Result<(String, String, Vec<Row>), String> {
    let mut lines = records(text);
    let header = fields(lines.next().ok_or("empty file")?);
    if header.len() != 7 || header[..3] != ["series", "kind", "part"] {
        return Err(format!(
            "header {:?} is not `series,kind,part,<x>,<y>,<y> low,<y> high`",
            header.join(",")
        ));
    }
    let mut rows = Vec::new();
    for (row, line) in lines.enumerate() {
        let f = fields(line);
        let at = || format!("row {}", row + 2);
        if f.len() != 7 {
            return Err(format!("{}: {} fields, expected 7", at(), f.len()));
        }
        let kind = kind_of(&f[1]).ok_or_else(|| format!("{}: unknown kind {:?}", at(), f[1]))?;
        let num = |s: &str| {
            s.parse::<f64>()
                .map_err(|_| format!("{}: {s:?} is not a number", at()))
        };
        let part: usize = f[2]
            .parse()
            .map_err(|_| format!("{}: part {:?} is not a count", at(), f[2]))?;
        let point = match kind {
            CsvKind::Band => [num(&f[3])?, num(&f[5])?, num(&f[6])?],
            CsvKind::Series(_) => [num(&f[3])?, num(&f[4])?, 0.0],
        };
        rows.push(Row {
            name: f[0].clone(),
            kind,
            part,
            point,
        });
    }
    Ok((header[3].clone(), header[4].clone(), rows))
}

/// The series of `rows` as the style record counts them: each series' (then each band's) rows
/// in turn, series without points having none. `None` when the rows do not fit the record.
fn styled(rows: &[Row], style: &FigureStyle) -> Option<Vec<CsvSeries>> {
    let series = style.series.iter().map(|s| {
        let kind = CsvKind::Series(s.kind);
        (s.name.as_str(), kind, s.points, s.look)
    });
    let bands = style.bands.iter().map(|b| {
        let look = Look {
            color: b.color,
            dash: Dash::Solid,
            marker: Marker::Circle,
            width: 1,
        };
        (b.name.as_str(), CsvKind::Band, b.points, look)
    });
    let mut out = Vec::new();
    let mut at = 0;
    for (name, kind, n, look) in series.chain(bands).filter(|p| p.2 > 0) {
        let run = rows.get(at..at + n)?;
        if run.iter().any(|r| r.name != name || r.kind != kind) {
            return None;
        }
        out.push(CsvSeries {
            name: name.to_string(),
            kind,
            points: run.iter().map(|r| r.point).collect(),
            look: Some(look),
        });
        at += n;
    }
    (at == rows.len()).then_some(out)
}

/// The series of `rows` without a style record: consecutive rows of one name and kind, split
/// by `part` and where x starts over.
fn grouped(rows: &[Row]) -> Vec<CsvSeries> {
    let mut series: Vec<CsvSeries> = Vec::new();
    let mut last_part = 0usize;
    for r in rows {
        let continues = series.last().is_some_and(|s| {
            s.name == r.name
                && s.kind == r.kind
                && match r.kind {
                    CsvKind::Series(SeriesKind::Segments | SeriesKind::Cells) => {
                        r.part >= last_part
                    }
                    _ => r.part == last_part && !restarts(&s.points, r.point[0]),
                }
        });
        match series.last_mut() {
            Some(s) if continues => s.points.push(r.point),
            _ => series.push(CsvSeries {
                name: r.name.clone(),
                kind: r.kind,
                points: vec![r.point],
                look: None,
            }),
        }
        last_part = r.part;
    }
    series
}

/// Reads a figure's CSV as [`crate::report::Figure::to_csv`] writes it, with the figure's
/// style record when the archive has one. The record, when the rows fit it, tells the series
/// apart and gives each its look; otherwise (an archive written before style records) the
/// series are told apart by name, kind, part and where x starts over, and have no look.
pub fn parse_csv(text: &str, style: Option<FigureStyle>) -> Result<CsvFigure, String> {
    let (x_title, y_title, rows) = read_rows(text)?;
    let (series, style) = match style.as_ref().and_then(|st| styled(&rows, st)) {
        Some(series) => (series, style),
        None => (grouped(&rows), None),
    };
    Ok(CsvFigure {
        x_title,
        y_title,
        series,
        style,
    })
}

/// An overlay and how much it changed.
#[derive(Debug, Clone, PartialEq)]
pub struct Overlay {
    /// The figure, ready to draw.
    pub figure: Figure,
    /// The largest change as a share of the axis span (0 when identical).
    pub change: f64,
    /// The series where it is largest.
    pub changed_series: Option<String>,
    /// Series that only OLD has.
    pub only_old: Vec<String>,
    /// Series that only NEW has.
    pub only_new: Vec<String>,
    /// Whether a style record gave the axes and looks (else fitted axes and the palette).
    pub styled: bool,
    /// The data of both sides, for `data/<id>.csv`.
    pub csv: String,
}

/// The colour of OLD's legend sample, and of OLD's series that NEW lacks when there is no
/// style record.
pub const OLD_GREY: Rgb = Rgb(120, 120, 120);

/// NEW's colours: the report's palette, then four of Paul Tol's muted scheme (wine, teal,
/// olive, indigo) so that up to eleven series keep a colour of their own; none is grey.
const COLOURS: [Rgb; 11] = [
    PALETTE[0],
    PALETTE[1],
    PALETTE[2],
    PALETTE[3],
    PALETTE[4],
    PALETTE[5],
    PALETTE[6],
    Rgb(136, 34, 85),
    Rgb(68, 170, 153),
    Rgb(153, 153, 51),
    Rgb(51, 34, 136),
];

/// The key series are matched by.
fn keys(f: &CsvFigure) -> Vec<(String, CsvKind, usize)> {
    let mut seen: Vec<(String, CsvKind, usize)> = Vec::new();
    f.series
        .iter()
        .map(|s| {
            let n = seen
                .iter()
                .filter(|(name, kind, _)| *name == s.name && *kind == s.kind)
                .count();
            seen.push((s.name.clone(), s.kind, n));
            (s.name.clone(), s.kind, n)
        })
        .collect()
}

/// The smallest and largest y (band edges included) of both sides.
fn y_range(old: &CsvFigure, new: &CsvFigure) -> (f64, f64) {
    old.series
        .iter()
        .chain(&new.series)
        .flat_map(|s| {
            let band = s.kind == CsvKind::Band;
            s.points
                .iter()
                .flat_map(move |p| if band { vec![p[1], p[2]] } else { vec![p[1]] })
        })
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v), h.max(v))
        })
}

/// Span of a set of values, never zero.
fn span(values: impl Iterator<Item = f64>) -> f64 {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
        (l.min(v), h.max(v))
    });
    let s = hi - lo;
    if s.is_finite() && s > 0.0 {
        s
    } else {
        lo.abs().max(hi.abs()).max(1e-300)
    }
}

fn monotonic(p: &[[f64; 3]]) -> bool {
    p.windows(2).all(|w| w[1][0] >= w[0][0]) || p.windows(2).all(|w| w[1][0] <= w[0][0])
}

/// Linear interpolation of column `c` of `p` (monotonic in x) at `x`; none outside.
fn interpolate(p: &[[f64; 3]], x: f64, c: usize) -> Option<f64> {
    let inc = p.first()?[0] <= p.last()?[0];
    let i = p.partition_point(|q| if inc { q[0] < x } else { q[0] > x });
    if i < p.len() && p[i][0] == x {
        return Some(p[i][c]);
    }
    if i == 0 || i == p.len() {
        return None;
    }
    let (a, b) = (p[i - 1], p[i]);
    let t = (x - a[0]) / (b[0] - a[0]);
    Some(a[c] + t * (b[c] - a[c]))
}

/// The largest distance from a point of `a` to the point of `b` nearest in x (the nearer in
/// y of two as near), as a share of the spans; 1 when `b` has none.
fn nearest_in_x(a: &[[f64; 3]], b: &[[f64; 3]], sx: f64, sy: f64) -> f64 {
    a.iter()
        .map(|p| {
            b.iter()
                .map(|q| ((q[0] - p[0]).abs() / sx, (q[1] - p[1]).abs() / sy))
                .min_by(|u, v| u.0.total_cmp(&v.0).then(u.1.total_cmp(&v.1)))
                .map_or(1.0, |(dx, dy)| dx.max(dy))
        })
        .fold(0.0, f64::max)
}

/// The change between two matched series, as a share of the spans.
fn series_change(old: &CsvSeries, new: &CsvSeries, sx: f64, sy: f64) -> f64 {
    // Markers are points of their own (bifurcations, samples): each is matched with the
    // other side's nearest in speed, both ways, whatever their number and order.
    if old.kind == CsvKind::Series(SeriesKind::Markers) {
        return nearest_in_x(&old.points, &new.points, sx, sy).max(nearest_in_x(
            &new.points,
            &old.points,
            sx,
            sy,
        ));
    }
    let cols: &[usize] = if old.kind == CsvKind::Band {
        &[1, 2]
    } else {
        &[1]
    };
    if old.points.len() == new.points.len() {
        return old
            .points
            .iter()
            .zip(&new.points)
            .map(|(a, b)| {
                let dy = cols
                    .iter()
                    .map(|&c| (b[c] - a[c]).abs())
                    .fold(0.0, f64::max);
                ((b[0] - a[0]).abs() / sx).max(dy / sy)
            })
            .fold(0.0, f64::max);
    }
    let curve = !matches!(
        old.kind,
        CsvKind::Series(SeriesKind::Segments | SeriesKind::Cells)
    );
    if curve && monotonic(&old.points) && monotonic(&new.points) {
        let mut worst: f64 = 0.0;
        let mut any = false;
        for a in &old.points {
            for &c in cols {
                if let Some(v) = interpolate(&new.points, a[0], c) {
                    any = true;
                    worst = worst.max((v - a[c]).abs() / sy);
                }
            }
        }
        if any {
            return worst;
        }
    }
    1.0
}

/// A series of the overlay from CSV points.
fn series(s: &CsvSeries, kind: SeriesKind, name: String) -> Series {
    let pts: Vec<(f64, f64)> = s.points.iter().map(|p| (p[0], p[1])).collect();
    match kind {
        SeriesKind::Line => Series::line(name, pts),
        SeriesKind::Markers => Series::markers(name, pts),
        SeriesKind::LineMarkers => Series::line_markers(name, pts),
        SeriesKind::Bars => Series::bars(name, pts),
        SeriesKind::Stems => Series::stems(name, pts),
        SeriesKind::Segments => {
            let segs: Vec<[(f64, f64); 2]> = pts.chunks_exact(2).map(|w| [w[0], w[1]]).collect();
            Series::segments(name, &segs)
        }
        SeriesKind::Cells => {
            let cells: Vec<[(f64, f64); 2]> = pts.chunks_exact(2).map(|w| [w[0], w[1]]).collect();
            Series::cells(name, &cells)
        }
    }
}

/// The unit in an axis title `label (unit)`, if any.
fn unit(title: &str) -> Option<&str> {
    let open = title.rfind(" (")?;
    title[open + 2..].strip_suffix(')')
}

/// Appends one CSV record, quoting fields that need it.
fn push_row(out: &mut String, fields: &[&str]) {
    for (i, f) in fields.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        if f.contains([',', '"', '\n', '\r']) {
            out.push('"');
            out.push_str(&f.replace('"', "\"\""));
            out.push('"');
        } else {
            out.push_str(f);
        }
    }
    out.push('\n');
}

fn kind_name(kind: CsvKind) -> &'static str {
    match kind {
        CsvKind::Band => "band",
        CsvKind::Series(SeriesKind::Line) => "line",
        CsvKind::Series(SeriesKind::Markers) => "markers",
        CsvKind::Series(SeriesKind::LineMarkers) => "line_markers",
        CsvKind::Series(SeriesKind::Bars) => "bars",
        CsvKind::Series(SeriesKind::Stems) => "stems",
        CsvKind::Series(SeriesKind::Segments) => "segments",
        CsvKind::Series(SeriesKind::Cells) => "cells",
    }
}

/// Both sides' data: `side,series,kind,<x>,<y>,<y> low,<y> high`.
fn both_csv(old: &CsvFigure, new: &CsvFigure) -> String {
    let mut out = String::new();
    let y = &new.y_title;
    push_row(
        &mut out,
        &[
            "side",
            "series",
            "kind",
            &new.x_title,
            y,
            &format!("{y} low"),
            &format!("{y} high"),
        ],
    );
    for (side, f) in [("old", old), ("new", new)] {
        for s in &f.series {
            for p in &s.points {
                let (x, a, b) = (p[0].to_string(), p[1].to_string(), p[2].to_string());
                let cells: [&str; 3] = if s.kind == CsvKind::Band {
                    [&x, "", &a]
                } else {
                    [&x, &a, ""]
                };
                let high = if s.kind == CsvKind::Band {
                    b.as_str()
                } else {
                    ""
                };
                push_row(
                    &mut out,
                    &[
                        side,
                        &s.name,
                        kind_name(s.kind),
                        cells[0],
                        cells[1],
                        cells[2],
                        high,
                    ],
                );
            }
        }
    }
    out
}

/// The axis of a style record, its fixed range widened to OLD's where both are fixed.
fn both_ranges(axis: &Axis, other: Option<&Axis>) -> Axis {
    let mut axis = axis.clone();
    if let (Some((a, b)), Some((c, d))) = (axis.range, other.and_then(|o| o.range)) {
        axis.range = Some((a.min(c), b.max(d)));
    }
    axis
}

/// The figure's points on the scales the change is measured on: log10 on an axis drawn log
/// (when every value is positive), as they are otherwise.
fn on_scales(f: &CsvFigure, log_x: bool, log_y: bool) -> CsvFigure {
    let t = |log: bool, v: f64| if log { v.log10() } else { v };
    let mut f = f.clone();
    for s in &mut f.series {
        for p in &mut s.points {
            *p = [
                t(log_x, p[0]),
                t(log_y, p[1]),
                t(log_y && s.kind == CsvKind::Band, p[2]),
            ];
        }
    }
    f
}

/// Whether an axis is drawn log and every value of both sides on it (`column` 0 for x, 1 for
/// y, band edges included) is positive, so that the change can be measured in decades.
fn measured_log(axis: &Axis, old: &CsvFigure, new: &CsvFigure, column: usize) -> bool {
    axis.scale == Scale::Log
        && old.series.iter().chain(&new.series).all(|s| {
            let cols = if column == 1 && s.kind == CsvKind::Band {
                &[1, 2][..]
            } else {
                &[column][..]
            };
            s.points.iter().all(|p| cols.iter().all(|&c| p[c] > 0.0))
        })
}

/// The span of an axis as drawn on its measuring scale: its fixed range, else `fitted`.
fn drawn_span(axis: &Axis, log: bool, fitted: f64) -> f64 {
    match axis.range {
        Some((lo, hi)) if log => hi.log10() - lo.log10(),
        Some((lo, hi)) => hi - lo,
        None => fitted,
    }
}

/// The overlay of figure `id` from the two sides' data. With a style record (NEW's, else
/// OLD's), the axes are the report's (scale, fixed range widened to both records', marks) and
/// each series keeps its colour, dash and marker; without one (archives written before style
/// records), the axes are fitted and the series take the palette in order.
pub fn overlay(id: &str, title: &str, old: &CsvFigure, new: &CsvFigure) -> Overlay {
    let style = new.style.as_ref().or(old.style.as_ref());
    let other = new.style.as_ref().and(old.style.as_ref());
    let mut fig = match style {
        Some(st) => Figure::new(
            id,
            title,
            both_ranges(&st.x, other.map(|o| &o.x)),
            both_ranges(&st.y, other.map(|o| &o.y)),
        )
        .aspect(st.aspect),
        None => fitted_figure(id, title, old, new),
    };
    let (log_x, log_y) = (
        measured_log(&fig.x, old, new, 0),
        measured_log(&fig.y, old, new, 1),
    );
    let (old_m, new_m) = (on_scales(old, log_x, log_y), on_scales(new, log_x, log_y));
    let all = || {
        old_m
            .series
            .iter()
            .chain(&new_m.series)
            .flat_map(|s| &s.points)
    };
    let sx = drawn_span(&fig.x, log_x, span(all().map(|p| p[0])));
    let sy = {
        let (lo, hi) = y_range(&old_m, &new_m);
        drawn_span(&fig.y, log_y, span([lo, hi].into_iter()))
    };
    let (old_keys, new_keys) = (keys(old), keys(new));
    let mut change: f64 = 0.0;
    let mut changed_series = None;
    let mut note_change = |c: f64, name: &str| {
        if c > change {
            change = c;
            changed_series = Some(name.to_string());
        }
    };
    let mut palette = COLOURS.iter().cycle();
    let mut colour = COLOURS[0];
    let mut markers = [Marker::Circle, Marker::Square, Marker::Triangle]
        .iter()
        .cycle();
    let mut only_new = Vec::new();
    let mut old_series: Vec<Series> = Vec::new();
    let mut old_used = vec![false; old.series.len()];
    for (k, (s, key)) in new.series.iter().zip(&new_keys).enumerate() {
        // Without a style record: a band shades the spread of the series before it (a
        // median's 5–95 %); an unnamed series belongs to the one before it (markers of a
        // fitted curve).
        if s.kind != CsvKind::Band && (!s.name.is_empty() || fig.series.is_empty()) {
            colour = *palette.next().expect("cycle");
        }
        let twin = old_keys.iter().position(|k| k == key);
        let look = s.look.or_else(|| twin.and_then(|i| old.series[i].look));
        let drawn = look.map_or(colour, |l| l.color);
        let name = match twin {
            None if !s.name.is_empty() => format!("{} (only in NEW)", s.name),
            _ => s.name.clone(),
        };
        if twin.is_none() {
            only_new.push(label(s));
            note_change(1.0, &label(s));
        }
        let old_twin = twin.map(|i| {
            old_used[i] = true;
            let c = series_change(&old_m.series[i], &new_m.series[k], sx, sy);
            note_change(c, &label(s));
            &old.series[i]
        });
        match s.kind {
            CsvKind::Band => {
                let pts = s.points.iter().map(|p| (p[0], p[1], p[2]));
                fig = fig.with_band(Band::new(name, pts).color(drawn));
                if let Some(o) = old_twin {
                    // OLD's band as its two edges, so that it does not hide NEW's fill.
                    old_series.extend(band_edges(o, String::new(), drawn, Dash::Dashed));
                }
            }
            CsvKind::Series(kind) => {
                let n = series(s, kind, name).color(drawn);
                let n = match look {
                    Some(l) => n.dash(l.dash).marker(l.marker).width(l.width),
                    None if matches!(kind, SeriesKind::Segments | SeriesKind::Cells) => n.width(1),
                    None if kind.draws_markers() => n.marker(*markers.next().expect("cycle")),
                    None => n.width(if kind == SeriesKind::Bars { 2 } else { 3 }),
                };
                let o = old_twin.map(|o| old_style(series(o, kind, String::new()), drawn, look));
                if matches!(kind, SeriesKind::Segments | SeriesKind::Cells) {
                    // Geometry and colour maps: OLD underneath, so that what is unchanged
                    // shows NEW's colour.
                    fig.series.extend(o);
                    fig.series.push(n);
                } else {
                    fig.series.push(n);
                    fig.series.extend(o);
                }
            }
        }
    }
    fig.series.extend(old_series);
    let mut only_old = Vec::new();
    for (i, s) in old.series.iter().enumerate().filter(|(i, _)| !old_used[*i]) {
        note_change(1.0, &label(s));
        let name = format!("{} (only in OLD)", label(s));
        only_old.push(label(s));
        let drawn = s.look.map_or(OLD_GREY, |l| l.color);
        match s.kind {
            CsvKind::Band => {
                fig.series
                    .extend(band_edges(&old.series[i], name, drawn, Dash::Dotted))
            }
            CsvKind::Series(kind) => fig
                .series
                .push(old_style(series(s, kind, name), drawn, s.look).dash(Dash::Dotted)),
        }
    }
    let at = old.series.iter().find_map(|s| s.points.first());
    old_in_legend(&mut fig, at.map(|p| (p[0], p[1])));
    fig.legend = LegendPosition::Auto;
    Overlay {
        figure: fig,
        change,
        changed_series,
        only_old,
        only_new,
        styled: style.is_some(),
        csv: both_csv(old, new),
    }
}

/// A series' name for the text: its legend name, or "(unnamed)".
fn label(s: &CsvSeries) -> String {
    if s.name.is_empty() {
        "(unnamed)".to_string()
    } else {
        s.name.clone()
    }
}

/// The figure of an overlay without a style record: axes fitted to both sides' data.
fn fitted_figure(id: &str, title: &str, old: &CsvFigure, new: &CsvFigure) -> Figure {
    // x padded: the original's fixed range is not known, and a padded axis keeps the last
    // tick label inside the figure.
    let mut fig = Figure::new(
        id,
        title,
        Axis::new(&new.x_title, "").pad(true),
        Axis::new(&new.y_title, ""),
    );
    // A figure whose axes share a unit is geometry: equal aspect.
    if unit(&new.x_title).is_some() && unit(&new.x_title) == unit(&new.y_title) {
        fig = fig.aspect(Aspect::Equal);
    }
    // Data that are never negative and reach down to about zero (an RMS, a share, a relief)
    // start at zero rather than at a padded negative tick.
    let (lo, hi) = y_range(old, new);
    if lo >= 0.0 && lo <= 0.05 * hi {
        fig.y = fig.y.from_zero();
    }
    fig
}

/// A band of OLD drawn as its two edges in OLD's look of `color` (the first edge named).
fn band_edges(band: &CsvSeries, name: String, color: Rgb, dash: Dash) -> [Series; 2] {
    let edge = |c: usize| band.points.iter().map(|p| (p[0], p[c])).collect();
    [Series::line(name, edge(1)), Series::line("", edge(2))]
        .map(|s| s.color(color.lighter()).dash(dash).width(1))
}

/// The stroke OLD takes over NEW's `dash`: one that differs from it (bars: hollow over
/// filled, hatched over hollow).
fn old_dash(dash: Dash) -> Dash {
    match dash {
        Dash::Solid | Dash::Dotted => Dash::Dashed,
        Dash::Dashed => Dash::Dotted,
    }
}

/// OLD's look: NEW's colour, lighter, in a dash other than NEW's, markers as crosses.
fn old_style(s: Series, color: Rgb, look: Option<Look>) -> Series {
    let kind = s.kind;
    let dash = old_dash(look.map_or(Dash::Solid, |l| l.dash));
    let s = s.color(color.lighter());
    match kind {
        SeriesKind::Segments | SeriesKind::Cells => s.width(1),
        SeriesKind::Bars => s.dash(dash),
        _ => {
            let s = s.dash(dash).width(look.map_or(2, |l| l.width));
            if kind.draws_markers() {
                s.marker(Marker::Cross)
            } else {
                s
            }
        }
    }
}

/// One legend entry for all of OLD, after NEW's: a grey dashed sample of no length at `at`,
/// a point of OLD's, where it draws nothing and widens no fitted range.
fn old_in_legend(fig: &mut Figure, at: Option<(f64, f64)>) {
    if let Some(p) = at {
        fig.series.push(
            Series::line("OLD", vec![p, p])
                .color(OLD_GREY)
                .dash(Dash::Dashed)
                .width(2),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figure(shift: f64) -> Figure {
        Figure::new(
            "ste",
            "STE",
            Axis::new("Rotation", "deg"),
            Axis::new("STE", "µm"),
        )
        .with_series(Series::line(
            "case \"A\", nominal",
            (0..5)
                .map(|i| (f64::from(i), f64::from(i) + shift))
                .collect(),
        ))
        .with_series(Series::markers("", vec![(0.0, 1.0), (2.0, 3.0)]))
        .with_series(Series::line("", vec![(0.0, 0.0), (4.0, 0.0)]))
        .with_series(Series::line("", vec![(0.0, 1.0), (4.0, 1.0)]))
        .with_band(Band::new("5–95 %", [(0.0, 0.0, 1.0), (4.0, 0.5, 2.0)]))
    }

    #[test]
    fn csv_reads_back_what_figures_write_splitting_families_of_curves() {
        let f = parse_csv(&figure(0.0).to_csv().unwrap(), None).unwrap();
        assert_eq!(f.x_title, "Rotation (deg)");
        assert_eq!(f.y_title, "STE (µm)");
        let names: Vec<(&str, usize)> = f
            .series
            .iter()
            .map(|s| (s.name.as_str(), s.points.len()))
            .collect();
        // The two unnamed lines follow each other in the file: split where x starts over.
        assert_eq!(
            names,
            [
                ("case \"A\", nominal", 5),
                ("", 2),
                ("", 2),
                ("", 2),
                ("5–95 %", 2)
            ]
        );
        assert_eq!(f.series[4].points[1], [4.0, 0.5, 2.0]);
        assert!(parse_csv("a,b\n1,2\n", None).is_err());
        assert!(parse_csv("series,kind,part,x,y,y low,y high\nA,curve,0,1,2,,\n", None).is_err());
    }

    #[test]
    fn overlays_hold_both_sides_and_measure_the_change() {
        let old = parse_csv(&figure(0.0).to_csv().unwrap(), None).unwrap();
        let new = parse_csv(&figure(0.5).to_csv().unwrap(), None).unwrap();
        let o = overlay("ste", "STE", &old, &new);
        // y spans -0 … 4.5: the line moved by 0.5.
        assert!((o.change - 0.5 / 4.5).abs() < 1e-12, "{}", o.change);
        assert_eq!(o.changed_series.as_deref(), Some("case \"A\", nominal"));
        // Without a style record NEW is solid in the palette's colours and OLD dashed in a
        // lighter shade of the same: four series and the band's two edges, and the legend's
        // sample for OLD.
        let dashed: Vec<&Series> = o
            .figure
            .series
            .iter()
            .filter(|s| s.dash == Dash::Dashed)
            .collect();
        assert_eq!(dashed.len(), 6 + 1);
        assert_eq!(o.figure.series.len(), 4 + 6 + 1);
        assert_eq!(o.figure.series[0].color, Some(COLOURS[0]));
        assert_eq!(o.figure.series[1].color, Some(COLOURS[0].lighter()));
        assert_eq!(o.figure.series[1].dash, Dash::Dashed);
        assert!(!o.styled && o.figure.x.range.is_none());
        assert_eq!(o.figure.series.last().unwrap().name, "OLD");
        assert_eq!(o.figure.series.last().unwrap().color, Some(OLD_GREY));
        assert_eq!(o.figure.series.last().unwrap().dash, Dash::Dashed);
        assert_eq!(o.figure.bands.len(), 1);
        assert!(
            o.csv
                .starts_with("side,series,kind,Rotation (deg),STE (µm),")
        );
        assert_eq!(o.csv.lines().filter(|l| l.starts_with("old,")).count(), 13);
        let svg = o.figure.to_svg().unwrap();
        assert!(svg.contains("OLD"));
        let same = overlay("ste", "STE", &old, &old);
        assert_eq!(same.change, 0.0);
    }

    #[test]
    fn series_of_one_side_only_and_other_grids() {
        let old = parse_csv(&figure(0.0).to_csv().unwrap(), None).unwrap();
        let mut new = old.clone();
        new.series.remove(1);
        new.series[0].name = "B".into();
        // The other grid: the same line at x = 0, 0.5, … 4.
        let fine: Vec<[f64; 3]> = (0..9)
            .map(|i| [0.5 * f64::from(i), 0.5 * f64::from(i), 0.0])
            .collect();
        new.series.push(CsvSeries {
            name: "case \"A\", nominal".into(),
            kind: CsvKind::Series(SeriesKind::Line),
            points: fine,
            look: None,
        });
        let o = overlay("ste", "STE", &old, &new);
        assert_eq!(o.only_new, ["B"]);
        assert_eq!(o.only_old, ["(unnamed)"]);
        assert_eq!(o.change, 1.0);
        let a = &old.series[0];
        let sx = 4.0;
        assert_eq!(series_change(a, &new.series[4], sx, 4.0), 0.0);
        assert!(o.figure.series.iter().any(|s| s.name == "B (only in NEW)"));
    }

    /// A frequency response as the report draws it: a log axis with a fixed range, a branch
    /// in the case's colour and bifurcation markers.
    fn response(scale: f64, folds: &[(f64, f64)]) -> Figure {
        Figure::new(
            "frf",
            "FRF",
            Axis::new("Pinion speed", "rpm").range(0.0, 10_000.0),
            Axis::new("RMS", "").log().range(1e-3, 10.0),
        )
        .with_series(
            Series::line(
                "",
                (0..=10)
                    .map(|i| (1000.0 * f64::from(i), scale * 1e-2 * (1.0 + f64::from(i))))
                    .collect(),
            )
            .color(PALETTE[3])
            .dash(Dash::Dotted),
        )
        .with_series(Series::line("", vec![]))
        .with_series(Series::markers("fold", folds.to_vec()).marker(Marker::Triangle))
    }

    fn read_back(f: &Figure, styled: bool) -> CsvFigure {
        parse_csv(&f.to_csv().unwrap(), styled.then(|| f.style())).unwrap()
    }

    #[test]
    fn with_a_style_record_the_overlay_keeps_the_axes_and_looks_of_the_original() {
        let folds = [(2000.0, 0.03), (7000.0, 0.08)];
        let (old, new) = (response(1.0, &folds), response(2.0, &folds));
        let o = overlay("frf", "FRF", &read_back(&old, true), &read_back(&new, true));
        assert!(o.styled);
        assert_eq!(o.figure.y.scale, Scale::Log);
        assert_eq!(o.figure.y.range, Some((1e-3, 10.0)));
        assert_eq!(o.figure.x.range, Some((0.0, 10_000.0)));
        // NEW's branch keeps its colour and dotting; OLD's twin is the same colour lighter,
        // in another dash; the markers keep the palette colour the report gave them (the
        // second: the empty line before them took the first).
        let s = &o.figure.series;
        assert_eq!((s[0].color, s[0].dash), (Some(PALETTE[3]), Dash::Dotted));
        assert_eq!(
            (s[1].color, s[1].dash),
            (Some(PALETTE[3].lighter()), Dash::Dashed)
        );
        assert_eq!(s[2].name, "fold");
        assert_eq!(
            (s[2].color, s[2].marker),
            (Some(PALETTE[1]), Some(Marker::Triangle))
        );
        assert_eq!(s[3].marker, Some(Marker::Cross));
        // The branch doubled: log10(2) of the 4 decades drawn.
        assert!(
            (o.change - 2f64.log10() / 4.0).abs() < 1e-12,
            "{}",
            o.change
        );
        // OLD's record alone (NEW written before style records) gives the axes too; a fixed
        // range of both records covers both.
        let mut wider = response(1.0, &folds);
        wider.y = wider.y.range(1e-4, 1.0);
        let o = overlay(
            "frf",
            "FRF",
            &read_back(&wider, true),
            &read_back(&new, true),
        );
        assert_eq!(o.figure.y.range, Some((1e-4, 10.0)));
        let o = overlay(
            "frf",
            "FRF",
            &read_back(&old, true),
            &read_back(&new, false),
        );
        assert!(o.styled && o.figure.y.scale == Scale::Log);
        assert!(o.figure.to_svg().is_ok());
    }

    #[test]
    fn without_a_style_record_or_with_one_that_does_not_fit_the_axes_are_fitted() {
        let folds = [(2000.0, 0.03)];
        let f = response(1.0, &folds);
        let o = overlay("frf", "FRF", &read_back(&f, false), &read_back(&f, false));
        assert!(!o.styled);
        assert_eq!((o.figure.y.scale, o.figure.y.range), (Scale::Linear, None));
        assert_eq!(o.figure.series[0].color, Some(COLOURS[0]));
        assert_eq!(o.change, 0.0);
        // A record whose counts do not fit the rows (a CSV edited by hand) is set aside.
        let mut style = f.style();
        style.series[0].points += 1;
        let read = parse_csv(&f.to_csv().unwrap(), Some(style)).unwrap();
        assert!(read.style.is_none() && read.series.iter().all(|s| s.look.is_none()));
        assert_eq!(read.series.len(), 2);
    }

    #[test]
    fn bifurcations_are_matched_by_nearest_speed_not_by_their_order() {
        let old = response(1.0, &[(2000.0, 0.03), (7000.0, 0.08)]);
        // NEW found one more fold first, and the second moved by 10 rpm.
        let new = response(1.0, &[(500.0, 0.02), (2000.0, 0.03), (7010.0, 0.08)]);
        let o = overlay("frf", "FRF", &read_back(&old, true), &read_back(&new, true));
        // The added fold is 1500 rpm from the nearest of OLD's: 15 % of the 10 000 rpm drawn
        // (by index it would pair 500 with 2000 and 2000 with 7000: 50 %).
        assert!((o.change - 0.15).abs() < 1e-12, "{}", o.change);
        assert_eq!(o.changed_series.as_deref(), Some("fold"));
        let moved = response(1.0, &[(2000.0, 0.03), (7010.0, 0.08)]);
        let o = overlay(
            "frf",
            "FRF",
            &read_back(&old, true),
            &read_back(&moved, true),
        );
        assert!((o.change - 0.001).abs() < 1e-12, "{}", o.change);
    }
}
