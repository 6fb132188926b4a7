//! Drawing a [`Figure`] as SVG with plotters' SVG backend.
//!
//! Journal conventions: a boxed plotting area, a light grid on the major ticks, tick labels with
//! a common number of decimals, axis titles with units, a legend inside the corner that hides
//! the fewest data points. Text is `<text font-family="sans-serif">`, so no font is needed to
//! draw and any viewer renders it with its own sans-serif face.
//!
//! Logarithmic axes are drawn on a linear coordinate of log10(value), with ticks on whole
//! decades and minor grid lines at 2…9 × 10^k drawn here: plotters' own log coordinate spaces
//! its light lines linearly between decades, which misreads as a linear scale.
//!
//! Two plotters pitfalls are handled here (see CRATES.md §4): the SVG backend divides font sizes
//! by 1.24, so sizes are requested ×1.24; and plotters cannot measure text without a font
//! library, so label areas, margins and the legend box are sized here from per-character width
//! estimates ([`text_width_px`]) and the legend is drawn here rather than by plotters.
//! Plotters does not clip vector output to the plotting area, so lines, bands, bars and markers
//! are clipped here against a fixed axis range.

use super::figure::{
    Aspect, Band, Dash, Figure, FigureError, LegendPosition, Marker, Rgb, Scale, Series, SeriesKind,
};
use plotters::coord::Shift;
use plotters::element::Drawable;
use plotters::prelude::*;

/// Rendered font sizes in pixels.
const TICK_PX: f64 = 13.0;
const TITLE_PX: f64 = 14.0;
const LEGEND_PX: f64 = 13.0;
/// plotters-svg writes `font-size = size / 1.24`.
const PLOTTERS_FONT_SCALE: f64 = 1.24;
const MARGIN: u32 = 14;
const TICK_LABELS: usize = 8;

fn font(px: f64) -> TextStyle<'static> {
    ("sans-serif", px * PLOTTERS_FONT_SCALE)
        .into_font()
        .color(&BLACK)
}

fn color(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

/// One axis as drawn: its range in plot coordinates (log10 for log axes) and tick positions.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct AxisLayout {
    pub(super) scale: Scale,
    /// Plot-coordinate range (log10 of the values on a log axis).
    pub(super) low: f64,
    pub(super) high: f64,
    /// Number of labels asked of plotters; its key points are the ticks.
    pub(super) n_labels: usize,
    /// Labels of the ticks plotters will draw, formatted consistently.
    pub(super) labels: Vec<(f64, String)>,
}

impl AxisLayout {
    fn new(scale: Scale, low: f64, high: f64, integer: bool) -> Self {
        // Widen by a hair so that ticks on the ends survive plotters' floating-point key point
        // search (it loses 1.2 from 0.2..1.2 at step 0.2, since 1.2 / 0.2 < 6).
        let eps = 1e-9 * (high - low);
        let (low, high) = (low - eps, high + eps);
        // On a log axis only whole decades get labels: integer ticks in log10 space.
        let integer = integer || scale == Scale::Log;
        // An integer axis of a short span gets a label on every integer (harmonic orders).
        let mut n_labels = if integer {
            ((high - low).floor() as usize + 1).clamp(TICK_LABELS, 12)
        } else {
            TICK_LABELS
        };
        let mut ticks = key_points(low, high, n_labels);
        if integer {
            while n_labels > 2 && ticks.iter().any(|t| t.fract().abs() > 1e-9) {
                n_labels -= 1;
                ticks = key_points(low, high, n_labels);
            }
        }
        let labels = format_ticks(&ticks, scale);
        AxisLayout {
            scale,
            low,
            high,
            n_labels,
            labels,
        }
    }

    fn label_of(&self, v: f64) -> String {
        let tol = 1e-9 * (self.high - self.low);
        self.labels
            .iter()
            .find(|(t, _)| (t - v).abs() <= tol)
            .map(|(_, s)| s.clone())
            .unwrap_or_default()
    }

    fn max_label_width(&self) -> f64 {
        self.labels
            .iter()
            .map(|(_, s)| text_width_px(s, TICK_PX))
            .fold(0.0, f64::max)
    }
}

/// Plotters' tick positions for `low..high` with at most `n` labels.
fn key_points(low: f64, high: f64, n: usize) -> Vec<f64> {
    use plotters::coord::ranged1d::Ranged;
    plotters::coord::types::RangedCoordf64::from(low..high).key_points(n)
}

/// Tick step plotters would use over `low..high` (a 1, 2 or 5 × 10^k).
fn tick_step(low: f64, high: f64, n: usize) -> f64 {
    let ticks = key_points(low, high, n);
    if ticks.len() >= 2 {
        ticks[1] - ticks[0]
    } else {
        (high - low).abs().max(f64::MIN_POSITIVE)
    }
}

/// Formats tick values with a shared number of decimals (linear), or as powers of ten (log,
/// where ticks are log10 values).
fn format_ticks(ticks: &[f64], scale: Scale) -> Vec<(f64, String)> {
    match scale {
        Scale::Log => ticks
            .iter()
            .map(|&t| (t, format_general(10f64.powf(t.round()))))
            .collect(),
        Scale::Linear => {
            let step = if ticks.len() >= 2 {
                ticks[1] - ticks[0]
            } else {
                1.0
            };
            let max_abs = ticks.iter().fold(0.0f64, |m, t| m.max(t.abs()));
            let step_exp = step.abs().log10().floor() as i32;
            let scientific = max_abs >= 1e6 || (max_abs > 0.0 && max_abs < 1e-3);
            ticks
                .iter()
                .map(|&t| {
                    // Snap to the tick grid so -1e-17 prints as 0.
                    let v = (t / step).round() * step + 0.0;
                    let text = if scientific {
                        let exp = max_abs.log10().floor() as i32;
                        let decimals = (exp - step_exp).max(0) as usize;
                        format!("{v:.decimals$e}")
                    } else {
                        let decimals = (-step_exp).max(0) as usize;
                        format!("{v:.decimals$}")
                    };
                    (t, text)
                })
                .collect()
        }
    }
}

/// A value in the shortest plain form for 1e-4 ≤ |v| < 1e6, else scientific.
fn format_general(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || (1e-4..1e6).contains(&a) {
        // Twelve significant digits remove float noise such as 0.30000000000000004.
        let digits = (11 - a.log10().floor() as i32).clamp(0, 16) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{v:e}")
    }
}

/// Transforms a value into plot coordinates.
fn to_plot(scale: Scale, v: f64) -> f64 {
    match scale {
        Scale::Linear => v,
        Scale::Log => v.log10(),
    }
}

/// Extent of the data of one axis in plot coordinates, and whether a zero baseline is drawn.
struct Extent {
    min: f64,
    max: f64,
}

/// How a fitted linear range relates to its data.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Fit {
    /// Exactly the data extent: curves start and end on the frame.
    Exact,
    /// A 3 % margin on each side (x axes with markers or bars, so none is cut by the frame).
    Margin,
    /// A 3 % margin, then outward to the next labelled tick (y axes): the frame ends on ticks.
    Ticks,
}

