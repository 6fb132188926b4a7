//! Overlays: a figure that both archives have, redrawn from both `data/<id>.csv` files on one
//! plot, OLD dashed and grey over NEW solid in its colour, in the report's plot style.
//!
//! The CSV (see [`crate::report::Figure::to_csv`]) holds every plotted number with its series
//! name and kind, and the axis titles; colours, fixed ranges and dash patterns are not in it.
//! So NEW's series take the palette in order (an unnamed series, such as the markers of the
//! computed positions under a fitted curve, takes the colour of the series before it), and the
//! axes are fitted to both sides' data; a figure whose axes share a unit is drawn at equal
//! aspect (geometry).
//!
//! Series are matched by name, kind and occurrence. Consecutive series with the same name and
//! kind are told apart by the CSV's `part`; archives written before it did hold them as one
//! run of rows, which is split where x jumps back to (or past) where it started, where the
//! next curve of a family begins (e.g. several drawn profiles).
//!
//! The size of a change is the largest distance between matched points as a share of the axis
//! span of both sides' data: max over points of max(|Δx| / span x, |Δy| / span y). Series of
//! different lengths are compared on OLD's abscissae by linear interpolation of NEW when both
//! are monotonic in x, and count as changed through and through (1) otherwise, as do series
//! that only one side has.

use crate::report::figure::{Aspect, Axis, Band, Dash, Figure, Marker, PALETTE, Rgb, Series};
use crate::report::figure::{LegendPosition, SeriesKind};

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

/// Reads a figure's CSV as [`crate::report::Figure::to_csv`] writes it.
pub fn parse_csv(text: &str) -> Result<CsvFigure, String> {
    let mut lines = records(text);
    let header = fields(lines.next().ok_or("empty file")?);
    if header.len() != 7 || header[..3] != ["series", "kind", "part"] {
        return Err(format!(
            "header {:?} is not `series,kind,part,<x>,<y>,<y> low,<y> high`",
            header.join(",")
        ));
    }
    let mut figure = CsvFigure {
        x_title: header[3].clone(),
        y_title: header[4].clone(),
        series: Vec::new(),
    };
    let mut last_part = 0usize;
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
        let continues = figure.series.last().is_some_and(|s| {
            s.name == f[0]
                && s.kind == kind
                && match kind {
                    CsvKind::Series(SeriesKind::Segments | SeriesKind::Cells) => part >= last_part,
                    _ => part == last_part && !restarts(&s.points, point[0]),
                }
        });
        if continues {
            figure
                .series
                .last_mut()
                .expect("checked")
                .points
                .push(point);
        } else {
            figure.series.push(CsvSeries {
                name: f[0].clone(),
                kind,
                points: vec![point],
            });
        }
        last_part = part;
    }
    Ok(figure)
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
    /// The data of both sides, for `data/<id>.csv`.
    pub csv: String,
}

/// OLD's colour.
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

