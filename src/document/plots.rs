//! Figure pieces that several sections share: the speed and RMS axes of the dynamic figures,
//! a sweep's curve, and lines and markers in a case's style.

use crate::report::{Axis, Series};

use super::doc::{Doc, Style, finite_points, nice_ceil};

/// A line of case `style`.
pub(super) fn styled_line(
    name: impl Into<String>,
    points: Vec<(f64, f64)>,
    style: Style,
) -> Series {
    Series::line(name, points)
        .color(style.color)
        .dash(style.dash)
        .marker(style.marker)
}

/// A line with markers of case `style`.
pub(super) fn styled_line_markers(
    name: impl Into<String>,
    points: Vec<(f64, f64)>,
    style: Style,
) -> Series {
    Series::line_markers(name, points)
        .color(style.color)
        .dash(style.dash)
        .marker(style.marker)
}

/// Markers of case `style`, out of the legend.
pub(super) fn styled_markers(points: Vec<(f64, f64)>, style: Style) -> Series {
    Series::markers("", points)
        .color(style.color)
        .marker(style.marker)
}

/// At most this many speeds get markers on their curves; denser sweeps are drawn as lines.
pub(super) const MARKER_SPEEDS: usize = 60;

/// The y axis shared by every perturbed-start and Monte-Carlo figure, so that heights compare
/// across figures: from 0 to a nice number above the largest plotted RMS.
pub(super) fn rms_axis(doc: &Doc) -> Axis {
    let mut top: f64 = 0.0;
    for c in doc.cases() {
        for l in &c.result.loads {
            if let Some(sw) = &l.sweep {
                for (_, r) in finite_points(&sw.rpm, &sw.response.rms) {
                    top = top.max(r);
                }
            }
        }
        if let Some(mc) = &c.result.monte_carlo {
            for (_, r) in finite_points(&mc.rpm, &mc.rms_p95) {
                top = top.max(r);
            }
        }
    }
    rms_axis_to(nice_ceil(top))
}

pub(super) fn rms_axis_to(top: f64) -> Axis {
    Axis::new("RMS of x̄ = DTE/b", "").range(0.0, top)
}

/// A logarithmic RMS axis over every positive value of `values`, with a third of a decade
/// beyond each end: the axis of the paper's figure counterparts, where curves that differ by
/// orders of magnitude must each take a visible share of the height. A fixed range, so the
/// axis as drawn is the one the figure states.
pub(super) fn log_rms_axis(values: impl IntoIterator<Item = f64>) -> Axis {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for v in values.into_iter().filter(|v| v.is_finite() && *v > 0.0) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    let (lo, hi) = if hi > 0.0 { (lo, hi) } else { (1e-3, 1.0) };
    let margin = 10f64.powf(1.0 / 3.0);
    Axis::new("RMS of x̄ = DTE/b (log scale)", "")
        .log()
        .range(lo / margin, hi * margin)
}

/// The speed axis, padded beyond the swept range so that the last tick label is not cut at
/// the frame.
pub(super) fn speed_axis() -> Axis {
    Axis::new("Pinion speed", "rpm").pad(true)
}

/// A sweep's curve in `style`, with markers when the sweep is sparse.
pub(super) fn curve(name: String, rpm: &[f64], rms: &[Option<f64>], style: Style) -> Series {
    let points = finite_points(rpm, rms);
    if rpm.len() <= MARKER_SPEEDS {
        styled_line_markers(name, points, style)
    } else {
        styled_line(name, points, style)
    }
}