/// Fits a range to data extent `[min, max]` (plot coordinates).
///
/// Linear: include zero if asked, then as `fit` says; with [`Fit::Ticks`] a zero end (a bar or
/// stem baseline, `include_zero`, or data ending at zero) is not padded past. Log: whole decades
/// around the data.
pub(super) fn fit_range(
    scale: Scale,
    extent: (f64, f64),
    include_zero: bool,
    fit: Fit,
) -> (f64, f64) {
    let (mut min, mut max) = extent;
    match scale {
        Scale::Log => {
            let low = min.floor();
            let mut high = max.ceil();
            if high <= low {
                high = low + 1.0;
            }
            (low, high)
        }
        Scale::Linear => {
            if include_zero {
                min = min.min(0.0);
                max = max.max(0.0);
            }
            if max - min <= 1e-12 * max.abs().max(min.abs()) {
                let d = if max.abs() > 0.0 {
                    0.1 * max.abs()
                } else {
                    1.0
                };
                min -= d;
                max += d;
            }
            if fit == Fit::Exact {
                return (min, max);
            }
            let p = 0.03 * (max - min);
            // On a value axis a zero end stays: a non-negative quantity gets no negative ticks.
            let keep_zero = fit == Fit::Ticks;
            let mut low = if keep_zero && min == 0.0 {
                0.0
            } else {
                min - p
            };
            let mut high = if keep_zero && max == 0.0 {
                0.0
            } else {
                max + p
            };
            if fit == Fit::Ticks {
                // Rounding widens the range, which can coarsen the tick step: repeat until the
                // ends sit on the ticks of the final range.
                for _ in 0..4 {
                    let step = tick_step(low, high, TICK_LABELS);
                    let l = (low / step + 1e-9).floor() * step + 0.0;
                    let h = (high / step - 1e-9).ceil() * step + 0.0;
                    if l == low && h == high {
                        break;
                    }
                    (low, high) = (l, h);
                }
            }
            (low, high)
        }
    }
}

/// The x positions of bars, by series index: bars of different series at equal x sit side by
/// side within 80 % of the smallest x spacing.
struct BarGroups {
    /// Indices of bar series, in order.
    members: Vec<usize>,
    /// Total group width in x units (linear x only).
    width: f64,
}

impl BarGroups {
    fn new(fig: &Figure) -> Self {
        let members: Vec<usize> = (0..fig.series.len())
            .filter(|&i| fig.series[i].kind == SeriesKind::Bars)
            .collect();
        let mut xs: Vec<f64> = members
            .iter()
            .flat_map(|&i| {
                fig.series[i]
                    .points
                    .iter()
                    .map(|p| to_plot(fig.x.scale, p.0))
            })
            .collect();
        xs.sort_by(f64::total_cmp);
        xs.dedup();
        let spacing = xs
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min);
        let spacing = if spacing.is_finite() { spacing } else { 1.0 };
        BarGroups {
            members,
            width: 0.8 * spacing,
        }
    }

    /// The x interval (plot coordinates) of the bar of series `series` at `x`.
    fn interval(&self, series: usize, x: f64) -> (f64, f64) {
        let k = self.members.iter().position(|&m| m == series).unwrap_or(0);
        let n = self.members.len().max(1) as f64;
        let w = self.width / n;
        let left = x - self.width / 2.0 + k as f64 * w;
        (left, left + w)
    }
}

/// Everything needed to draw: both axes, label area sizes, resolved styles.
struct Layout {
    x: AxisLayout,
    y: AxisLayout,
    y_area: u32,
    x_area: u32,
    /// Right margin: room for half of the last x tick label, which is centred on the frame, and
    /// for the legend where it goes beside the plot.
    right_margin: u32,
    /// Where the legend goes: a corner, beside the plot ([`LegendPosition::Right`]), or hidden.
    legend: LegendPosition,
}

/// Label area sizes (left, bottom) and the right margin, from the tick label widths.
fn label_areas(x: &AxisLayout, y: &AxisLayout) -> (u32, u32, u32) {
    let y_area = 12.0 + y.max_label_width() + 8.0 + 1.3 * TITLE_PX;
    let x_area = 10.0 + 1.2 * TICK_PX + 8.0 + 1.3 * TITLE_PX;
    let last = x
        .labels
        .iter()
        .filter(|(t, _)| (t - x.high).abs() <= 1e-9 * (x.high - x.low))
        .map(|(_, s)| text_width_px(s, TICK_PX))
        .fold(0.0, f64::max);
    // Half the label is centred past the frame; the width is an estimate (no font metrics) and
    // Chromium's DejaVu Sans draws digits wider than it, so leave a third more and a few pixels.
    let right = (0.65 * last + 8.0).max(f64::from(MARGIN));
    (
        y_area.ceil() as u32,
        x_area.ceil() as u32,
        right.ceil() as u32,
    )
}

/// Data extents in plot coordinates over all series and bands.
fn extents(fig: &Figure, bars: &BarGroups) -> (Extent, Extent, bool) {
    let (sx, sy) = (fig.x.scale, fig.y.scale);
    let mut x = Extent {
        min: f64::INFINITY,
        max: f64::NEG_INFINITY,
    };
    let mut y = Extent {
        min: f64::INFINITY,
        max: f64::NEG_INFINITY,
    };
    let grow = |e: &mut Extent, v: f64| {
        e.min = e.min.min(v);
        e.max = e.max.max(v);
    };
    let mut baseline = false;
    for (i, s) in fig.series.iter().enumerate() {
        baseline |= s.kind.has_baseline();
        for &(px, py) in &s.points {
            let (px, py) = (to_plot(sx, px), to_plot(sy, py));
            if s.kind == SeriesKind::Bars {
                let (l, r) = bars.interval(i, px);
                grow(&mut x, l);
                grow(&mut x, r);
            } else {
                grow(&mut x, px);
            }
            grow(&mut y, py);
        }
    }
    for b in &fig.bands {
        for p in &b.points {
            grow(&mut x, to_plot(sx, p.x));
            grow(&mut y, to_plot(sy, p.low));
            grow(&mut y, to_plot(sy, p.high));
        }
    }
    (x, y, baseline)
}

impl Layout {
    fn new(fig: &Figure) -> Self {
        let bars = BarGroups::new(fig);
        let (ex, ey, baseline) = extents(fig, &bars);
        let sparse = fig
            .series
            .iter()
            .any(|s| s.kind.draws_markers() || s.kind == SeriesKind::Bars);
        let equal = fig.aspect == Aspect::Equal;
        let x_fit = if fig.x.pad.unwrap_or(sparse) {
            Fit::Margin
        } else {
            Fit::Exact
        };
        let y_fit = if fig.y.pad.unwrap_or(true) {
            Fit::Ticks
        } else {
            Fit::Exact
        };
        let fixed = |axis: &super::figure::Axis| {
            axis.range
                .map(|(l, h)| (to_plot(axis.scale, l), to_plot(axis.scale, h)))
        };
        let y_zero = fig.y.include_zero || (baseline && fig.y.scale == Scale::Linear);
        let (mut xr, mut yr) = if equal {
            // Geometry: a plain 5 % margin, then widened to the plot's aspect below.
            let m = 0.05 * (ex.max - ex.min).max(ey.max - ey.min).max(1e-12);
            (
                fixed(&fig.x).unwrap_or((ex.min - m, ex.max + m)),
                fixed(&fig.y).unwrap_or((ey.min - m, ey.max + m)),
            )
        } else {
            (
                fixed(&fig.x).unwrap_or_else(|| {
                    fit_range(fig.x.scale, (ex.min, ex.max), fig.x.include_zero, x_fit)
                }),
                fixed(&fig.y)
                    .unwrap_or_else(|| fit_range(fig.y.scale, (ey.min, ey.max), y_zero, y_fit)),
            )
        };
        let base = (xr, yr);
        let mut layout = Layout::with_ranges(fig, xr, yr);
        if equal {
            // Widen the shorter direction so one unit spans equal pixels; the label areas
            // depend on the labels of the widened range, so iterate to a fixed point.
            for _ in 0..4 {
                let (w, h) = layout.plot_pixels(fig);
                (xr, yr) = equalize(base.0, base.1, w, h);
                let next = Layout::with_ranges(fig, xr, yr);
                let stable = next.y_area == layout.y_area && next.x_area == layout.x_area;
                layout = next;
                if stable {
                    break;
                }
            }
        }
        layout.place_legend(fig, equal)
    }

