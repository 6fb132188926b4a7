//! Figure data: what is plotted, independent of how it is drawn.
//!
//! A [`Figure`] holds two [`Axis`] descriptions, plotted [`Series`] (lines, markers, bars, stems,
//! loose segments) and shaded [`Band`]s. [`Figure::to_svg`] draws it (see `svg.rs`) and
//! [`Figure::to_csv`] writes every plotted number, so each figure in a report comes with the data
//! behind it. Both validate first: a non-finite number, a non-positive value on a log axis or an
//! empty figure is a [`FigureError`] naming the series and point, never a silent gap.

use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// The colour halfway to white: a lighter shade of the same hue (a published optimum's
    /// bars beside its case's, OLD beside NEW in a diff).
    pub fn lighter(self) -> Rgb {
        let mix = |v: u8| ((u16::from(v) + 255) / 2) as u8;
        Rgb(mix(self.0), mix(self.1), mix(self.2))
    }

    /// The grey it prints as, 0 (black) to 255 (white): the Rec. 709 luma of the sRGB values,
    /// the weights of a CSS `grayscale()` filter.
    pub fn luma(self) -> f64 {
        0.2126 * f64::from(self.0) + 0.7152 * f64::from(self.1) + 0.0722 * f64::from(self.2)
    }
}

/// The default series colours, in order: the colour-blind-safe palette of Okabe & Ito (2008),
/// without its yellow (too faint on white). Series without an explicit colour take the next.
pub const PALETTE: [Rgb; 7] = [
    Rgb(0, 114, 178),   // blue
    Rgb(213, 94, 0),    // vermillion
    Rgb(0, 158, 115),   // bluish green
    Rgb(204, 121, 167), // reddish purple
    Rgb(230, 159, 0),   // orange
    Rgb(86, 180, 233),  // sky blue
    Rgb(0, 0, 0),       // black
];

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SeriesKind {
    /// A polyline through the points in the given order.
    Line,
    /// A marker at each point, no line: for sparse data.
    Markers,
    /// A polyline with a marker at each point.
    LineMarkers,
    /// Vertical bars from zero (from the axis bottom on a log axis). Bar series of one figure
    /// are grouped side by side at equal x. The series' dash is their fill: filled (solid),
    /// hollow (dashed) or hatched (dotted).
    Bars,
    /// Vertical stems from zero with a marker on top: a line spectrum.
    Stems,
    /// Independent straight segments between points 0–1, 2–3, …: e.g. finite-element edges.
    Segments,
    /// Filled rectangles with opposite corners at points 0–1, 2–3, …: the cells of a colour
    /// map, one series per colour level, so that the legend is the colour bar.
    Cells,
}

impl SeriesKind {
    fn name(self) -> &'static str {
        match self {
            SeriesKind::Line => "line",
            SeriesKind::Markers => "markers",
            SeriesKind::LineMarkers => "line_markers",
            SeriesKind::Bars => "bars",
            SeriesKind::Stems => "stems",
            SeriesKind::Segments => "segments",
            SeriesKind::Cells => "cells",
        }
    }

    /// Whether the kind draws from a zero baseline, which the y range must then include.
    pub(super) fn has_baseline(self) -> bool {
        matches!(self, SeriesKind::Bars | SeriesKind::Stems)
    }

    pub(super) fn draws_markers(self) -> bool {
        matches!(
            self,
            SeriesKind::Markers | SeriesKind::LineMarkers | SeriesKind::Stems
        )
    }
}

/// The stroke pattern of lines.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Dash {
    /// A continuous line.
    #[default]
    Solid,
    /// Long dashes.
    Dashed,
    /// Short dashes.
    Dotted,
}

/// A marker shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Marker {
    /// A filled circle.
    Circle,
    /// A filled square.
    Square,
    /// A filled upward triangle.
    Triangle,
    /// A diagonal cross.
    Cross,
    /// A filled diamond.
    Diamond,
    /// An upright cross.
    Plus,
    /// A small hollow circle: for many points over lines, whose dashing it leaves visible.
    Ring,
}

/// Marker shapes in the order series without an explicit marker take them.
pub(super) const MARKERS: [Marker; 4] = [
    Marker::Circle,
    Marker::Square,
    Marker::Triangle,
    Marker::Cross,
];

