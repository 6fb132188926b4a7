//! The k-chart of section 4.4: the tolerance band of the profile deviation along the roll angle,
//! and random profiles drawn inside it.
//!
//! Each gear's active profile, from its SAP to its tip, is split into zones: the tip-relief zone
//! (tip start → tip) and the root-relief zone (SAP → root start) where the design has relief
//! there, and the involute zone between. The band is Δ_r wide in relief zones and Δ_i wide on
//! the involute (the paper: 8 µm and 20 µm); we read Δ as the full width of a band centred on
//! the nominal (modified) profile, i.e. ±Δ/2.
//!
//! A random profile (the paper: "random normally distributed points with standard deviation set
//! up considering prescribed tolerances") has independent normal deviations at nodes spread
//! evenly over the active profile plus the zone boundaries, with σ = (Δ/2)/k, k = `band_sigmas`
//! (default 3: the band holds ±3σ); a node on a boundary takes the narrower band. The nodes are
//! joined by PCHIP ([`ProfileDeviation`]), which stays between neighbouring node values, so a
//! profile lies inside the k-chart exactly when all its nodes do: the share of profiles outside
//! is 1 − Π_nodes (1 − 2Φ(−k)).
//!
//! # The draw, apart from the design
//! A draw is a [`StandardDraw`]: per gear one standard normal z for each of the n even nodes
//! and one for each possible boundary (root-relief start, tip-relief start), drawn in that
//! order, pinion first. A design's k-chart maps it to deviations, node value = (Δ/2)/k · z of
//! the node's own slot. So the same draw gives every design the same normal at the same node
//! (an even node that a nearby boundary displaces simply goes unused): the common random numbers
//! of a robust objective ([`super::robust`]), under which a small change of the design makes a
//! small change of each sample.
//!
//! # Tilts across the face
//! After both gears' normals the draw takes three more: the helix slope deviation f_Hβ of the
//! pinion and of the gear and the mesh misalignment f_ma (issue 22), each normal with
//! σ = f/k for the tolerance ±f (`tolerance.f_hb_um`, `tolerance.f_ma_um`; k = `band_sigmas`,
//! 3 by default: ±3σ at the tolerance). Drawn last from the same stream, they leave the profile
//! normals as they were; with no tilt tolerance the [`DrawnTilt`] is zero and a sample stays on
//! the plane model.

use rand::RngExt;
use rand_distr::StandardNormal;
use serde::Serialize;

use crate::gear::{LeadModification, Pair, ProfileDeviation, Relief};
use crate::stats::erfc;
use crate::study::ToleranceSettings;

/// One zone of constant band width.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Zone {
    pub roll_lo: f64,
    pub roll_hi: f64,
    /// Half the band width (m).
    pub half_width: f64,
    pub relief: bool,
}

/// The band of one gear and its random nodes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GearBand {
    pub zones: Vec<Zone>,
    /// Roll angles of the random nodes, ascending.
    pub nodes: Vec<f64>,
    /// Band half-width at each node (the narrower one on a boundary).
    pub node_half_width: Vec<f64>,
    /// The slot of each node's normal in a [`StandardDraw`] of this gear.
    pub node_slot: Vec<usize>,
}

/// Slots of the boundary normals after the n even nodes' (see the module doc).
const ROOT_START_SLOT: usize = 0;
const TIP_START_SLOT: usize = 1;

/// Standard normals for the nodes of both gears, independent of the design: per gear, n for
/// the even nodes then one for the root-relief start and one for the tip-relief start; then
/// the tilts' (see the module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct StandardDraw {
    pub gears: [Vec<f64>; 2],
    /// For f_Hβ of the pinion, f_Hβ of the gear and f_ma.
    pub tilts: [f64; 3],
}

impl StandardDraw {
    /// The draw for `profile_points` even nodes per gear, from `rng` (pinion first, the tilts
    /// last).
    pub fn sample(profile_points: usize, rng: &mut impl rand::Rng) -> Self {
        let mut normal = || rng.sample::<f64, _>(StandardNormal);
        let pinion: Vec<f64> = (0..profile_points + 2).map(|_| normal()).collect();
        let gear: Vec<f64> = (0..profile_points + 2).map(|_| normal()).collect();
        let tilts = [normal(), normal(), normal()];
        Self {
            gears: [pinion, gear],
            tilts,
        }
    }
}

