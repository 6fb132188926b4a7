//! Figure pieces that several sections share: the speed and RMS axes of the dynamic figures,
//! a sweep's curve, lines and markers in a case's style, and bar fills that survive grayscale.

use crate::report::{Axis, Dash, Series};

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

/// Greys closer than this (of 255) read as one in print.
const NEAR_GREY: f64 = 40.0;

/// Gives bar series whose colours print as nearly one grey different fills: filled, hatched or
/// hollow (a bar series' dash, see [`crate::report::SeriesKind::Bars`]). In turn, each series
/// keeps its own fill unless a series before it of a grey within [`NEAR_GREY`] has it; it
/// then takes the first fill that none of those has, or, where all three are taken, the fill
/// whose nearest holder is furthest in grey. Series need a colour; others are left alone.
pub(super) fn fills_apart_in_grey(series: &mut [Series]) {
    const FILLS: [Dash; 3] = [Dash::Solid, Dash::Dotted, Dash::Dashed];
    for i in 0..series.len() {
        let Some(grey) = series[i].color.map(|c| c.luma()) else {
            continue;
        };
        // For each fill, the nearest grey among the series before that have it.
        let nearest = |fill: Dash| {
            series[..i]
                .iter()
                .filter(|s| s.dash == fill)
                .filter_map(|s| s.color)
                .map(|c| (c.luma() - grey).abs())
                .fold(f64::INFINITY, f64::min)
        };
        let own = series[i].dash;
        let choices = std::iter::once(own).chain(FILLS.into_iter().filter(|&f| f != own));
        let scored: Vec<(Dash, f64)> = choices.map(|f| (f, nearest(f))).collect();
        let fill = scored
            .iter()
            .find(|(_, d)| *d >= NEAR_GREY)
            .or_else(|| scored.iter().reduce(|a, b| if b.1 > a.1 { b } else { a }))
            .map_or(own, |(f, _)| *f);
        series[i].dash = fill;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::Rgb;

    fn bars(colours: &[Rgb]) -> Vec<Series> {
        colours
            .iter()
            .map(|&c| Series::bars("", vec![(1.0, 1.0)]).color(c))
            .collect()
    }

    #[test]
    fn bars_of_one_grey_get_different_fills_and_far_greys_keep_their_own() {
        // Three mid greys (blue, vermillion, green of the palette), black, and a hollow light
        // one far from all.
        let mut s = bars(&[
            Rgb(0, 114, 178),
            Rgb(213, 94, 0),
            Rgb(0, 158, 115),
            Rgb(0, 0, 0),
            Rgb(229, 188, 211),
        ]);
        s[4].dash = Dash::Dashed;
        fills_apart_in_grey(&mut s);
        let fills: Vec<Dash> = s.iter().map(|s| s.dash).collect();
        assert_eq!(
            fills,
            [
                Dash::Solid,
                Dash::Dotted,
                Dash::Dashed,
                Dash::Solid,
                Dash::Dashed
            ]
        );
        // A fourth of the same grey takes the fill whose holder is furthest in grey.
        let mut s = bars(&[Rgb(100, 100, 100), Rgb(110, 110, 110), Rgb(120, 120, 120)]);
        s.push(Series::bars("", vec![]).color(Rgb(95, 95, 95)));
        fills_apart_in_grey(&mut s);
        assert_eq!(
            s[3].dash,
            Dash::Dashed,
            "{:?}",
            s.iter().map(|s| s.dash).collect::<Vec<_>>()
        );
    }
}