/// One plotted data series.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Legend entry; an empty name keeps the series out of the legend.
    pub name: String,
    /// How it is drawn.
    pub kind: SeriesKind,
    /// The data points (x, y) in axis units; for [`SeriesKind::Segments`] consecutive pairs.
    pub points: Vec<(f64, f64)>,
    /// The colour; `None` takes the next colour of [`PALETTE`].
    pub color: Option<Rgb>,
    /// The stroke pattern of lines.
    pub dash: Dash,
    /// The marker shape where the kind draws markers; `None` takes the next of a fixed cycle.
    pub marker: Option<Marker>,
    /// Line width in pixels.
    pub width: u32,
}

impl Series {
    fn new(name: impl Into<String>, kind: SeriesKind, points: Vec<(f64, f64)>) -> Self {
        Series {
            name: name.into(),
            kind,
            points,
            color: None,
            dash: Dash::Solid,
            marker: None,
            width: 2,
        }
    }

    /// A line through `points`.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self::new(name, SeriesKind::Line, points)
    }

    /// Markers at `points`.
    pub fn markers(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self::new(name, SeriesKind::Markers, points)
    }

    /// A line with markers at `points`.
    pub fn line_markers(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self::new(name, SeriesKind::LineMarkers, points)
    }

    /// Bars of height y at x.
    pub fn bars(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self::new(name, SeriesKind::Bars, points)
    }

    /// Stems of height y at x.
    pub fn stems(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self::new(name, SeriesKind::Stems, points)
    }

    /// Loose segments, drawn thin (1 px).
    pub fn segments(name: impl Into<String>, segments: &[[(f64, f64); 2]]) -> Self {
        let points = segments.iter().flat_map(|s| [s[0], s[1]]).collect();
        let mut s = Self::new(name, SeriesKind::Segments, points);
        s.width = 1;
        s
    }

    /// Filled cells, each given by two opposite corners.
    pub fn cells(name: impl Into<String>, cells: &[[(f64, f64); 2]]) -> Self {
        let points = cells.iter().flat_map(|c| [c[0], c[1]]).collect();
        Self::new(name, SeriesKind::Cells, points)
    }

    /// Sets the colour.
    pub fn color(mut self, color: Rgb) -> Self {
        self.color = Some(color);
        self
    }

    /// Sets the stroke pattern.
    pub fn dash(mut self, dash: Dash) -> Self {
        self.dash = dash;
        self
    }

    /// Sets the marker shape.
    pub fn marker(mut self, marker: Marker) -> Self {
        self.marker = Some(marker);
        self
    }

    /// Sets the line width in pixels.
    pub fn width(mut self, width: u32) -> Self {
        self.width = width;
        self
    }
}

/// One x station of a [`Band`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BandPoint {
    /// Abscissa.
    pub x: f64,
    /// Lower edge.
    pub low: f64,
    /// Upper edge.
    pub high: f64,
}

/// A shaded region between two curves over x, drawn under all series: e.g. the 5–95 % range
/// of Monte-Carlo samples under their median line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Band {
    /// Legend entry; empty keeps it out of the legend.
    pub name: String,
    /// Stations in increasing x.
    pub points: Vec<BandPoint>,
    /// Fill colour (drawn at 25 % opacity); `None` takes the colour of the series at the same
    /// index in the palette order, so a band and the median line it belongs to match.
    pub color: Option<Rgb>,
}

impl Band {
    /// A band through `(x, low, high)` stations.
    pub fn new(name: impl Into<String>, points: impl IntoIterator<Item = (f64, f64, f64)>) -> Self {
        Band {
            name: name.into(),
            points: points
                .into_iter()
                .map(|(x, low, high)| BandPoint { x, low, high })
                .collect(),
            color: None,
        }
    }

    /// Sets the fill colour.
    pub fn color(mut self, color: Rgb) -> Self {
        self.color = Some(color);
        self
    }
}

/// Axis scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scale {
    /// Linear.
    #[default]
    Linear,
    /// Base-10 logarithmic; all plotted values must be positive.
    Log,
}