    fn with_ranges(fig: &Figure, xr: (f64, f64), yr: (f64, f64)) -> Self {
        let x = AxisLayout::new(fig.x.scale, xr.0, xr.1, fig.x.integer_ticks);
        let y = AxisLayout::new(fig.y.scale, yr.0, yr.1, fig.y.integer_ticks);
        let (y_area, x_area, right_margin) = label_areas(&x, &y);
        Layout {
            x,
            y,
            y_area,
            x_area,
            right_margin,
            legend: fig.legend,
        }
    }

    /// Places the legend: `Auto` takes the corner whose box covers no data; where every corner
    /// covers some, the legend goes beside the plot, which then narrows (not for equal-aspect
    /// figures, whose ranges were fitted to the plot's pixels: they keep the best corner).
    fn place_legend(mut self, fig: &Figure, equal: bool) -> Self {
        let (styles, band_colors) = resolve(fig);
        let entries = legend_entries(fig, &styles, &band_colors);
        if entries.is_empty() {
            self.legend = LegendPosition::Hidden;
            return self;
        }
        let (w, h) = legend_size(&entries);
        if fig.legend == LegendPosition::Auto {
            let (pw, ph) = self.plot_pixels(fig);
            let (corner, covered) =
                auto_legend_corner(fig, &self, f64::from(w + 8) / pw, f64::from(h + 8) / ph);
            self.legend = if covered > 0 && !equal {
                LegendPosition::Right
            } else {
                corner
            };
        }
        if self.legend == LegendPosition::Right {
            self.right_margin = self.right_margin.max(MARGIN) + LEGEND_BESIDE_GAP + w as u32;
        }
        self
    }

    /// Size of the plotting area in pixels.
    fn plot_pixels(&self, fig: &Figure) -> (f64, f64) {
        let w = fig
            .size
            .0
            .saturating_sub(MARGIN + self.right_margin + self.y_area);
        let h = fig
            .size
            .1
            .saturating_sub(MARGIN + top_margin(fig) + self.x_area);
        (f64::from(w.max(1)), f64::from(h.max(1)))
    }
}

/// The margin above the frame: room for the labels of the x axis's marks when it has some.
fn top_margin(fig: &Figure) -> u32 {
    if fig.x.marks.is_none() {
        MARGIN
    } else {
        MARGIN + TICK_PX as u32 + 6
    }
}

/// Widens one of two ranges about its centre so that units per pixel agree.
fn equalize(xr: (f64, f64), yr: (f64, f64), w: f64, h: f64) -> ((f64, f64), (f64, f64)) {
    let sx = (xr.1 - xr.0) / w;
    let sy = (yr.1 - yr.0) / h;
    let s = sx.max(sy);
    let widen = |r: (f64, f64), px: f64| {
        let c = 0.5 * (r.0 + r.1);
        (c - 0.5 * s * px, c + 0.5 * s * px)
    };
    (widen(xr, w), widen(yr, h))
}

/// The clip rectangle in plot coordinates.
#[derive(Clone, Copy)]
struct Clip {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
}

impl Clip {
    fn contains(&self, (x, y): (f64, f64)) -> bool {
        let tx = 1e-9 * (self.x1 - self.x0);
        let ty = 1e-9 * (self.y1 - self.y0);
        x >= self.x0 - tx && x <= self.x1 + tx && y >= self.y0 - ty && y <= self.y1 + ty
    }

    /// Liang–Barsky: the visible part of segment a–b, if any.
    fn segment(&self, a: (f64, f64), b: (f64, f64)) -> Option<((f64, f64), (f64, f64))> {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let mut t0 = 0.0f64;
        let mut t1 = 1.0f64;
        for (p, q) in [
            (-dx, a.0 - self.x0),
            (dx, self.x1 - a.0),
            (-dy, a.1 - self.y0),
            (dy, self.y1 - a.1),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
            }
        }
        (t0 <= t1).then_some((
            (a.0 + t0 * dx, a.1 + t0 * dy),
            (a.0 + t1 * dx, a.1 + t1 * dy),
        ))
    }

    /// A polyline cut into its visible runs.
    fn polyline(&self, points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
        let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
        let mut current: Vec<(f64, f64)> = Vec::new();
        for w in points.windows(2) {
            match self.segment(w[0], w[1]) {
                Some((a, b)) => {
                    if current.last() != Some(&a) {
                        if current.len() >= 2 {
                            runs.push(std::mem::take(&mut current));
                        }
                        current.clear();
                        current.push(a);
                    }
                    current.push(b);
                }
                None => {
                    if current.len() >= 2 {
                        runs.push(std::mem::take(&mut current));
                    }
                    current.clear();
                }
            }
        }
        if current.len() >= 2 {
            runs.push(current);
        }
        runs
    }

    /// Sutherland–Hodgman: a polygon clipped to the rectangle.
    fn polygon(&self, poly: &[(f64, f64)]) -> Vec<(f64, f64)> {
        type Edge = (
            fn(&Clip, (f64, f64)) -> bool,
            fn(&Clip, (f64, f64), (f64, f64)) -> (f64, f64),
        );
        fn lerp_x(a: (f64, f64), b: (f64, f64), x: f64) -> (f64, f64) {
            (x, a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0))
        }
        fn lerp_y(a: (f64, f64), b: (f64, f64), y: f64) -> (f64, f64) {
            (a.0 + (b.0 - a.0) * (y - a.1) / (b.1 - a.1), y)
        }
        let edges: [Edge; 4] = [
            (|c, p| p.0 >= c.x0, |c, a, b| lerp_x(a, b, c.x0)),
            (|c, p| p.0 <= c.x1, |c, a, b| lerp_x(a, b, c.x1)),
            (|c, p| p.1 >= c.y0, |c, a, b| lerp_y(a, b, c.y0)),
            (|c, p| p.1 <= c.y1, |c, a, b| lerp_y(a, b, c.y1)),
        ];
        let mut out = poly.to_vec();
        for (inside, cut) in edges {
            let input = std::mem::take(&mut out);
            for (i, &cur) in input.iter().enumerate() {
                let prev = input[(i + input.len() - 1) % input.len()];
                match (inside(self, prev), inside(self, cur)) {
                    (true, true) => out.push(cur),
                    (true, false) => out.push(cut(self, prev, cur)),
                    (false, true) => {
                        out.push(cut(self, prev, cur));
                        out.push(cur);
                    }
                    (false, false) => {}
                }
            }
        }
        out
    }
}

type Segment = ((f64, f64), (f64, f64));

