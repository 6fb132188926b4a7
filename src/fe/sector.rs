//! Mapped Q9 mesh of a gear: the loaded tooth and its neighbours in full, the rest of the body as
//! a toothless ring, down to the bore.
//!
//! # Layout of one tooth
//! In the tooth frame (tooth axis +y, right flank at x > 0, polar angle θ measured from +y toward
//! +x) the right half of a tooth pitch, 0 ≤ θ ≤ π/z, is cut into eight mapped blocks; the left
//! half is its mirror image and the sector repeats the pitch by rotation. Points named below:
//! P_T the true involute form point (radius r_TIF), P_F the fillet's foot on the root circle,
//! P_S the middle of the space on the root circle, K_1 = (0, r_TIF), K_4 = (0, y_F − x_F)
//! with (x_F, y_F) = P_F.
//!
//! * **A, tooth body** (r_TIF ≤ r ≤ r_a): the polar map θ = ξ ψ(r), ξ ∈ [0, 1], with ψ the involute
//!   half angle; ξ = 1 is the flank, r = r_a the tip circle. Rows are evenly spaced in arc length
//!   along the involute (ε² evenly spaced, ε the roll angle); ξ is graded toward the flank.
//! * **B, fillet block**: K_1, P_T, P_F, K_4 with the trochoidal fillet as one side (nodes evenly
//!   spaced in arc length, placed by the fillet's generating rotation φ) and as the opposite side
//!   the quarter ellipse (x_F sin γ, y_F − x_F cos γ), γ ∈ [0, π/2], which leaves the center line
//!   horizontally and reaches P_F vertically. The grid lines thus fan around the fillet and meet
//!   it at nearly right angles from the TIF down to the root circle.
//! * **Rim pentagon**: K_4, P_F, P_S, (π/z, r_m), (0, r_m) has five corners of about 90°, so it
//!   cannot be one mapped quadrilateral; it is split into five Coons quadrilaterals around an
//!   interior point Z (the one valence-5 node per half pitch that the tooth's corner requires).
//! * **Band** r_bore ≤ r ≤ r_m, 0 ≤ θ ≤ π/z: a log-polar grid (radial size proportional to
//!   the radius, elements of fixed aspect ratio) down to the bore.
//!
//! Every boundary node is computed on its exact curve: involute (`Gear::involute_point`),
//! fillet (`Gear::fillet_point`), tip, root and bore circles, and the straight sector sides.
//!
//! # Modelled teeth and the ring
//! `teeth` (odd, ≥ 3) teeth centered on the loaded tooth (offset 0 on the +y axis; offset o at
//! polar angle +o·2π/z), or `teeth` = z for the whole toothed gear. Every other pitch is a
//! toothless ring segment from the bore to the root circle, `ring` elements wide, whose side
//! nodes match the toothed pitches' side nodes, so the mesh is conforming and closed: the gear
//! body's torsion and bending between bore and teeth are modelled, not cut off.

use serde::{Deserialize, Serialize};

use super::FeError;

/// Thinnest band of rim below the root block, in modules.
const MIN_BAND_MODULES: f64 = 0.1;
use super::mesh::{Grid, Mesh, MeshBuilder, graded};
use crate::gear::Gear;

/// Mesh density.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum MeshLevel {
    Coarse,
    #[default]
    Default,
    Fine,
}

/// Element counts of one half pitch.
#[derive(Debug, Clone, Copy)]
struct Divisions {
    /// Across the half tooth (blocks A and B).
    across: usize,
    /// Along the flank, TIF to tip (block A).
    flank: usize,
    /// Along the fillet (block B).
    fillet: usize,
    /// Spoke counts of the rim pentagon (see `pentagon`).
    spokes: [usize; 5],
    /// Size ratio across the tooth: center element / flank element.
    across_grading: f64,
    /// Radial size / circumferential size of the band elements.
    band_aspect: f64,
    /// Circumferential elements of one pitch of the toothless ring.
    ring: usize,
}