/// One axis: its quantity, unit and range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// The quantity, e.g. "Pinion speed".
    pub label: String,
    /// The unit, e.g. "rpm"; empty for a dimensionless quantity.
    pub unit: String,
    /// Linear or logarithmic.
    pub scale: Scale,
    /// A fixed range (data beyond it is clipped); `None` fits the data: log axes to whole
    /// decades, linear axes as [`Axis::pad`] says.
    pub range: Option<(f64, f64)>,
    /// Whether a fitted range must include zero.
    pub include_zero: bool,
    /// Whether a fitted linear range gets a margin beyond the data. `None` means: on for y,
    /// where the range is then also rounded out to labelled ticks; on for x only when markers,
    /// stems or bars are plotted (curves then start and end on the frame). On y, a zero end is
    /// not padded past. Equal-aspect figures always get a 5 % margin.
    pub pad: Option<bool>,
    /// Whether ticks sit only on integers (harmonic orders, generations).
    pub integer_ticks: bool,
    /// Labelled marks on the opposite edge of the frame (the top one for x): a second scale at
    /// a few values, e.g. the mesh frequency ratio over a speed axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub marks: Option<Marks>,
}

/// A second scale at a few values of an axis ([`Axis::marks`]): its title, printed beside the
/// frame's corner, and the marks, (value on the axis, label). Marks outside the range are not
/// drawn.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Marks {
    pub title: String,
    pub at: Vec<(f64, String)>,
}

impl Axis {
    /// A linear axis fitted to the data.
    pub fn new(label: impl Into<String>, unit: impl Into<String>) -> Self {
        Axis {
            label: label.into(),
            unit: unit.into(),
            scale: Scale::Linear,
            range: None,
            include_zero: false,
            pad: None,
            integer_ticks: false,
            marks: None,
        }
    }

    /// Makes the axis logarithmic.
    pub fn log(mut self) -> Self {
        self.scale = Scale::Log;
        self
    }

    /// Fixes the range.
    pub fn range(mut self, low: f64, high: f64) -> Self {
        self.range = Some((low, high));
        self
    }

    /// Makes a fitted range include zero.
    pub fn from_zero(mut self) -> Self {
        self.include_zero = true;
        self
    }

    /// Sets whether a fitted range is padded.
    pub fn pad(mut self, pad: bool) -> Self {
        self.pad = Some(pad);
        self
    }

    /// Puts ticks on integers only.
    pub fn integer_ticks(mut self) -> Self {
        self.integer_ticks = true;
        self
    }

    /// The share of a fixed-range axis, as drawn (on its scale), that `values` span, clipped to
    /// the range; `None` for a fitted axis or no values. Readable-at-a-glance checks use it:
    /// a curve that spans a few pixels of its plot cannot be read.
    pub fn share_of(&self, values: impl IntoIterator<Item = f64>) -> Option<f64> {
        let (lo, hi) = self.range?;
        let at = |v: f64| match self.scale {
            Scale::Log => v.clamp(lo, hi).log10(),
            Scale::Linear => v.clamp(lo, hi),
        };
        let (a, b) = values
            .into_iter()
            .filter(|v| v.is_finite())
            .map(at)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        (a <= b).then(|| (b - a) / (at(hi) - at(lo)))
    }

    /// Adds labelled marks on the opposite edge ([`Axis::marks`]).
    pub fn marks(mut self, title: impl Into<String>, at: Vec<(f64, String)>) -> Self {
        self.marks = Some(Marks {
            title: title.into(),
            at,
        });
        self
    }

    /// The axis title as printed: "label (unit)", or the label alone when dimensionless.
    pub fn title(&self) -> String {
        if self.unit.is_empty() {
            self.label.clone()
        } else {
            format!("{} ({})", self.label, self.unit)
        }
    }
}

/// Where the legend goes: in a corner of the plot, or beside it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LegendPosition {
    /// A corner whose box covers no data, else beside the plot.
    #[default]
    Auto,
    /// Upper left corner.
    UpperLeft,
    /// Upper right corner.
    UpperRight,
    /// Lower left corner.
    LowerLeft,
    /// Lower right corner.
    LowerRight,
    /// Beside the plot, right of its frame (the plot narrows to make room).
    Right,
    /// No legend.
    Hidden,
}

/// Aspect ratio of the plotting area.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Aspect {
    /// Each axis fills the plot.
    #[default]
    Free,
    /// One unit is as long on x as on y (geometry); the ranges are widened to fit the plot.
    Equal,
}