/// Joins segments that share end points into polylines, so that a mesh of n edges becomes a
/// few long `<polyline>`s rather than n of them (about 10× less SVG for a structured mesh).
/// At a node where several segments continue, the straightest continuation is taken; ties go
/// to the earlier segment, so the output is deterministic. End points must match exactly,
/// which element edges sharing a node do.
fn chain_segments(segs: &[Segment]) -> Vec<Vec<(f64, f64)>> {
    use std::collections::HashMap;
    let key = |p: (f64, f64)| ((p.0 + 0.0).to_bits(), (p.1 + 0.0).to_bits());
    let mut at: HashMap<(u64, u64), Vec<usize>> = HashMap::new();
    for (i, &(a, b)) in segs.iter().enumerate() {
        at.entry(key(a)).or_default().push(i);
        at.entry(key(b)).or_default().push(i);
    }
    let unit = |v: (f64, f64)| {
        let n = v.0.hypot(v.1);
        if n > 0.0 {
            (v.0 / n, v.1 / n)
        } else {
            (0.0, 0.0)
        }
    };
    // The unused segment at the path's tip that continues it straightest, and its far end.
    let next = |path: &[(f64, f64)], used: &[bool]| -> Option<(usize, (f64, f64))> {
        let tip = path[path.len() - 1];
        let prev = path[path.len() - 2];
        let d = unit((tip.0 - prev.0, tip.1 - prev.1));
        let mut best: Option<(usize, (f64, f64), f64)> = None;
        for &j in at.get(&key(tip))? {
            if used[j] {
                continue;
            }
            let (a, b) = segs[j];
            let far = if key(a) == key(tip) { b } else { a };
            let e = unit((far.0 - tip.0, far.1 - tip.1));
            let straightness = d.0 * e.0 + d.1 * e.1;
            if best.is_none_or(|b| straightness > b.2) {
                best = Some((j, far, straightness));
            }
        }
        best.map(|(j, far, _)| (j, far))
    };
    let mut used = vec![false; segs.len()];
    let mut paths = Vec::new();
    for i in 0..segs.len() {
        if used[i] {
            continue;
        }
        used[i] = true;
        let (a, b) = segs[i];
        let mut forward = vec![a, b];
        while let Some((j, far)) = next(&forward, &used) {
            used[j] = true;
            forward.push(far);
        }
        let mut backward = vec![b, a];
        while let Some((j, far)) = next(&backward, &used) {
            used[j] = true;
            backward.push(far);
        }
        // backward is [b, a, earlier …]: the path is earlier … reversed, then a, b, later ….
        let mut path: Vec<(f64, f64)> = backward[2..].iter().rev().copied().collect();
        path.extend(forward);
        paths.push(path);
    }
    paths
}

/// Resolved style of one series: colour and marker from the cycles when not given.
struct Resolved {
    color: RGBColor,
    marker: Marker,
}

/// The series' and bands' colours (and the series' markers) as drawn ([`Figure::resolved`]).
fn resolve(fig: &Figure) -> (Vec<Resolved>, Vec<RGBColor>) {
    let series = fig
        .resolved()
        .into_iter()
        .map(|look| Resolved {
            color: color(look.color),
            marker: look.marker,
        })
        .collect();
    let bands = fig.band_colors().into_iter().map(color).collect();
    (series, bands)
}

const MARKER_PX: i32 = 4;

/// What a [`Glyph`] draws.
#[derive(Clone, Copy)]
enum GlyphShape {
    /// A data marker centred on the point.
    Marker(Marker),
    /// A legend sample of a series, starting at the point and 22 px long.
    Legend(SeriesKind, Dash, Marker),
}

/// A marker or legend sample drawn directly on the backend: one element type for all shapes,
/// so a series of markers and the legend closure need no boxed elements.
struct Glyph<C> {
    at: C,
    shape: GlyphShape,
    color: RGBColor,
    width: u32,
}

impl<'a, C> plotters::element::PointCollection<'a, C> for &'a Glyph<C> {
    type Point = &'a C;
    type IntoIter = std::iter::Once<&'a C>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

fn draw_marker<DB: DrawingBackend>(
    backend: &mut DB,
    (x, y): (i32, i32),
    marker: Marker,
    c: RGBColor,
) -> Result<(), plotters_backend::DrawingErrorKind<DB::ErrorType>> {
    let r = MARKER_PX;
    let fill = c.filled();
    match marker {
        Marker::Circle => backend.draw_circle((x, y), r as u32, &fill, true),
        Marker::Square => {
            backend.draw_rect((x - r + 1, y - r + 1), (x + r - 1, y + r - 1), &fill, true)
        }
        Marker::Triangle => {
            let h = r + 1;
            backend.fill_polygon([(x, y - h), (x - h, y + h - 1), (x + h, y + h - 1)], &fill)
        }
        Marker::Cross => {
            let line = c.stroke_width(2);
            backend.draw_line((x - r, y - r), (x + r, y + r), &line)?;
            backend.draw_line((x - r, y + r), (x + r, y - r), &line)
        }
        Marker::Diamond => {
            let h = r + 1;
            backend.fill_polygon([(x, y - h), (x - h, y), (x, y + h), (x + h, y)], &fill)
        }
        Marker::Plus => {
            let line = c.stroke_width(2);
            let h = r + 1;
            backend.draw_line((x - h, y), (x + h, y), &line)?;
            backend.draw_line((x, y - h), (x, y + h), &line)
        }
        Marker::Ring => backend.draw_circle((x, y), (r - 1) as u32, &c.stroke_width(1), false),
    }
}

impl<C, DB: DrawingBackend> Drawable<DB> for Glyph<C> {
    fn draw<I: Iterator<Item = (i32, i32)>>(
        &self,
        mut pos: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> Result<(), plotters_backend::DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = pos.next() else {
            return Ok(());
        };
        let c = self.color;
        let line = c.stroke_width(self.width);
        match self.shape {
            GlyphShape::Marker(m) => draw_marker(backend, (x, y), m, c),
            GlyphShape::Legend(kind, dash, marker) => match kind {
                SeriesKind::Line | SeriesKind::Segments => {
                    for &(a, b) in dash_pieces(dash) {
                        backend.draw_line((x + a, y), (x + b, y), &line)?;
                    }
                    Ok(())
                }
                // A dashed or dotted line with its marker at the right end, where it does not
                // fill the gaps that tell the dash.
                SeriesKind::LineMarkers if dash != Dash::Solid => {
                    let pieces: &[(i32, i32)] = match dash {
                        Dash::Dotted => &[(0, 2), (5, 7), (10, 12)],
                        _ => &[(0, 5), (9, 14)],
                    };
                    for &(a, b) in pieces {
                        backend.draw_line((x + a, y), (x + b, y), &line)?;
                    }
                    draw_marker(backend, (x + 18, y), marker, c)
                }
                SeriesKind::LineMarkers => {
                    backend.draw_line((x, y), (x + 22, y), &line)?;
                    draw_marker(backend, (x + 11, y), marker, c)
                }
                SeriesKind::Markers => draw_marker(backend, (x + 11, y), marker, c),
                SeriesKind::Stems => {
                    backend.draw_line((x + 11, y + 6), (x + 11, y - 2), &c.stroke_width(1))?;
                    draw_marker(backend, (x + 11, y - 2), marker, c)
                }
                // Bars: filled, hollow (dashed) or hatched (dotted); see `draw_series`.
                SeriesKind::Bars if dash == Dash::Dotted => {
                    hatched_rect(backend, (x + 4, y - 6), (x + 18, y + 6), c)
                }
                SeriesKind::Bars if dash == Dash::Dashed => {
                    backend.draw_rect((x + 4, y - 6), (x + 18, y + 6), &c.stroke_width(2), false)
                }
                SeriesKind::Bars | SeriesKind::Cells => {
                    backend.draw_rect((x + 4, y - 6), (x + 18, y + 6), &c.filled(), true)
                }
            },
        }
    }
}

/// Spacing of the hatching of a hatched bar, in pixels along x.
const HATCH_PX: i32 = 5;

/// A bar outlined and hatched with thin "/" lines, between two corners in pixels.
fn hatched_rect<DB: DrawingBackend>(
    backend: &mut DB,
    a: (i32, i32),
    b: (i32, i32),
    c: RGBColor,
) -> Result<(), plotters_backend::DrawingErrorKind<DB::ErrorType>> {
    let (x0, x1) = (a.0.min(b.0), a.0.max(b.0));
    let (y0, y1) = (a.1.min(b.1), a.1.max(b.1));
    // The lines x + y = k that cross the box, each drawn between the box's edges.
    let thin = c.stroke_width(1);
    let mut k = x0 + y0 + HATCH_PX;
    while k < x1 + y1 {
        let (xa, xb) = (x0.max(k - y1), x1.min(k - y0));
        backend.draw_line((xa, k - xa), (xb, k - xb), &thin)?;
        k += HATCH_PX;
    }
    backend.draw_rect((x0, y0), (x1, y1), &c.stroke_width(2), false)
}