impl MeshLevel {
    fn divisions(self) -> Divisions {
        match self {
            MeshLevel::Coarse => Divisions {
                across: 4,
                flank: 12,
                fillet: 4,
                spokes: [2, 2, 1, 2, 2],
                across_grading: 2.5,
                band_aspect: 4.0,
                ring: 2,
            },
            MeshLevel::Default => Divisions {
                across: 6,
                flank: 20,
                fillet: 6,
                spokes: [3, 3, 1, 3, 3],
                across_grading: 3.0,
                band_aspect: 3.0,
                ring: 2,
            },
            MeshLevel::Fine => Divisions {
                across: 10,
                flank: 36,
                fillet: 10,
                spokes: [5, 5, 2, 5, 5],
                across_grading: 3.0,
                band_aspect: 2.0,
                ring: 4,
            },
        }
    }
}

/// A sector mesh and the node sets the FE model needs.
#[derive(Debug, Clone, Serialize)]
pub struct SectorMesh {
    pub mesh: Mesh,
    /// Teeth modelled in full around the loaded one (= z for the whole gear).
    pub teeth: usize,
    /// Nodes of the right (loaded-side) flank of each modelled tooth, from the TIF to the tip
    /// corner: `flank_nodes[o + (teeth − 1)/2]` for tooth offset o (offset 0 the loaded tooth).
    pub flank_nodes: Vec<Vec<usize>>,
    /// Radius of each flank node (the same on every tooth).
    pub flank_radii: Vec<f64>,
    /// Nodes on the bore circle.
    pub bore_nodes: Vec<usize>,
}

fn polar(theta: f64, r: f64) -> [f64; 2] {
    [r * theta.sin(), r * theta.cos()]
}

fn lerp(a: [f64; 2], b: [f64; 2], t: f64) -> [f64; 2] {
    [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t]
}

/// `2n + 1` points of the straight segment a → b.
fn segment(a: [f64; 2], b: [f64; 2], n: usize) -> Vec<[f64; 2]> {
    (0..=2 * n)
        .map(|k| lerp(a, b, k as f64 / (2 * n) as f64))
        .collect()
}

fn reversed(v: &[[f64; 2]]) -> Vec<[f64; 2]> {
    v.iter().rev().copied().collect()
}

/// Coons block of the quadrilateral A B C D (counter-clockwise or not) from its sides
/// A→B, B→C, D→C, A→D.
fn quad(ab: &[[f64; 2]], bc: &[[f64; 2]], dc: &[[f64; 2]], ad: &[[f64; 2]]) -> Grid {
    Grid::coons(ab, dc, ad, bc)
}

/// The outline of the right half pitch below the TIF, by arc length σ from P_T: the fillet
/// (placed exactly by its generating rotation φ, found from a fine arc-length table) down to the
/// root circle, then the root circle to the middle of the space.
struct LowerOutline<'a> {
    gear: &'a Gear,
    phis: Vec<f64>,
    lengths: Vec<f64>,
    theta_f: f64,
    theta_s: f64,
}

impl<'a> LowerOutline<'a> {
    fn new(gear: &'a Gear) -> Self {
        let (phi_t, phi_b) = gear.fillet_range();
        let samples = 4000;
        let phis: Vec<f64> = (0..=samples)
            .map(|k| phi_t + (phi_b - phi_t) * k as f64 / samples as f64)
            .collect();
        let mut lengths = vec![0.0; samples + 1];
        for k in 1..=samples {
            let (a, b) = (gear.fillet_point(phis[k - 1]), gear.fillet_point(phis[k]));
            lengths[k] = lengths[k - 1] + (a[0] - b[0]).hypot(a[1] - b[1]);
        }
        Self {
            gear,
            phis,
            lengths,
            theta_f: gear.root_fillet_angle(),
            theta_s: std::f64::consts::PI / gear.teeth() as f64,
        }
    }