/// A figure: axes, series and bands, plus the text around it in a report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Figure {
    /// A file-name-safe identifier (`[a-z0-9_-]+`): `figures/<id>.svg`, `data/<id>.csv`.
    pub id: String,
    /// Short title (also the SVG's accessible `<title>`).
    pub title: String,
    /// Caption printed under the figure in a report.
    pub caption: String,
    /// The horizontal axis.
    pub x: Axis,
    /// The vertical axis.
    pub y: Axis,
    /// Plotted series, drawn in order (later on top).
    pub series: Vec<Series>,
    /// Shaded bands, drawn under all series.
    pub bands: Vec<Band>,
    /// Aspect ratio.
    pub aspect: Aspect,
    /// Legend position.
    pub legend: LegendPosition,
    /// Size in pixels (width, height).
    pub size: (u32, u32),
}

/// Default figure size in pixels: about a journal's one-and-a-half-column width at 96 dpi.
pub const DEFAULT_SIZE: (u32, u32) = (720, 440);

/// Why a figure cannot be drawn or written.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum FigureError {
    /// The id would not make a safe file name.
    #[error("figure id {id:?} must be non-empty and use only a-z, 0-9, '-' and '_'")]
    BadId {
        /// The offending id.
        id: String,
    },
    /// Nothing to plot.
    #[error("figure {figure}: no data points in any series or band")]
    Empty {
        /// Figure id.
        figure: String,
    },
    /// A NaN or infinity in the data.
    #[error("figure {figure}: non-finite value in {series:?} at point {index}")]
    NonFinite {
        /// Figure id.
        figure: String,
        /// Series or band name.
        series: String,
        /// Point index within it.
        index: usize,
    },
    /// A value ≤ 0 on a logarithmic axis.
    #[error(
        "figure {figure}: value {value} of {series:?} at point {index} is not positive on the log {axis} axis"
    )]
    NonPositiveOnLog {
        /// Figure id.
        figure: String,
        /// Series or band name.
        series: String,
        /// Point index.
        index: usize,
        /// "x" or "y".
        axis: &'static str,
        /// The value.
        value: f64,
    },
    /// A series of segments or cells with an odd number of points.
    #[error(
        "figure {figure}: series {series:?} of segments or cells has an odd number of points ({len})"
    )]
    OddSegments {
        /// Figure id.
        figure: String,
        /// Series name.
        series: String,
        /// Number of points.
        len: usize,
    },
    /// A band with low > high.
    #[error("figure {figure}: band {band:?} has low {low} above high {high} at point {index}")]
    InvertedBand {
        /// Figure id.
        figure: String,
        /// Band name.
        band: String,
        /// Point index.
        index: usize,
        /// Lower edge.
        low: f64,
        /// Upper edge.
        high: f64,
    },
    /// A fixed axis range that is empty, reversed, non-finite, or not positive on a log axis.
    #[error("figure {figure}: invalid {axis} range {low}..{high}")]
    BadRange {
        /// Figure id.
        figure: String,
        /// "x" or "y".
        axis: &'static str,
        /// Lower end.
        low: f64,
        /// Upper end.
        high: f64,
    },
    /// The plotting backend failed (it only writes to a string, so this means a plotters bug).
    #[error("figure {figure}: drawing failed: {message}")]
    Draw {
        /// Figure id.
        figure: String,
        /// The backend's message.
        message: String,
    },
}

impl Figure {
    /// A figure with no data yet, default size, free aspect and automatic legend.
    pub fn new(id: impl Into<String>, title: impl Into<String>, x: Axis, y: Axis) -> Self {
        Figure {
            id: id.into(),
            title: title.into(),
            caption: String::new(),
            x,
            y,
            series: Vec::new(),
            bands: Vec::new(),
            aspect: Aspect::Free,
            legend: LegendPosition::Auto,
            size: DEFAULT_SIZE,
        }
    }

    /// Sets the caption.
    pub fn caption(mut self, caption: impl Into<String>) -> Self {
        self.caption = caption.into();
        self
    }

    /// Adds a series.
    pub fn with_series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Adds a band.
    pub fn with_band(mut self, band: Band) -> Self {
        self.bands.push(band);
        self
    }

    /// Sets the aspect.
    pub fn aspect(mut self, aspect: Aspect) -> Self {
        self.aspect = aspect;
        self
    }