/// A hatched bar between two corners in plot coordinates (a dotted bar series).
struct HatchedBar {
    corners: [(f64, f64); 2],
    color: RGBColor,
}

impl<'a> plotters::element::PointCollection<'a, (f64, f64)> for &'a HatchedBar {
    type Point = &'a (f64, f64);
    type IntoIter = std::slice::Iter<'a, (f64, f64)>;
    fn point_iter(self) -> Self::IntoIter {
        self.corners.iter()
    }
}

impl<DB: DrawingBackend> Drawable<DB> for HatchedBar {
    fn draw<I: Iterator<Item = (i32, i32)>>(
        &self,
        mut pos: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> Result<(), plotters_backend::DrawingErrorKind<DB::ErrorType>> {
        match (pos.next(), pos.next()) {
            (Some(a), Some(b)) => hatched_rect(backend, a, b, self.color),
            _ => Ok(()),
        }
    }
}

/// The drawn pieces (from, to px) of a 22 px legend sample of a line in `dash`.
fn dash_pieces(dash: Dash) -> &'static [(i32, i32)] {
    match dash {
        Dash::Solid => &[(0, 22)],
        Dash::Dashed => &[(0, 8), (13, 22)],
        Dash::Dotted => &[(0, 3), (7, 10), (14, 17), (20, 22)],
    }
}

fn marker_glyph(at: (f64, f64), marker: Marker, color: RGBColor) -> Glyph<(f64, f64)> {
    Glyph {
        at,
        shape: GlyphShape::Marker(marker),
        color,
        width: 1,
    }
}

/// The corner with the fewest data points under a legend box of the given fractional size, and
/// how many it covers.
fn auto_legend_corner(fig: &Figure, l: &Layout, box_w: f64, box_h: f64) -> (LegendPosition, usize) {
    let (sx, sy) = (fig.x.scale, fig.y.scale);
    let norm = |(x, y): (f64, f64)| {
        (
            (to_plot(sx, x) - l.x.low) / (l.x.high - l.x.low),
            (to_plot(sy, y) - l.y.low) / (l.y.high - l.y.low),
        )
    };
    // Sample lines densely so a line crossing a corner counts even between its points.
    let mut samples: Vec<(f64, f64)> = Vec::new();
    for s in &fig.series {
        let pts: Vec<(f64, f64)> = s.points.iter().map(|&p| norm(p)).collect();
        match s.kind {
            SeriesKind::Line | SeriesKind::LineMarkers => {
                for w in pts.windows(2) {
                    for k in 0..8 {
                        let t = f64::from(k) / 8.0;
                        samples.push((
                            w[0].0 + t * (w[1].0 - w[0].0),
                            w[0].1 + t * (w[1].1 - w[0].1),
                        ));
                    }
                }
                samples.extend(pts.last());
            }
            SeriesKind::Bars | SeriesKind::Stems => {
                for &(x, y) in &pts {
                    for k in 0..=8 {
                        samples.push((x, y * f64::from(k) / 8.0));
                    }
                }
            }
            _ => samples.extend(pts),
        }
    }
    for b in &fig.bands {
        for p in &b.points {
            samples.push(norm((p.x, p.low)));
            samples.push(norm((p.x, p.high)));
        }
    }
    let corners = [
        (LegendPosition::UpperRight, 1.0 - box_w, 1.0 - box_h),
        (LegendPosition::UpperLeft, 0.0, 1.0 - box_h),
        (LegendPosition::LowerRight, 1.0 - box_w, 0.0),
        (LegendPosition::LowerLeft, 0.0, 0.0),
    ];
    let count = |x0: f64, y0: f64| {
        samples
            .iter()
            .filter(|&&(x, y)| x >= x0 && x <= x0 + box_w && y >= y0 && y <= y0 + box_h)
            .count()
    };
    corners
        .iter()
        .map(|&(corner, x0, y0)| (corner, count(x0, y0)))
        .min_by_key(|&(_, n)| n)
        .unwrap_or((LegendPosition::UpperRight, 0))
}

type Chart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;
type DrawResult<T> = Result<T, DrawingAreaErrorKind<std::io::Error>>;

impl Figure {
    /// The figure as a standalone SVG document (`<svg>` root with width, height and viewBox,
    /// an accessible `<title>`, text in `font-family="sans-serif"`).
    pub fn to_svg(&self) -> Result<String, FigureError> {
        self.validate()?;
        let layout = Layout::new(self);
        let mut out = String::new();
        draw(self, &layout, &mut out).map_err(|e| FigureError::Draw {
            figure: self.id.clone(),
            message: e.to_string(),
        })?;
        Ok(with_title(out, &self.title))
    }
}

/// Inserts `<title>` as the first child of the root element.
fn with_title(svg: String, title: &str) -> String {
    let Some(end) = svg.find('>') else { return svg };
    let escaped = title
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;");
    format!(
        "{}\n<title>{escaped}</title>{}",
        &svg[..=end],
        &svg[end + 1..]
    )
}

fn draw(fig: &Figure, l: &Layout, out: &mut String) -> DrawResult<()> {
    // SAFETY of lifetimes: the backend borrows `out` only inside this function.
    let root = SVGBackend::with_string(out, fig.size).into_drawing_area();
    root.fill(&WHITE)?;
    draw_chart(fig, l, &root)?;
    root.present()?;
    Ok(())
}

fn draw_chart(
    fig: &Figure,
    l: &Layout,
    root: &DrawingArea<SVGBackend<'_>, Shift>,
) -> DrawResult<()> {
    let mut chart: Chart = ChartBuilder::on(root)
        .margin(MARGIN)
        .margin_top(top_margin(fig))
        .margin_right(l.right_margin)
        .x_label_area_size(l.x_area)
        .y_label_area_size(l.y_area)
        .build_cartesian_2d(l.x.low..l.x.high, l.y.low..l.y.high)?;
    let x_fmt = |v: &f64| l.x.label_of(*v);
    let y_fmt = |v: &f64| l.y.label_of(*v);
    let grid = RGBColor(0, 0, 0).mix(0.13);
    chart
        .configure_mesh()
        .x_labels(l.x.n_labels)
        .y_labels(l.y.n_labels)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .max_light_lines(0)
        .bold_line_style(grid.stroke_width(1))
        .axis_style(BLACK.stroke_width(1))
        .label_style(font(TICK_PX))
        .axis_desc_style(font(TITLE_PX))
        .x_desc(fig.x.title())
        .y_desc(fig.y.title())
        .set_all_tick_mark_size(4)
        .draw()?;
    let clip = Clip {
        x0: l.x.low,
        x1: l.x.high,
        y0: l.y.low,
        y1: l.y.high,
    };
    draw_log_minor_grid(&mut chart, l, clip)?;

    let (styles, band_colors) = resolve(fig);
    for (b, c) in fig.bands.iter().zip(&band_colors) {
        draw_band(&mut chart, fig, b, *c, clip)?;
    }
    let bars = BarGroups::new(fig);
    for (i, (s, st)) in fig.series.iter().zip(&styles).enumerate() {
        draw_series(&mut chart, fig, i, s, st, &bars, clip)?;
    }

    // The frame: top and right edges close the box the axes open.
    chart.draw_series(std::iter::once(PathElement::new(
        vec![
            (clip.x0, clip.y0),
            (clip.x0, clip.y1),
            (clip.x1, clip.y1),
            (clip.x1, clip.y0),
        ],
        BLACK.stroke_width(1),
    )))?;
    draw_x_marks(&chart, root, fig, l)?;

    if l.legend != LegendPosition::Hidden {
        let entries = legend_entries(fig, &styles, &band_colors);
        let plot = chart.plotting_area().strip_coord_spec();
        if l.legend == LegendPosition::Right {
            // Beside the frame, level with its top, in the root's pixels.
            let (px, py) = plot.get_base_pixel();
            let x0 = px + plot.dim_in_pixel().0 as i32 + LEGEND_BESIDE_GAP as i32;
            draw_legend_box(root, (x0, py), &entries)?;
        } else {
            draw_legend(&plot, l.legend, &entries)?;
        }
    }
    Ok(())
}

