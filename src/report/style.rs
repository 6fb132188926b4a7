//! A figure's style record: how a [`Figure`] is drawn, without its data.
//!
//! The report writes it beside each figure as `figures/<id>.style.json`, so that a later
//! `spurlab diff` can redraw the figure from `data/<id>.csv` as the report drew it: the axis
//! scales (log where it is log), fixed ranges and second scales, and each series' colour, dash,
//! marker and width. The colours and markers are the ones drawn ([`Figure::resolved`]: the
//! palette's and the marker cycle's where the figure left them open), so a reader needs no
//! knowledge of those cycles. Each series also records how many points it has, which tells
//! apart in the CSV consecutive series that share a name and kind.

use super::figure::{Aspect, Axis, Dash, Figure, MARKERS, Marker, PALETTE, Rgb, SeriesKind};
use serde::{Deserialize, Serialize};

/// Segments without a colour are background (mesh edges), drawn in this grey.
const SEGMENT_GREY: Rgb = Rgb(150, 150, 150);

/// How one series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Look {
    /// The colour drawn.
    pub color: Rgb,
    /// The stroke pattern (for bars: filled, hollow or hatched).
    pub dash: Dash,
    /// The marker drawn, where the kind draws markers.
    pub marker: Marker,
    /// Line width in pixels.
    pub width: u32,
}

/// One series of a [`FigureStyle`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeriesStyle {
    /// Legend entry (empty: none).
    pub name: String,
    /// How it is drawn.
    pub kind: SeriesKind,
    /// How many points it has (its rows in the CSV).
    pub points: usize,
    /// Colour, dash, marker and width.
    #[serde(flatten)]
    pub look: Look,
}

/// One band of a [`FigureStyle`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BandStyle {
    /// Legend entry (empty: none).
    pub name: String,
    /// How many stations it has.
    pub points: usize,
    /// The fill colour drawn.
    pub color: Rgb,
}

/// How a figure is drawn, without its data (see the module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FigureStyle {
    /// The horizontal axis: title, scale, fixed range, marks.
    pub x: Axis,
    /// The vertical axis.
    pub y: Axis,
    /// Aspect ratio.
    pub aspect: Aspect,
    /// Series in drawing order.
    pub series: Vec<SeriesStyle>,
    /// Bands in order.
    pub bands: Vec<BandStyle>,
}

impl FigureStyle {
    /// The record as `figures/<id>.style.json` holds it: pretty JSON, so that it reads.
    pub fn to_json(&self) -> Vec<u8> {
        // Only strings, integers, enums and the validated finite ranges: nothing here that
        // serde_json refuses.
        let mut out = serde_json::to_vec_pretty(self).expect("a style record serializes");
        out.push(b'\n');
        out
    }
}

impl Figure {
    /// The look of each series as drawn: its own colour and marker, else the next of the
    /// palette and of the marker cycle (uncoloured segments are grey and take no colour).
    pub fn resolved(&self) -> Vec<Look> {
        let (mut next_color, mut next_marker) = (0, 0);
        self.series
            .iter()
            .map(|s| {
                let color = s.color.unwrap_or_else(|| {
                    if s.kind == SeriesKind::Segments {
                        SEGMENT_GREY
                    } else {
                        next_color += 1;
                        PALETTE[(next_color - 1) % PALETTE.len()]
                    }
                });
                let marker = s.marker.unwrap_or_else(|| {
                    if s.kind.draws_markers() {
                        next_marker += 1;
                        MARKERS[(next_marker - 1) % MARKERS.len()]
                    } else {
                        Marker::Circle
                    }
                });
                Look {
                    color,
                    dash: s.dash,
                    marker,
                    width: s.width,
                }
            })
            .collect()
    }

    /// The fill colour of each band as drawn: its own, else the palette's at its index.
    pub fn band_colors(&self) -> Vec<Rgb> {
        self.bands
            .iter()
            .enumerate()
            .map(|(i, b)| b.color.unwrap_or(PALETTE[i % PALETTE.len()]))
            .collect()
    }

    /// The style record of the figure.
    pub fn style(&self) -> FigureStyle {
        FigureStyle {
            x: self.x.clone(),
            y: self.y.clone(),
            aspect: self.aspect,
            series: self
                .series
                .iter()
                .zip(self.resolved())
                .map(|(s, look)| SeriesStyle {
                    name: s.name.clone(),
                    kind: s.kind,
                    points: s.points.len(),
                    look,
                })
                .collect(),
            bands: self
                .bands
                .iter()
                .zip(self.band_colors())
                .map(|(b, color)| BandStyle {
                    name: b.name.clone(),
                    points: b.points.len(),
                    color,
                })
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::{Band, Series};

    #[test]
    fn the_style_names_the_colours_and_markers_drawn_and_no_data() {
        let f = Figure::new("f", "F", Axis::new("x", ""), Axis::new("y", "").log())
            .with_series(Series::line_markers("a", vec![(1.0, 1.0), (2.0, 2.0)]))
            .with_series(Series::segments("mesh", &[[(0.0, 1.0), (1.0, 1.0)]]))
            .with_series(Series::line("b", vec![(1.0, 3.0)]).color(Rgb(1, 2, 3)))
            .with_series(
                Series::markers("c", vec![(1.0, 1.0)])
                    .dash(Dash::Dotted)
                    .marker(Marker::Ring),
            )
            .with_band(Band::new("spread", [(1.0, 1.0, 2.0)]));
        let st = f.style();
        assert_eq!(st.y.scale, crate::report::Scale::Log);
        let looks: Vec<(Rgb, Marker, usize)> = st
            .series
            .iter()
            .map(|s| (s.look.color, s.look.marker, s.points))
            .collect();
        // The uncoloured segments are grey and do not use up the palette's first colour.
        assert_eq!(
            looks,
            [
                (PALETTE[0], MARKERS[0], 2),
                (SEGMENT_GREY, Marker::Circle, 2),
                (Rgb(1, 2, 3), Marker::Circle, 1),
                (PALETTE[1], Marker::Ring, 1),
            ]
        );
        assert_eq!(st.series[3].look.dash, Dash::Dotted);
        assert_eq!(st.bands[0].color, PALETTE[0]);
        let json = serde_json::to_string(&st).unwrap();
        assert!(
            !json.contains("3.0") && json.contains("\"scale\":\"log\""),
            "{json}"
        );
        assert_eq!(serde_json::from_str::<FigureStyle>(&json).unwrap(), st);
    }
}