    /// Sets the legend position.
    pub fn legend(mut self, legend: LegendPosition) -> Self {
        self.legend = legend;
        self
    }

    /// Sets the size in pixels.
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.size = (width, height);
        self
    }

    /// Checks everything [`Figure::to_svg`] and [`Figure::to_csv`] rely on.
    pub fn validate(&self) -> Result<(), FigureError> {
        let figure = || self.id.clone();
        let id_ok = !self.id.is_empty()
            && self
                .id
                .bytes()
                .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-' || b == b'_');
        if !id_ok {
            return Err(FigureError::BadId { id: figure() });
        }
        for (axis, name) in [(&self.x, "x"), (&self.y, "y")] {
            if let Some((low, high)) = axis.range {
                let positive = axis.scale == Scale::Linear || low > 0.0;
                if !(low.is_finite() && high.is_finite() && low < high && positive) {
                    return Err(FigureError::BadRange {
                        figure: figure(),
                        axis: name,
                        low,
                        high,
                    });
                }
            }
        }
        let check_point = |series: &str, index: usize, x: f64, ys: &[f64]| {
            if !x.is_finite() || ys.iter().any(|y| !y.is_finite()) {
                return Err(FigureError::NonFinite {
                    figure: figure(),
                    series: series.to_string(),
                    index,
                });
            }
            let log_fail = |axis: &'static str, value: f64| FigureError::NonPositiveOnLog {
                figure: figure(),
                series: series.to_string(),
                index,
                axis,
                value,
            };
            if self.x.scale == Scale::Log && x <= 0.0 {
                return Err(log_fail("x", x));
            }
            if self.y.scale == Scale::Log
                && let Some(&y) = ys.iter().find(|&&y| y <= 0.0)
            {
                return Err(log_fail("y", y));
            }
            Ok(())
        };
        let mut count = 0;
        for s in &self.series {
            if matches!(s.kind, SeriesKind::Segments | SeriesKind::Cells) && s.points.len() % 2 == 1
            {
                return Err(FigureError::OddSegments {
                    figure: figure(),
                    series: s.name.clone(),
                    len: s.points.len(),
                });
            }
            for (i, &(x, y)) in s.points.iter().enumerate() {
                check_point(&s.name, i, x, &[y])?;
            }
            count += s.points.len();
        }
        for b in &self.bands {
            for (i, p) in b.points.iter().enumerate() {
                check_point(&b.name, i, p.x, &[p.low, p.high])?;
                if p.low > p.high {
                    return Err(FigureError::InvertedBand {
                        figure: figure(),
                        band: b.name.clone(),
                        index: i,
                        low: p.low,
                        high: p.high,
                    });
                }
            }
            count += b.points.len();
        }
        if count == 0 {
            return Err(FigureError::Empty { figure: figure() });
        }
        Ok(())
    }

    /// The plotted data as CSV (RFC 4180, `\n` line ends), one row per point:
    ///
    /// `series,kind,part,<x title>,<y title>,<y title> low,<y title> high`
    ///
    /// where `kind` is the [`SeriesKind`] in snake case or `band`; series rows fill the y
    /// column, band rows the low and high columns; `part` numbers the segments of a
    /// `segments` series, and elsewhere tells apart a series from the one before it when both
    /// have the same name and kind (0, 1, … for such a run; 0 for most series). Numbers are
    /// written in Rust's shortest round-trip form, so the CSV reproduces the plotted values
    /// exactly.
    pub fn to_csv(&self) -> Result<String, FigureError> {
        self.validate()?;
        let mut out = String::new();
        let x = self.x.title();
        let y = self.y.title();
        let header = [
            "series".to_string(),
            "kind".to_string(),
            "part".to_string(),
            x,
            y.clone(),
            format!("{y} low"),
            format!("{y} high"),
        ];
        push_csv_row(&mut out, header.iter().map(String::as_str));
        let mut occurrence = 0;
        for (k, s) in self.series.iter().enumerate() {
            let repeats = k > 0 && {
                let prev = &self.series[k - 1];
                prev.name == s.name && prev.kind == s.kind
            };
            occurrence = if repeats { occurrence + 1 } else { 0 };
            for (i, &(x, y)) in s.points.iter().enumerate() {
                let part = if matches!(s.kind, SeriesKind::Segments | SeriesKind::Cells) {
                    i / 2
                } else {
                    occurrence
                };
                let fields = [
                    s.name.clone(),
                    s.kind.name().to_string(),
                    part.to_string(),
                    x.to_string(),
                    y.to_string(),
                    String::new(),
                    String::new(),
                ];
                push_csv_row(&mut out, fields.iter().map(String::as_str));
            }
        }
        for b in &self.bands {
            for p in &b.points {
                let fields = [
                    b.name.clone(),
                    "band".to_string(),
                    "0".to_string(),
                    p.x.to_string(),
                    String::new(),
                    p.low.to_string(),
                    p.high.to_string(),
                ];
                push_csv_row(&mut out, fields.iter().map(String::as_str));
            }
        }
        Ok(out)
    }
}