    fn fillet_length(&self) -> f64 {
        self.lengths[self.lengths.len() - 1]
    }

    fn length(&self) -> f64 {
        self.fillet_length() + self.gear.root_radius() * (self.theta_s - self.theta_f)
    }

    /// Point at arc length σ, exactly on the fillet or the root circle.
    fn point(&self, sigma: f64) -> [f64; 2] {
        let lf = self.fillet_length();
        if sigma >= lf {
            let rf = self.gear.root_radius();
            let theta = (self.theta_f + (sigma - lf) / rf).min(self.theta_s);
            return polar(theta, rf);
        }
        if sigma <= 0.0 {
            return self.gear.involute_point(self.gear.tif_radius);
        }
        let n = self.lengths.len() - 1;
        let k = self.lengths.partition_point(|&l| l < sigma).clamp(1, n);
        let t = (sigma - self.lengths[k - 1]) / (self.lengths[k] - self.lengths[k - 1]);
        let phi = self.phis[k - 1] + (self.phis[k] - self.phis[k - 1]) * t.clamp(0.0, 1.0);
        self.gear.fillet_point(phi)
    }

    /// Unit tangent (direction of increasing σ) by central differences.
    fn tangent(&self, sigma: f64) -> [f64; 2] {
        let h = 1e-4 * self.fillet_length();
        let (a, b) = (self.point((sigma - h).max(0.0)), self.point(sigma + h));
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        [(b[0] - a[0]) / len, (b[1] - a[1]) / len]
    }

    /// Unit normal pointing out of the material (to the left of the downward tangent).
    fn outward_normal(&self, sigma: f64) -> [f64; 2] {
        let t = self.tangent(sigma);
        [-t[1], t[0]]
    }