/// One legend row: its sample glyph (or a band swatch) and its text.
struct LegendEntry {
    name: String,
    glyph: Option<GlyphShape>,
    color: RGBColor,
    width: u32,
}

fn legend_entries(fig: &Figure, styles: &[Resolved], band_colors: &[RGBColor]) -> Vec<LegendEntry> {
    let bands = fig
        .bands
        .iter()
        .zip(band_colors)
        .filter(|(b, _)| !b.name.is_empty())
        .map(|(b, &color)| LegendEntry {
            name: b.name.clone(),
            glyph: None,
            color,
            width: 1,
        });
    let series = fig
        .series
        .iter()
        .zip(styles)
        .filter(|(s, _)| !s.name.is_empty() && !s.points.is_empty())
        .map(|(s, st)| LegendEntry {
            name: s.name.clone(),
            glyph: Some(GlyphShape::Legend(s.kind, s.dash, st.marker)),
            color: st.color,
            width: s.width,
        });
    bands.chain(series).collect()
}

/// Estimated advance of `text` in a sans-serif face at `px`, from per-character classes
/// (plotters has no font metrics without a font library; its own estimate of 0.7 em per
/// character at the unscaled size is too narrow for capitals and too wide for digits).
pub(super) fn text_width_px(text: &str, px: f64) -> f64 {
    let em: f64 = text
        .chars()
        .map(|c| match c {
            'i' | 'j' | 'l' | '.' | ',' | ':' | ';' | '\'' | '|' | '!' | ' ' => 0.3,
            'f' | 't' | 'r' | '(' | ')' | '[' | ']' | '-' | '/' => 0.4,
            'm' | 'w' | 'M' | 'W' | '%' | '—' => 0.9,
            c if c.is_ascii_uppercase() => 0.72,
            _ => 0.6,
        })
        .sum();
    em * px
}

const LEGEND_PAD: i32 = 8;
const LEGEND_GLYPH: i32 = 22;
const LEGEND_GAP: i32 = 7;
/// Pixels between the frame and a legend beside it.
const LEGEND_BESIDE_GAP: u32 = 12;
const LEGEND_ROW: f64 = 1.55 * LEGEND_PX;

/// Legend box size in pixels.
fn legend_size(entries: &[LegendEntry]) -> (i32, i32) {
    let text = entries
        .iter()
        .map(|e| text_width_px(&e.name, LEGEND_PX))
        .fold(0.0, f64::max);
    let w = 2 * LEGEND_PAD + LEGEND_GLYPH + LEGEND_GAP + text.ceil() as i32;
    let h = LEGEND_PAD + (entries.len() as f64 * LEGEND_ROW).ceil() as i32 + 4;
    (w, h)
}

/// The legend in corner `pos` of the plotting area `area`.
fn draw_legend(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    pos: LegendPosition,
    entries: &[LegendEntry],
) -> DrawResult<()> {
    let (pw, ph) = area.dim_in_pixel();
    let (w, h) = legend_size(entries);
    let inset = 6;
    let (pw, ph) = (pw as i32, ph as i32);
    let at = match pos {
        LegendPosition::UpperLeft => (inset, inset),
        LegendPosition::LowerLeft => (inset, ph - h - inset),
        LegendPosition::LowerRight => (pw - w - inset, ph - h - inset),
        _ => (pw - w - inset, inset),
    };
    draw_legend_box(area, at, entries)
}

/// The legend box with its upper left corner at `(x0, y0)` of `area`.
fn draw_legend_box(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    (x0, y0): (i32, i32),
    entries: &[LegendEntry],
) -> DrawResult<()> {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    let (w, h) = legend_size(entries);
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + w, y0 + h)],
        WHITE.mix(0.9).filled(),
    ))?;
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + w, y0 + h)],
        BLACK.mix(0.45).stroke_width(1),
    ))?;
    let style = font(LEGEND_PX).pos(Pos::new(HPos::Left, VPos::Center));
    for (i, e) in entries.iter().enumerate() {
        let y = y0 + LEGEND_PAD / 2 + 2 + ((i as f64 + 0.5) * LEGEND_ROW).round() as i32;
        let gx = x0 + LEGEND_PAD;
        match e.glyph {
            Some(shape) => area.draw(&Glyph {
                at: (gx, y),
                shape,
                color: e.color,
                width: e.width,
            })?,
            None => area.draw(&Rectangle::new(
                [(gx, y - 6), (gx + LEGEND_GLYPH, y + 6)],
                e.color.mix(0.25).filled(),
            ))?,
        }
        area.draw(&Text::new(
            e.name.clone(),
            (gx + LEGEND_GLYPH + LEGEND_GAP, y),
            style.clone(),
        ))?;
    }
    Ok(())
}

/// The x axis's marks: a tick down from the frame's top edge and its label above it, their
/// title left of the first.
fn draw_x_marks(
    chart: &Chart,
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    fig: &Figure,
    l: &Layout,
) -> DrawResult<()> {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    let Some(marks) = &fig.x.marks else {
        return Ok(());
    };
    let style = font(TICK_PX).pos(Pos::new(HPos::Center, VPos::Bottom));
    // The title right-aligned at the frame's top-left corner, over the y axis's labels.
    let (x0, y0) = chart.backend_coord(&(l.x.low, l.y.high));
    root.draw(&Text::new(
        marks.title.clone(),
        (x0 - 6, y0 - 3),
        font(TICK_PX).pos(Pos::new(HPos::Right, VPos::Bottom)),
    ))?;
    for (v, label) in &marks.at {
        let t = to_plot(l.x.scale, *v);
        if !(t >= l.x.low && t <= l.x.high) {
            continue;
        }
        let (px, py) = chart.backend_coord(&(t, l.y.high));
        root.draw(&PathElement::new(
            vec![(px, py), (px, py + 6)],
            BLACK.stroke_width(1),
        ))?;
        root.draw(&Text::new(label.clone(), (px, py - 3), style.clone()))?;
    }
    Ok(())
}

fn draw_log_minor_grid(chart: &mut Chart, l: &Layout, clip: Clip) -> DrawResult<()> {
    let minor = RGBColor(0, 0, 0).mix(0.06).stroke_width(1);
    let minors = |a: &AxisLayout| -> Vec<f64> {
        if a.scale != Scale::Log {
            return Vec::new();
        }
        let mut v = Vec::new();
        let mut d = a.low.floor();
        while d < a.high {
            for m in 2..=9 {
                let t = d + f64::from(m).log10();
                if t > a.low && t < a.high {
                    v.push(t);
                }
            }
            d += 1.0;
        }
        v
    };
    for t in minors(&l.x) {
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(t, clip.y0), (t, clip.y1)],
            minor,
        )))?;
    }
    for t in minors(&l.y) {
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(clip.x0, t), (clip.x1, t)],
            minor,
        )))?;
    }
    Ok(())
}