/// The tilts of one sample across the face (m): added to a design's helix slope deviations
/// and to the load's misalignment.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DrawnTilt {
    /// f_Hβ of the pinion and of the gear.
    pub slope_deviation: [f64; 2],
    /// f_ma.
    pub misalignment: f64,
}

impl DrawnTilt {
    /// The leads `leads` and the misalignment `misalignment` (m) with this tilt added; exactly
    /// the inputs where the tilt is zero.
    pub fn apply(
        &self,
        leads: &[LeadModification; 2],
        misalignment: f64,
    ) -> ([LeadModification; 2], f64) {
        if *self == Self::default() {
            return (*leads, misalignment);
        }
        let mut tilted = *leads;
        for (lead, d) in tilted.iter_mut().zip(self.slope_deviation) {
            lead.slope_deviation += d;
        }
        (tilted, misalignment + self.misalignment)
    }
}

/// The k-chart of both gears of one design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KChart {
    pub gears: [GearBand; 2],
    pub band_sigmas: f64,
    /// Even nodes per gear, n.
    pub profile_points: usize,
    /// The tolerances ±f_Hβ (per gear) and ±f_ma (m) of the tilts drawn across the face.
    pub tilt_tolerance: [f64; 2],
}

impl KChart {
    /// The k-chart of the design `relief` of `pair`.
    pub fn new(pair: &Pair, relief: &[Relief; 2], settings: &ToleranceSettings) -> Self {
        let gear = |i: usize| {
            let (sap, tip) = (pair.sap_roll(i), pair.tip_roll(i));
            let r = &relief[i];
            let half_i = settings.involute_band / 2.0;
            let half_r = settings.relief_band / 2.0;
            let mut cuts = vec![sap];
            if r.root_magnitude > 0.0 && r.root_start_roll > sap {
                cuts.push(r.root_start_roll);
            }
            if r.tip_magnitude > 0.0 && r.tip_start_roll < tip {
                cuts.push(r.tip_start_roll);
            }
            cuts.push(tip);
            cuts.sort_by(f64::total_cmp);
            let zones: Vec<Zone> = cuts
                .windows(2)
                .map(|w| {
                    let mid = 0.5 * (w[0] + w[1]);
                    let relief = (r.root_magnitude > 0.0 && mid < r.root_start_roll)
                        || (r.tip_magnitude > 0.0 && mid > r.tip_start_roll);
                    Zone {
                        roll_lo: w[0],
                        roll_hi: w[1],
                        half_width: if relief { half_r } else { half_i },
                        relief,
                    }
                })
                .collect();
            let n = settings.profile_points;
            // (roll angle, slot) of the even nodes, then the boundaries of relief zones.
            let mut nodes: Vec<(f64, usize)> = (0..n)
                .map(|j| (sap + (tip - sap) * j as f64 / (n - 1) as f64, j))
                .collect();
            // Boundaries become nodes; drop even nodes that would sit too close to one.
            let min_gap = 0.2 * (tip - sap) / (n - 1) as f64;
            let boundaries = [
                (r.root_start_roll, ROOT_START_SLOT, r.root_magnitude > 0.0),
                (r.tip_start_roll, TIP_START_SLOT, r.tip_magnitude > 0.0),
            ];
            for (c, slot, _) in boundaries
                .into_iter()
                .filter(|&(c, _, on)| on && cuts[1..cuts.len() - 1].contains(&c))
            {
                nodes.retain(|&(x, _)| (x - c).abs() > min_gap);
                nodes.push((c, n + slot));
            }
            nodes.sort_by(|a, b| a.0.total_cmp(&b.0));
            let (nodes, node_slot): (Vec<f64>, Vec<usize>) = nodes.into_iter().unzip();
            let node_half_width = nodes
                .iter()
                .map(|&x| {
                    zones
                        .iter()
                        .filter(|z| x >= z.roll_lo - 1e-12 && x <= z.roll_hi + 1e-12)
                        .map(|z| z.half_width)
                        .fold(f64::INFINITY, f64::min)
                })
                .collect();
            GearBand {
                zones,
                nodes,
                node_half_width,
                node_slot,
            }
        };
        Self {
            gears: [gear(0), gear(1)],
            band_sigmas: settings.band_sigmas,
            profile_points: settings.profile_points,
            tilt_tolerance: [settings.f_hb, settings.f_ma],
        }
    }