/// The change between two matched series, as a share of the spans.
fn series_change(old: &CsvSeries, new: &CsvSeries, sx: f64, sy: f64) -> f64 {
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

/// The overlay of figure `id` from the two sides' data.
pub fn overlay(id: &str, title: &str, old: &CsvFigure, new: &CsvFigure) -> Overlay {
    let all = || old.series.iter().chain(&new.series).flat_map(|s| &s.points);
    let sx = span(all().map(|p| p[0]));
    let sy = {
        let (lo, hi) = y_range(old, new);
        span([lo, hi].into_iter())
    };
    let (old_keys, new_keys) = (keys(old), keys(new));
    // x padded: the original's fixed range is not in the CSV, and a padded axis keeps the
    // last tick label inside the figure.
    let mut fig = Figure::new(
        id,
        title,
        Axis::new(&new.x_title, "").pad(true),
        Axis::new(&new.y_title, ""),
    );
    if unit(&new.x_title).is_some() && unit(&new.x_title) == unit(&new.y_title) {
        fig = fig.aspect(Aspect::Equal);
    }
    // Data that are never negative and reach down to about zero (an RMS, a share, a relief)
    // start at zero rather than at a padded negative tick.
    let (lo, hi) = y_range(old, new);
    if lo >= 0.0 && lo <= 0.05 * hi {
        fig.y = fig.y.from_zero();
    }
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
    let mut old_series: Vec<Option<Series>> = Vec::new();
    let mut old_used = vec![false; old.series.len()];
    for (s, key) in new.series.iter().zip(&new_keys) {
        // A band shades the spread of the series before it (a median's 5–95 %); an unnamed
        // series belongs to the one before it (markers of a fitted curve).
        if s.kind != CsvKind::Band && (!s.name.is_empty() || fig.series.is_empty()) {
            colour = *palette.next().expect("cycle");
        }
        let twin = old_keys.iter().position(|k| k == key);
        let label = |s: &CsvSeries| {
            if s.name.is_empty() {
                "(unnamed)".to_string()
            } else {
                s.name.clone()
            }
        };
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
            note_change(series_change(&old.series[i], s, sx, sy), &label(s));
            &old.series[i]
        });
        match s.kind {
            CsvKind::Band => {
                let pts = s.points.iter().map(|p| (p[0], p[1], p[2]));
                fig = fig.with_band(Band::new(name, pts).color(colour));
                if let Some(o) = old_twin {
                    // OLD's band as its two edges, so that it does not hide NEW's fill.
                    for c in [1, 2] {
                        let edge = o.points.iter().map(|p| (p[0], p[c])).collect();
                        old_series.push(Some(
                            Series::line("", edge)
                                .color(OLD_GREY)
                                .dash(Dash::Dashed)
                                .width(1),
                        ));
                    }
                }
            }
            CsvKind::Series(kind) => {
                let mut n = series(s, kind, name).color(colour);
                if kind.draws_markers() {
                    n = n.marker(*markers.next().expect("cycle"));
                }
                let o = old_twin.map(|o| old_style(series(o, kind, String::new()), kind));
                if matches!(kind, SeriesKind::Segments | SeriesKind::Cells) {
                    // Geometry and colour maps: OLD underneath, so that what is unchanged
                    // shows NEW's colour.
                    fig.series.extend(o);
                    fig.series.push(n.width(1));
                } else {
                    fig.series
                        .push(n.width(if kind == SeriesKind::Bars { 2 } else { 3 }));
                    fig.series.extend(o);
                }
            }
        }
    }
    fig.series.extend(old_series.into_iter().flatten());
    let mut only_old = Vec::new();
    for (i, s) in old.series.iter().enumerate().filter(|(i, _)| !old_used[*i]) {
        let label = if s.name.is_empty() {
            "(unnamed)".to_string()
        } else {
            s.name.clone()
        };
        note_change(1.0, &label);
        let name = format!("{label} (only in OLD)");
        only_old.push(label);
        match s.kind {
            CsvKind::Band => {
                for c in [1, 2] {
                    let edge = old.series[i].points.iter().map(|p| (p[0], p[c])).collect();
                    fig.series.push(
                        Series::line(if c == 1 { name.clone() } else { String::new() }, edge)
                            .color(OLD_GREY)
                            .dash(Dash::Dotted),
                    );
                }
            }
            CsvKind::Series(kind) => {
                fig.series
                    .push(old_style(series(s, kind, name), kind).dash(Dash::Dotted));
            }
        }
    }
    name_old_in_legend(&mut fig);
    fig.legend = LegendPosition::Auto;
    Overlay {
        figure: fig,
        change,
        changed_series,
        only_old,
        only_new,
        csv: both_csv(old, new),
    }
}

/// OLD's look: grey, dashed lines, crosses for markers.
fn old_style(s: Series, kind: SeriesKind) -> Series {
    let s = s.color(OLD_GREY);
    match kind {
        SeriesKind::Segments => s.width(1),
        SeriesKind::Bars => s,
        _ if kind.draws_markers() => s.marker(Marker::Cross).dash(Dash::Dashed).width(2),
        _ => s.dash(Dash::Dashed).width(2),
    }
}

/// One legend entry for all of OLD: the last unnamed grey line (else any grey series) is
/// named `OLD` and moved to the end, so the entry follows NEW's.
fn name_old_in_legend(fig: &mut Figure) {
    let grey = |s: &Series| s.color == Some(OLD_GREY) && s.name.is_empty() && !s.points.is_empty();
    let line = |s: &Series| matches!(s.kind, SeriesKind::Line | SeriesKind::LineMarkers);
    let pick = fig
        .series
        .iter()
        .rposition(|s| grey(s) && line(s) && s.width >= 2)
        .or_else(|| fig.series.iter().rposition(|s| grey(s) && line(s)))
        .or_else(|| fig.series.iter().rposition(grey));
    if let Some(i) = pick {
        let mut s = fig.series.remove(i);
        s.name = "OLD".into();
        fig.series.push(s);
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
        let f = parse_csv(&figure(0.0).to_csv().unwrap()).unwrap();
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
        assert!(parse_csv("a,b\n1,2\n").is_err());
        assert!(parse_csv("series,kind,part,x,y,y low,y high\nA,curve,0,1,2,,\n").is_err());
    }

    #[test]
    fn overlays_hold_both_sides_and_measure_the_change() {
        let old = parse_csv(&figure(0.0).to_csv().unwrap()).unwrap();
        let new = parse_csv(&figure(0.5).to_csv().unwrap()).unwrap();
        let o = overlay("ste", "STE", &old, &new);
        // y spans -0 … 4.5: the line moved by 0.5.
        assert!((o.change - 0.5 / 4.5).abs() < 1e-12, "{}", o.change);
        assert_eq!(o.changed_series.as_deref(), Some("case \"A\", nominal"));
        let grey = o
            .figure
            .series
            .iter()
            .filter(|s| s.color == Some(OLD_GREY))
            .count();
        // Four series and the band's two edges.
        assert_eq!(grey, 6);
        assert_eq!(o.figure.series.len(), 4 + 6);
        assert_eq!(o.figure.series.last().unwrap().name, "OLD");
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
        let old = parse_csv(&figure(0.0).to_csv().unwrap()).unwrap();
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
}