/// Appends one CSV record, quoting fields that hold a comma, quote or line break.
fn push_csv_row<'a>(out: &mut String, fields: impl Iterator<Item = &'a str>) {
    for (i, field) in fields.enumerate() {
        if i > 0 {
            out.push(',');
        }
        if field.contains([',', '"', '\n', '\r']) {
            let _ = write!(out, "\"{}\"", field.replace('"', "\"\""));
        } else {
            out.push_str(field);
        }
    }
    out.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Figure {
        Figure::new(
            "dte",
            "DTE",
            Axis::new("Speed", "rpm"),
            Axis::new("DTE RMS", "µm"),
        )
        .with_series(Series::line(
            "case \"A\", nominal",
            vec![(1.0, 0.5), (2.0, 0.25)],
        ))
        .with_band(Band::new("5–95 %", [(1.0, 0.1, 0.9)]))
    }

    #[test]
    fn csv_holds_every_point_with_quoted_names_and_exact_numbers() {
        let csv = sample().to_csv().unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(
            lines[0],
            "series,kind,part,Speed (rpm),DTE RMS (µm),DTE RMS (µm) low,DTE RMS (µm) high"
        );
        assert_eq!(lines[1], "\"case \"\"A\"\", nominal\",line,0,1,0.5,,");
        assert_eq!(lines[2], "\"case \"\"A\"\", nominal\",line,0,2,0.25,,");
        assert_eq!(lines[3], "5–95 %,band,0,1,,0.1,0.9");
        assert_eq!(lines.len(), 4);
    }

    #[test]
    fn segments_are_numbered_by_part() {
        let f = Figure::new("mesh", "Mesh", Axis::new("x", "mm"), Axis::new("y", "mm"))
            .with_series(Series::segments(
                "edges",
                &[[(0.0, 0.0), (1.0, 0.0)], [(1.0, 0.0), (1.0, 1.0)]],
            ));
        let csv = f.to_csv().unwrap();
        let parts: Vec<&str> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(2).unwrap())
            .collect();
        assert_eq!(parts, ["0", "0", "1", "1"]);
    }

    #[test]
    fn invalid_data_is_an_error_naming_series_and_point() {
        let nan = sample().with_series(Series::line("bad", vec![(0.0, 1.0), (1.0, f64::NAN)]));
        assert_eq!(
            nan.validate(),
            Err(FigureError::NonFinite {
                figure: "dte".into(),
                series: "bad".into(),
                index: 1
            })
        );
        let mut log = sample();
        log.y = log.y.log();
        log.series[0].points[1].1 = 0.0;
        assert!(matches!(
            log.to_svg(),
            Err(FigureError::NonPositiveOnLog {
                index: 1,
                axis: "y",
                ..
            })
        ));
        let mut id = sample();
        id.id = "../x".into();
        assert!(matches!(id.to_csv(), Err(FigureError::BadId { .. })));
        let empty = Figure::new("e", "E", Axis::new("x", ""), Axis::new("y", ""));
        assert!(matches!(empty.validate(), Err(FigureError::Empty { .. })));
        let inverted = sample().with_band(Band::new("b", [(0.0, 2.0, 1.0)]));
        assert!(matches!(
            inverted.validate(),
            Err(FigureError::InvertedBand { .. })
        ));
        let mut range = sample();
        range.x = range.x.range(2.0, 1.0);
        assert!(matches!(
            range.validate(),
            Err(FigureError::BadRange { axis: "x", .. })
        ));
    }
}