    /// The tilt that `draw` stands for: σ = f/k times its tilt normals (zero without
    /// tolerances).
    pub fn tilt(&self, draw: &StandardDraw) -> DrawnTilt {
        let [f_hb, f_ma] = self.tilt_tolerance.map(|f| f / self.band_sigmas);
        let [p, g, m] = draw.tilts;
        DrawnTilt {
            slope_deviation: [f_hb * p, f_hb * g],
            misalignment: f_ma * m,
        }
    }

    /// Draws a random deviation of each gear (the same on every tooth of that gear).
    pub fn draw(&self, rng: &mut impl rand::Rng) -> [ProfileDeviation; 2] {
        self.deviations(&StandardDraw::sample(self.profile_points, rng))
    }

    /// The deviations of both gears that `draw` stands for on this design's k-chart.
    pub fn deviations(&self, draw: &StandardDraw) -> [ProfileDeviation; 2] {
        [0, 1].map(|g| {
            let band = &self.gears[g];
            let values = band
                .node_half_width
                .iter()
                .zip(&band.node_slot)
                .map(|(h, &slot)| h / self.band_sigmas * draw.gears[g][slot])
                .collect();
            ProfileDeviation::new(band.nodes.clone(), values)
        })
    }

    /// Whether a drawn deviation of gear `i` stays inside its band everywhere.
    pub fn contains(&self, i: usize, deviation: &ProfileDeviation) -> bool {
        let band = &self.gears[i];
        band.zones.iter().all(|z| {
            (0..=64).all(|j| {
                let x = z.roll_lo + (z.roll_hi - z.roll_lo) * j as f64 / 64.0;
                deviation.at(x).abs() <= z.half_width
            })
        })
    }