fn draw_band(chart: &mut Chart, fig: &Figure, b: &Band, c: RGBColor, clip: Clip) -> DrawResult<()> {
    let (sx, sy) = (fig.x.scale, fig.y.scale);
    let upper = b
        .points
        .iter()
        .map(|p| (to_plot(sx, p.x), to_plot(sy, p.high)));
    let lower = b
        .points
        .iter()
        .rev()
        .map(|p| (to_plot(sx, p.x), to_plot(sy, p.low)));
    let poly = clip.polygon(&upper.chain(lower).collect::<Vec<_>>());
    chart.draw_series(std::iter::once(Polygon::new(poly, c.mix(0.25).filled())))?;
    Ok(())
}

fn draw_series(
    chart: &mut Chart,
    fig: &Figure,
    index: usize,
    s: &Series,
    st: &Resolved,
    bars: &BarGroups,
    clip: Clip,
) -> DrawResult<()> {
    let (sx, sy) = (fig.x.scale, fig.y.scale);
    let pts: Vec<(f64, f64)> = s
        .points
        .iter()
        .map(|&(x, y)| (to_plot(sx, x), to_plot(sy, y)))
        .collect();
    let c = st.color;
    let line = c.stroke_width(s.width);
    // Bars and stems rise from zero, or from the bottom of a log axis.
    let base = if sy == Scale::Log { clip.y0 } else { 0.0 };
    let markers = |chart: &mut Chart| -> DrawResult<()> {
        let visible = pts.iter().copied().filter(|&p| clip.contains(p));
        chart.draw_series(visible.map(|p| marker_glyph(p, st.marker, c)))?;
        Ok(())
    };
    match s.kind {
        SeriesKind::Line | SeriesKind::LineMarkers => {
            for run in clip.polyline(&pts) {
                match s.dash {
                    Dash::Solid => chart.draw_series(LineSeries::new(run, line))?,
                    Dash::Dashed => chart.draw_series(DashedLineSeries::new(run, 8, 5, line))?,
                    Dash::Dotted => chart.draw_series(DashedLineSeries::new(run, 2, 4, line))?,
                };
            }
            if s.kind == SeriesKind::LineMarkers {
                markers(chart)?;
            }
        }
        SeriesKind::Markers => markers(chart)?,
        SeriesKind::Segments => {
            let segs: Vec<Segment> = pts
                .chunks_exact(2)
                .filter_map(|w| clip.segment(w[0], w[1]))
                .collect();
            let paths = chain_segments(&segs);
            chart.draw_series(paths.into_iter().map(|p| PathElement::new(p, line)))?;
        }
        SeriesKind::Bars => {
            let rects = pts.iter().filter_map(|&(x, y)| {
                let (l, r) = bars.interval(index, x);
                let (l, r) = (l.max(clip.x0), r.min(clip.x1));
                let (lo, hi) = if y >= base { (base, y) } else { (y, base) };
                let (lo, hi) = (lo.max(clip.y0), hi.min(clip.y1));
                (l < r && lo <= hi).then_some([(l, lo), (r, hi)])
            });
            // In a bar chart, where no line shows the dash, the dash is the fill: solid bars
            // are filled, dashed ones outlines, dotted ones hatched. Three patterns keep apart
            // series of one colour, or of one grey in print.
            match s.dash {
                Dash::Solid => chart.draw_series(rects.map(|r| Rectangle::new(r, c.filled())))?,
                Dash::Dashed => {
                    chart.draw_series(rects.map(|r| Rectangle::new(r, c.stroke_width(2))))?
                }
                Dash::Dotted => {
                    chart.draw_series(rects.map(|corners| HatchedBar { corners, color: c }))?
                }
            };
        }
        SeriesKind::Cells => {
            let cells = pts.chunks_exact(2).filter_map(|w| {
                let (l, r) = (w[0].0.min(w[1].0), w[0].0.max(w[1].0));
                let (lo, hi) = (w[0].1.min(w[1].1), w[0].1.max(w[1].1));
                let (l, r) = (l.max(clip.x0), r.min(clip.x1));
                let (lo, hi) = (lo.max(clip.y0), hi.min(clip.y1));
                (l < r && lo < hi).then_some([(l, lo), (r, hi)])
            });
            chart.draw_series(cells.map(|r| Rectangle::new(r, c.filled())))?;
        }
        SeriesKind::Stems => {
            let stems = pts
                .iter()
                .filter_map(|&(x, y)| clip.segment((x, base), (x, y)));
            let stroke = c.stroke_width(s.width.min(2));
            chart.draw_series(stems.map(|(a, b)| PathElement::new(vec![a, b], stroke)))?;
            markers(chart)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::figure::{Axis, Band, Series};
    use super::*;

    #[test]
    fn a_legend_that_would_cover_data_in_every_corner_goes_beside_the_plot() {
        let fig = |points: Vec<(f64, f64)>| {
            let axis = |name: &str| Axis::new(name, "m").range(0.0, 1.0);
            Figure::new("f", "t", axis("x"), axis("y"))
                .with_series(Series::line("a line with a long enough name", points))
        };
        // A diagonal leaves corners free: the legend stays inside.
        let diagonal = fig(vec![(0.02, 0.02), (0.98, 0.98)]);
        let inside = Layout::new(&diagonal);
        assert_ne!(inside.legend, LegendPosition::Right);
        // A zigzag through all four corners leaves none: beside the plot, which narrows.
        let zigzag = fig(vec![(0.02, 0.02), (0.02, 0.98), (0.98, 0.02), (0.98, 0.98)]);
        let beside = Layout::new(&zigzag);
        assert_eq!(beside.legend, LegendPosition::Right);
        assert!(beside.plot_pixels(&zigzag).0 < inside.plot_pixels(&diagonal).0 - 100.0);
        // Drawn right of the frame: the legend box starts past the plot's right edge.
        let svg = zigzag.to_svg().unwrap();
        let frame_right = f64::from(MARGIN + beside.y_area) + beside.plot_pixels(&zigzag).0;
        let box_x = svg
            .split("<rect")
            .filter_map(|r| {
                r.split("x=\"")
                    .nth(1)?
                    .split('"')
                    .next()?
                    .parse::<f64>()
                    .ok()
            })
            .fold(0.0, f64::max);
        assert!(box_x > frame_right, "{box_x} {frame_right}");
    }

    /// Marks in range are drawn with their labels above the frame, the one outside is not,
    /// and the plot gives up the labels' height.
    #[test]
    fn x_marks_in_range_are_labelled_above_the_frame() {
        let axis = |name: &str| Axis::new(name, "").range(0.0, 10.0);
        let plain = Figure::new("f", "t", axis("x"), axis("y"))
            .with_series(Series::line("a", vec![(0.0, 0.0), (10.0, 10.0)]));
        let at = vec![
            (2.5, "first".into()),
            (7.5, "second".into()),
            (12.0, "outside".into()),
        ];
        let marked = Figure {
            x: axis("x").marks("ratio", at),
            ..plain.clone()
        };
        let svg = marked.to_svg().unwrap();
        for label in ["ratio", "first", "second"] {
            assert!(svg.contains(&format!("\n{label}\n")), "{label} missing");
        }
        assert!(!svg.contains("outside"));
        let (l0, l1) = (Layout::new(&plain), Layout::new(&marked));
        assert_eq!(
            l1.plot_pixels(&marked).1,
            l0.plot_pixels(&plain).1 - f64::from(TICK_PX as u32 + 6)
        );
    }

    #[test]
    fn tick_labels_share_decimals_and_snap_negative_zero() {
        let labels = format_ticks(&[-0.5, -1e-17, 0.5, 1.0], Scale::Linear);
        let texts: Vec<&str> = labels.iter().map(|(_, s)| s.as_str()).collect();
        assert_eq!(texts, ["-0.5", "0.0", "0.5", "1.0"]);
        let big = format_ticks(&[0.0, 2e6, 4e6], Scale::Linear);
        assert_eq!(big[1].1, "2e6");
        let log = format_ticks(&[-2.0, 0.0, 3.0], Scale::Log);
        let texts: Vec<&str> = log.iter().map(|(_, s)| s.as_str()).collect();
        assert_eq!(texts, ["0.01", "1", "1000"]);
        assert_eq!(format_general(0.1 + 0.2), "0.3");
    }

    #[test]
    fn fitted_linear_range_covers_data_and_ends_on_ticks() {
        let (lo, hi) = fit_range(Scale::Linear, (0.13, 0.87), false, Fit::Ticks);
        assert!(lo <= 0.13 && hi >= 0.87);
        let step = tick_step(lo, hi, TICK_LABELS);
        assert!((lo / step - (lo / step).round()).abs() < 1e-9);
        // Also when rounding coarsens the step (0.2 .. 1.03 -> 0.2 .. 1.2 at step 0.2).
        let (lo2, hi2) = fit_range(Scale::Linear, (0.28, 1.0), false, Fit::Ticks);
        let step2 = tick_step(lo2, hi2, TICK_LABELS);
        assert!(
            (hi2 / step2 - (hi2 / step2).round()).abs() < 1e-9,
            "{lo2}..{hi2} step {step2}"
        );
        assert!((hi / step - (hi / step).round()).abs() < 1e-9);
        // A zero baseline is not padded below.
        assert_eq!(
            fit_range(Scale::Linear, (0.0, 7.0), true, Fit::Ticks).0,
            0.0
        );
        // A constant series still gets a non-empty range.
        let (lo, hi) = fit_range(Scale::Linear, (3.0, 3.0), false, Fit::Exact);
        assert!(lo < 3.0 && hi > 3.0);
        assert_eq!(
            fit_range(Scale::Log, (-1.3, 0.2), false, Fit::Ticks),
            (-2.0, 1.0)
        );
    }

    #[test]
    fn ticks_on_the_range_ends_are_labelled() {
        let a = AxisLayout::new(Scale::Linear, 0.2, 1.2, false);
        let texts: Vec<&str> = a.labels.iter().map(|(_, s)| s.as_str()).collect();
        assert_eq!(texts, ["0.2", "0.4", "0.6", "0.8", "1.0", "1.2"]);
    }

    #[test]
    fn integer_axis_ticks_only_on_integers() {
        let a = AxisLayout::new(Scale::Linear, 0.5, 3.5, true);
        assert!(!a.labels.is_empty());
        assert!(
            a.labels
                .iter()
                .all(|(t, s)| t.fract() == 0.0 && !s.contains('.'))
        );
    }

    #[test]
    fn clipping_keeps_only_the_visible_parts() {
        let c = Clip {
            x0: 0.0,
            x1: 1.0,
            y0: 0.0,
            y1: 1.0,
        };
        assert_eq!(
            c.segment((-1.0, 0.5), (2.0, 0.5)),
            Some(((0.0, 0.5), (1.0, 0.5)))
        );
        assert_eq!(c.segment((-1.0, 2.0), (-0.5, 3.0)), None);
        let runs = c.polyline(&[(0.2, 0.5), (0.5, 2.0), (0.8, 0.5)]);
        assert_eq!(runs.len(), 2);
        let poly = c.polygon(&[(-1.0, -1.0), (2.0, -1.0), (2.0, 2.0), (-1.0, 2.0)]);
        assert_eq!(poly.len(), 4);
        assert!(poly.iter().all(|&p| c.contains(p)));
    }

    #[test]
    fn chained_segments_cover_every_segment_once_and_go_straight_at_crossings() {
        // A 3 x 2 grid of unit squares: 17 edges.
        let mut segs = Vec::new();
        for i in 0..=3 {
            for j in 0..=2 {
                let (x, y) = (f64::from(i), f64::from(j));
                if i < 3 {
                    segs.push(((x, y), (x + 1.0, y)));
                }
                if j < 2 {
                    segs.push(((x, y), (x, y + 1.0)));
                }
            }
        }
        let paths = chain_segments(&segs);
        // The boundary as one loop (turning at corners, the only continuation there), and the
        // interior lines straight through the crossings: 1 + 1 + 2.
        assert_eq!(paths.len(), 4, "{paths:?}");
        assert!(paths.contains(&vec![(0.0, 1.0), (1.0, 1.0), (2.0, 1.0), (3.0, 1.0)]));
        let as_int = |p: (f64, f64)| (p.0 as i64, p.1 as i64);
        let ordered = |a, b| if a < b { (a, b) } else { (b, a) };
        let mut drawn: Vec<_> = paths
            .iter()
            .flat_map(|p| p.windows(2))
            .map(|w| ordered(as_int(w[0]), as_int(w[1])))
            .collect();
        let mut given: Vec<_> = segs
            .iter()
            .map(|&(a, b)| ordered(as_int(a), as_int(b)))
            .collect();
        drawn.sort();
        given.sort();
        assert_eq!(drawn, given);
    }

    #[test]
    fn equal_aspect_gives_equal_units_per_pixel() {
        let square = vec![(0.0, 0.0), (4.0, 0.0), (4.0, 1.0), (0.0, 1.0), (0.0, 0.0)];
        let fig = Figure::new("g", "G", Axis::new("x", "mm"), Axis::new("y", "mm"))
            .with_series(Series::line("outline", square))
            .aspect(Aspect::Equal);
        let l = Layout::new(&fig);
        let (w, h) = l.plot_pixels(&fig);
        let ux = (l.x.high - l.x.low) / w;
        let uy = (l.y.high - l.y.low) / h;
        assert!((ux / uy - 1.0).abs() < 1e-9, "{ux} vs {uy}");
        assert!(l.x.low < 0.0 && l.x.high > 4.0 && l.y.low < 0.0 && l.y.high > 1.0);
    }

    #[test]
    fn bars_are_filled_hollow_or_hatched_by_their_dash() {
        let chart = |dash: Dash| {
            Figure::new("b", "B", Axis::new("j", ""), Axis::new("k", ""))
                .with_series(Series::bars("a", vec![(1.0, 1.0), (2.0, 0.5)]).dash(dash))
                .to_svg()
                .unwrap()
        };
        let (filled, hollow, hatched) =
            (chart(Dash::Solid), chart(Dash::Dashed), chart(Dash::Dotted));
        let lines = |svg: &str| svg.matches("<line").count();
        // Hatching: a dozen or more thin lines per bar, in the plot and in the legend sample.
        assert!(
            lines(&hatched) >= lines(&hollow) + 30,
            "{}",
            lines(&hatched)
        );
        assert_eq!(lines(&filled), lines(&hollow));
        assert!(
            filled.matches("fill=\"#0072B2\"").count() > hollow.matches("fill=\"#0072B2\"").count()
        );
    }

    #[test]
    fn svg_holds_series_text_and_title() {
        let fig = Figure::new(
            "f",
            "A <title>",
            Axis::new("Speed", "rpm"),
            Axis::new("RMS", "µm").log(),
        )
        .with_series(Series::line_markers(
            "case A",
            vec![(1.0, 0.5), (2.0, 5.0), (3.0, 50.0)],
        ))
        .with_band(Band::new("5–95 %", [(1.0, 0.2, 1.0), (3.0, 20.0, 80.0)]));
        let svg = fig.to_svg().unwrap();
        assert!(svg.contains("<title>A &lt;title&gt;</title>"));
        assert!(svg.contains("font-family=\"sans-serif\""));
        assert!(svg.contains("case A") && svg.contains("5–95 %"));
        assert!(svg.contains("RMS (µm)") && svg.contains("Speed (rpm)"));
        assert!(svg.contains("<polygon"));
        // Decade labels of the log axis.
        for label in ["0.1", "1", "10", "100"] {
            assert!(
                svg.contains(&format!("\n{label}\n")),
                "missing tick {label}"
            );
        }
    }
}