    /// First σ on the fillet where the tangent has turned by `angle` away from the inward
    /// radial direction (0 at the TIF, π/2 at the root circle).
    fn turn_point(&self, angle: f64) -> f64 {
        let turned = |sigma: f64| {
            let t = self.tangent(sigma);
            let p = self.point(sigma);
            let r = p[0].hypot(p[1]);
            let inward = [-p[0] / r, -p[1] / r];
            (t[0] * inward[0] + t[1] * inward[1])
                .clamp(-1.0, 1.0)
                .acos()
        };
        let (mut lo, mut hi) = (0.0, self.fillet_length());
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if turned(mid) < angle {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }
}

/// The blocks of the right half pitch (tooth frame) and the flank radii.
struct HalfPitch {
    blocks: Vec<Grid>,
    /// Radii of the flank nodes of block A, TIF to tip.
    flank_radii: Vec<f64>,
    /// Radii of the nodes on the pitch's side line θ = π/z, bore to root circle.
    side_radii: Vec<f64>,
}

fn half_pitch(gear: &Gear, div: &Divisions) -> Result<HalfPitch, FeError> {
    let z = gear.teeth() as f64;
    let (ra, rf, rtif, rb) = (
        gear.tip_radius(),
        gear.root_radius(),
        gear.tif_radius,
        gear.base_radius,
    );
    let r_bore = gear.data.bore_radius;
    let theta_s = std::f64::consts::PI / z;
    let nx = div.across;

    // Block A: tooth body.
    let (e0, e1) = (
        gear.roll_angle_at(rtif).powi(2),
        gear.roll_angle_at(ra).powi(2),
    );
    let radii: Vec<f64> = (0..=2 * div.flank)
        .map(|j| {
            if j == 2 * div.flank {
                return ra;
            }
            if j == 0 {
                return rtif;
            }
            rb * (1.0 + e0 + (e1 - e0) * j as f64 / (2 * div.flank) as f64).sqrt()
        })
        .collect();
    let xi: Vec<f64> = (0..=2 * nx)
        .map(|i| graded(i as f64 / (2 * nx) as f64, div.across_grading))
        .collect();
    let block_a = Grid::from_fn(nx, div.flank, |i, j| {
        let r = radii[j];
        if i == 2 * nx {
            gear.involute_point(r)
        } else {
            polar(xi[i] * gear.involute_half_angle(r), r)
        }
    });

    // The outline below the TIF by arc length σ from P_T: fillet down to its foot P_F, then the
    // root circle to the middle of the space P_S.
    let theta_f = gear.root_fillet_angle();
    if theta_f >= theta_s {
        return Err(FeError::Mesh(format!(
            "the fillets of neighbouring teeth meet (fillet foot at {theta_f:.4} rad ≥ half pitch {theta_s:.4} rad)"
        )));
    }
    let low = LowerOutline::new(gear);
    // Corner of block B on the fillet: where the fillet has turned 45° away from the radial.
    let sigma_c = low.turn_point(std::f64::consts::FRAC_PI_4);
    let p_c = low.point(sigma_c);
    let (x_c, y_c) = (p_c[0], p_c[1]);
    let y_k = y_c - 0.6 * x_c;
    let r_m = y_k - 0.6 * x_c;
    // The band needs some thickness for its elements; an absolute bound in modules, not a
    // fraction of the bore, which refused 3 m rims of large gears.
    if r_m - r_bore < MIN_BAND_MODULES * gear.data.module {
        return Err(FeError::Mesh(format!(
            "the rim is too thin to mesh: {:.3} mm between the bore and the root circle leaves \
             {:.3} mm below the root block, less than {MIN_BAND_MODULES} m",
            (gear.data.root_radius - r_bore) * 1e3,
            (r_m - r_bore) * 1e3
        )));
    }

    // Block B: fillet block. Bottom: Hermite curve from K4 (horizontal) to the corner on the
    // fillet, arriving along the fillet's normal.
    let k4 = [0.0, y_k];
    let n_out = low.outward_normal(sigma_c);
    let chord = (x_c - k4[0]).hypot(y_c - k4[1]);
    let hermite = |u: f64| {
        let (h00, h10, h01, h11) = (
            2.0 * u.powi(3) - 3.0 * u * u + 1.0,
            u.powi(3) - 2.0 * u * u + u,
            -2.0 * u.powi(3) + 3.0 * u * u,
            u.powi(3) - u * u,
        );
        [
            h00 * k4[0] + h10 * chord + h01 * x_c + h11 * chord * n_out[0],
            h00 * k4[1] + h01 * y_c + h11 * chord * n_out[1],
        ]
    };
    let bottom_b: Vec<[f64; 2]> = (0..=2 * nx)
        .map(|i| if i == 2 * nx { p_c } else { hermite(xi[i]) })
        .collect();
    let fillet: Vec<[f64; 2]> = (0..=2 * div.fillet)
        .map(|j| low.point(sigma_c * (1.0 - j as f64 / (2 * div.fillet) as f64)))
        .collect();
    let center = segment(k4, [0.0, rtif], div.fillet);
    let block_b = Grid::coons(&bottom_b, &block_a.row(0), &center, &fillet);

    // Rim pentagon K4, corner, P_S, (π/z, r_m), (0, r_m) around Z.
    let [c1, c2, c3, c4, c5] = div.spokes;
    if c5 + c2 != nx {
        return Err(FeError::Mesh(format!(
            "spoke counts {c5} + {c2} must equal the {nx} divisions across the tooth"
        )));
    }
    let band_width = theta_s / (c3 + c5) as f64;
    let ellipse = bottom_b;
    let total = low.length();
    let root: Vec<[f64; 2]> = (0..=2 * (c1 + c3))
        .map(|k| low.point(sigma_c + (total - sigma_c) * k as f64 / (2 * (c1 + c3)) as f64))
        .collect();
    let side: Vec<[f64; 2]> = (0..=2 * (c2 + c4))
        .map(|k| polar(theta_s, rf + (r_m - rf) * k as f64 / (2 * (c2 + c4)) as f64))
        .collect();
    let arc: Vec<[f64; 2]> = (0..=2 * (c3 + c5))
        .map(|k| polar(theta_s - band_width * k as f64 / 2.0, r_m))
        .collect();
    let line: Vec<[f64; 2]> = (0..=2 * (c4 + c1))
        .map(|k| [0.0, r_m + (y_k - r_m) * k as f64 / (2 * (c4 + c1)) as f64])
        .collect();
    let m1 = ellipse[2 * c5];
    let m2 = root[2 * c1];
    let m3 = side[2 * c2];
    let m4 = arc[2 * c3];
    let m5 = line[2 * c4];
    let zc = [
        (m1[0] + m2[0] + m3[0] + m4[0] + m5[0]) / 5.0,
        (m1[1] + m2[1] + m3[1] + m4[1] + m5[1]) / 5.0,
    ];
    let spoke = |m: [f64; 2], n: usize| segment(m, zc, n);
    let (s1, s2, s3, s4, s5) = (
        spoke(m1, c1),
        spoke(m2, c2),
        spoke(m3, c3),
        spoke(m4, c4),
        spoke(m5, c5),
    );
    // Each quadrilateral A B C D from its sides A→B, B→C, D→C, A→D.
    let q1 = quad(&ellipse[..=2 * c5], &s1, &s5, &reversed(&line[2 * c4..]));
    let q2 = quad(&root[..=2 * c1], &s2, &s1, &reversed(&ellipse[2 * c5..]));
    let q3 = quad(&side[..=2 * c2], &s3, &s2, &reversed(&root[2 * c1..]));
    let q4 = quad(&arc[..=2 * c3], &s4, &s3, &reversed(&side[2 * c2..]));
    let q5 = quad(&line[..=2 * c4], &s5, &s4, &reversed(&arc[2 * c3..]));

    // Band: log-polar down to the bore.
    let n_arc = c3 + c5;
    let n_band = (((r_m / r_bore).ln() / (div.band_aspect * band_width)).ceil() as usize).max(1);
    let band = Grid::from_fn(n_arc, n_band, |i, j| {
        let r = if j == 0 {
            r_bore
        } else if j == 2 * n_band {
            r_m
        } else {
            r_bore * (r_m / r_bore).powf(j as f64 / (2 * n_band) as f64)
        };
        let theta = if i == 2 * n_arc {
            0.0
        } else {
            theta_s - band_width * i as f64 / 2.0
        };
        polar(theta, r)
    });
    let side_radii = band
        .column(0)
        .iter()
        .chain(side.iter().rev().skip(1))
        .map(|p| p[0].hypot(p[1]))
        .collect();
    Ok(HalfPitch {
        blocks: vec![block_a, block_b, q1, q2, q3, q4, q5, band],
        flank_radii: radii,
        side_radii,
    })
}

/// Builds the mesh of `gear` with `teeth` teeth modelled in full (odd, 3 ≤ teeth ≤ z, or z) at
/// density `level`; the other pitches are toothless ring segments down to the bore.
pub fn sector_mesh(gear: &Gear, teeth: usize, level: MeshLevel) -> Result<SectorMesh, FeError> {
    let z = gear.teeth() as usize;
    if !(teeth == z || (teeth >= 3 && teeth % 2 == 1 && teeth <= z)) {
        return Err(FeError::Mesh(format!(
            "the modelled teeth must be odd from 3 to z = {z}, or z itself, not {teeth}"
        )));
    }
    let div = level.divisions();
    let half = half_pitch(gear, &div)?;
    let pitch = gear.angular_pitch();
    let theta_s = 0.5 * pitch;
    let scale = gear.tip_radius();
    let mut builder = MeshBuilder::new(1e-9 * scale);
    let reach = (teeth as i64 - 1) / 2;
    // Offsets −z/2 < o ≤ z/2 around the loaded tooth; |o| ≤ reach carry a tooth.
    let offsets: Vec<i64> = (0..z as i64)
        .map(|k| if k > z as i64 / 2 { k - z as i64 } else { k })
        .collect();
    let ring = Grid::from_fn(div.ring, half.side_radii.len() / 2, |i, j| {
        let theta = if i == 0 {
            -theta_s
        } else if i == 2 * div.ring {
            theta_s
        } else {
            -theta_s + pitch * i as f64 / (2 * div.ring) as f64
        };
        polar(theta, half.side_radii[j])
    });
    let mut flank_nodes = vec![Vec::new(); teeth];
    for &o in &offsets {
        // Pitch o sits at polar angle +o·pitch: rotate clockwise by o·pitch.
        let (s, c) = (-(o as f64) * pitch).sin_cos();
        let rot = |p: [f64; 2]| [c * p[0] - s * p[1], s * p[0] + c * p[1]];
        if o.abs() > reach && teeth != z {
            builder.add(&ring.mapped(rot));
            continue;
        }
        for (k, block) in half.blocks.iter().enumerate() {
            let ids = builder.add(&block.mapped(rot));
            if k == 0 && o.abs() <= reach {
                let w = 2 * block.nu + 1;
                flank_nodes[(o + reach) as usize] = (0..=2 * block.nv)
                    .map(|j| ids[j * w + 2 * block.nu])
                    .collect();
            }
            builder.add(&block.mapped(|p| rot([-p[0], p[1]])));
        }
    }
    let mesh = builder.finish();
    let (min_det, element) = mesh.min_jacobian();
    if min_det <= 0.0 {
        return Err(FeError::InvertedElement { element });
    }
    let r_bore = gear.data.bore_radius;
    let tol = 1e-9 * scale;
    let bore_nodes = (0..mesh.nodes.len())
        .filter(|&n| (mesh.nodes[n][0].hypot(mesh.nodes[n][1]) - r_bore).abs() < tol)
        .collect();
    Ok(SectorMesh {
        mesh,
        teeth,
        flank_nodes,
        flank_radii: half.flank_radii,
        bore_nodes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::test_models::{paper_gear, paper_pinion};
    use crate::gear::GearData;

    /// Smallest and largest corner angle (degrees) of all elements, from the edge tangents.
    fn corner_angles(mesh: &Mesh) -> (f64, f64) {
        let (mut lo, mut hi) = (180.0f64, 0.0f64);
        for e in 0..mesh.elements.len() {
            let x = mesh.element_coords(e);
            // Corners (a, b) with their two edge directions (tangents of the quadratic edges).
            for (c, d1, d2) in [
                (0, [1, 2], [3, 6]),
                (2, [1, 0], [5, 8]),
                (8, [5, 2], [7, 6]),
                (6, [7, 8], [3, 0]),
            ] {
                let t = |d: [usize; 2]| {
                    // Tangent at the corner of the edge c, d[0], d[1]: −3c + 4m − e (scaled).
                    [
                        -3.0 * x[c][0] + 4.0 * x[d[0]][0] - x[d[1]][0],
                        -3.0 * x[c][1] + 4.0 * x[d[0]][1] - x[d[1]][1],
                    ]
                };
                let (a, b) = (t(d1), t(d2));
                let cos = (a[0] * b[0] + a[1] * b[1]) / (a[0].hypot(a[1]) * b[0].hypot(b[1]));
                let ang = cos.clamp(-1.0, 1.0).acos().to_degrees();
                lo = lo.min(ang);
                hi = hi.max(ang);
            }
        }
        (lo, hi)
    }

    #[test]
    fn boundary_nodes_lie_on_the_exact_outline_bore_and_root_circle() {
        for data in [paper_pinion(), paper_gear()] {
            let gear = Gear::new(data).unwrap();
            let teeth = 3;
            let s = sector_mesh(&gear, teeth, MeshLevel::Coarse).unwrap();
            let pitch = gear.angular_pitch();
            let (ra, rf, rtif) = (gear.tip_radius(), gear.root_radius(), gear.tif_radius);
            let tol = 1e-9;
            let mut counts = [0usize; 5];
            for edge in s.mesh.boundary_edges() {
                for n in edge {
                    let [x, y] = s.mesh.nodes[n];
                    let (r, theta) = (x.hypot(y), x.atan2(y));
                    let tooth = (theta / pitch).round();
                    let local = (theta - tooth * pitch).abs();
                    let kind = if (r - data.bore_radius).abs() < tol {
                        0
                    } else if (r - rf).abs() < tol {
                        1
                    } else if tooth.abs() as usize > (teeth - 1) / 2 {
                        panic!("toothless pitch node off the root circle: r = {r}");
                    } else if (r - ra).abs() < tol && local <= gear.involute_half_angle(ra) + 1e-12
                    {
                        2
                    } else if r >= rtif - tol {
                        let err = (local - gear.involute_half_angle(r)).abs() * r;
                        assert!(err < tol, "node off the involute by {err:e} m");
                        3
                    } else {
                        let err = (local - gear.thickness_at(r) / (2.0 * r)).abs() * r;
                        assert!(err < tol, "node off the fillet by {err:e} m at r = {r}");
                        4
                    };
                    counts[kind] += 1;
                }
            }
            // Bore, root, tip, involute and fillet all carry nodes.
            assert!(counts.iter().all(|&c| c > 0), "{counts:?}");
        }
    }

    #[test]
    fn sector_meshes_have_positive_jacobians_and_sane_angles() {
        for data in [paper_pinion(), paper_gear()] {
            let gear = Gear::new(data).unwrap();
            for level in [MeshLevel::Coarse, MeshLevel::Default, MeshLevel::Fine] {
                let s = sector_mesh(&gear, 3, level).unwrap();
                let (lo, hi) = corner_angles(&s.mesh);
                eprintln!(
                    "z = {} {level:?}: {} nodes, {} elements, min det {:e}, angles {lo:.1}..{hi:.1}",
                    data.teeth,
                    s.mesh.nodes.len(),
                    s.mesh.elements.len(),
                    s.mesh.min_jacobian().0
                );
                assert!(s.mesh.min_jacobian().0 > 0.0);
                assert!(lo > 45.0 && hi < 135.0, "corner angles {lo:.1}..{hi:.1}°");
            }
        }
    }

    /// A large gear of module 2 mm with a rim of `rim` modules under the roots.
    fn large_gear(rim: f64) -> Gear {
        let m = 2e-3;
        Gear::new(GearData {
            teeth: 100,
            module: m,
            profile_shift: 0.0,
            thickness_allowance: 0.0,
            hob_tip_radius: 0.38 * m,
            tip_radius: 51.0 * m,
            root_radius: 48.75 * m,
            bore_radius: (48.75 - rim) * m,
            ..paper_pinion()
        })
        .unwrap()
    }

    #[test]
    fn a_rim_of_three_modules_meshes_on_a_large_gear_and_a_rim_of_one_is_refused() {
        // A bound relative to the bore (5 %) refused this 3 m rim of a 100-tooth gear.
        let s = sector_mesh(&large_gear(3.0), 5, MeshLevel::Default).unwrap();
        let (lo, hi) = corner_angles(&s.mesh);
        assert!(s.mesh.min_jacobian().0 > 0.0);
        assert!(lo > 45.0 && hi < 135.0, "corner angles {lo:.1}..{hi:.1}°");
        let Err(FeError::Mesh(e)) = sector_mesh(&large_gear(1.0), 5, MeshLevel::Default) else {
            panic!("a 1 m rim meshed");
        };
        assert!(
            e.contains("rim is too thin") && e.contains("2.000 mm"),
            "{e}"
        );
    }
}