    /// The share of random profiles (both gears) that leave the k-chart, by the stated rule.
    pub fn predicted_share_outside(&self) -> f64 {
        let p_node = erfc(self.band_sigmas / std::f64::consts::SQRT_2);
        let nodes: usize = self.gears.iter().map(|g| g.nodes.len()).sum();
        1.0 - (1.0 - p_node).powi(nodes as i32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::seeds::{Stage, stream};
    use crate::study;

    fn paper() -> study::Study {
        let text =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/paper.yaml"))
                .unwrap();
        study::parse(&text).unwrap()
    }

    fn case_d_paper(s: &study::Study) -> [Relief; 2] {
        match &s.case("D_paper").unwrap().profile {
            study::CaseProfile::Fixed(r) => *r,
            _ => unreachable!(),
        }
    }

    #[test]
    fn the_tilts_come_after_the_profile_normals_with_sigma_at_a_third_of_the_tolerance() {
        let s = paper();
        let relief = case_d_paper(&s);
        let mut t = s.tolerance.unwrap();
        let n = t.profile_points;
        // The profile normals are the stream's first 2(n + 2), as before the tilts were drawn.
        let draw = StandardDraw::sample(n, &mut stream(7, Stage::Robust, &[1]));
        let mut rng = stream(7, Stage::Robust, &[1]);
        let plain: Vec<f64> = (0..2 * (n + 2))
            .map(|_| rng.sample::<f64, _>(StandardNormal))
            .collect();
        assert_eq!(plain, [&draw.gears[0][..], &draw.gears[1][..]].concat());
        let tilts: Vec<f64> = (0..3)
            .map(|_| rng.sample::<f64, _>(StandardNormal))
            .collect();
        assert_eq!(tilts, draw.tilts);
        // Without tolerances nothing tilts, and the leads and misalignment pass unchanged.
        let none = KChart::new(&s.pair, &relief, &t).tilt(&draw);
        assert_eq!(none, DrawnTilt::default());
        let leads = s.leads;
        assert_eq!(none.apply(&leads, 3e-6), (leads, 3e-6));
        // With ±15 µm of f_Hβ and ±9 µm of f_ma: σ = 5 and 3 µm over many draws.
        t.f_hb = 15e-6;
        t.f_ma = 9e-6;
        let chart = KChart::new(&s.pair, &relief, &t);
        let k = 4000;
        let drawn: Vec<DrawnTilt> = (0..k)
            .map(|i| {
                chart.tilt(&StandardDraw::sample(
                    n,
                    &mut stream(7, Stage::Robust, &[i]),
                ))
            })
            .collect();
        let sd = |f: &dyn Fn(&DrawnTilt) -> f64| {
            let mean = drawn.iter().map(f).sum::<f64>() / k as f64;
            let var = drawn.iter().map(|d| (f(d) - mean).powi(2)).sum::<f64>() / k as f64;
            (mean, var.sqrt())
        };
        for (f, sigma) in [
            (
                &(|d: &DrawnTilt| d.slope_deviation[0]) as &dyn Fn(&DrawnTilt) -> f64,
                5e-6,
            ),
            (&|d: &DrawnTilt| d.slope_deviation[1], 5e-6),
            (&|d: &DrawnTilt| d.misalignment, 3e-6),
        ] {
            let (mean, sd) = sd(f);
            // Standard errors at k = 4000: 1.6 % of σ for the mean, 1.1 % for σ.
            assert!(mean.abs() < 0.06 * sigma, "{mean}");
            assert!((sd / sigma - 1.0).abs() < 0.05, "{sd}");
        }
        let tilt = drawn[0];
        let (leads2, m) = tilt.apply(&leads, 3e-6);
        assert_eq!(m, 3e-6 + tilt.misalignment);
        assert_eq!(
            leads2[1].slope_deviation,
            leads[1].slope_deviation + tilt.slope_deviation[1]
        );
    }

    #[test]
    fn zones_follow_the_relief_of_the_design() {
        let s = paper();
        let relief = case_d_paper(&s);
        let chart = KChart::new(&s.pair, &relief, s.tolerance.as_ref().unwrap());
        // Pinion: root relief 10 µm and tip relief → three zones; gear: no root relief → two.
        assert_eq!(chart.gears[0].zones.len(), 3);
        assert_eq!(chart.gears[1].zones.len(), 2);
        let z = &chart.gears[0].zones;
        assert!(z[0].relief && !z[1].relief && z[2].relief);
        assert!((z[1].half_width - 4e-6).abs() < 1e-15);
        assert!((z[2].half_width - 10e-6).abs() < 1e-15);
        assert!((z[2].roll_lo - relief[0].tip_start_roll).abs() < 1e-15);
    }

    #[test]
    fn share_outside_the_k_chart_matches_the_three_sigma_rule() {
        let s = paper();
        let relief = case_d_paper(&s);
        let chart = KChart::new(&s.pair, &relief, s.tolerance.as_ref().unwrap());
        let draws = 10_000;
        let outside = (0..draws)
            .filter(|&i| {
                let mut rng = stream(s.seed, Stage::MonteCarlo, &[u64::MAX, i]);
                let d = chart.draw(&mut rng);
                !(chart.contains(0, &d[0]) && chart.contains(1, &d[1]))
            })
            .count();
        let p = chart.predicted_share_outside();
        let share = outside as f64 / draws as f64;
        let sd = (p * (1.0 - p) / draws as f64).sqrt();
        // About 20 nodes at 0.27 % each: p ≈ 5 %; the share must lie within 4 standard errors.
        assert!(p > 0.03 && p < 0.08, "{p}");
        assert!(
            (share - p).abs() < 4.0 * sd,
            "share {share}, predicted {p} ± {sd}"
        );
    }
}
