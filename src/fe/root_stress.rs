//! Root-stress influence table of one gear: the stress at the fillet surface of the loaded side
//! of every modelled tooth under a unit load at each flank sample point, from the same FE solve as
//! the compliance table ([`super::GearCompliance`]).
//!
//! # What is computed
//! For the unit normal load at flank point k of the loaded tooth (tooth 0, the load vectors of
//! [`super::gear_compliance`]) and each surface point p of the loaded-side (x > 0) lower outline of
//! tooth o — the trochoidal fillet from the TIF down to the root circle, and the root circle to
//! the middle of the tooth space — the in-plane stress tensor σ = D ε(u_k) in the frame of tooth
//! o, in Pa per N of total force over the face width. Linear elasticity makes the stress of any
//! load set the sum Σ F_j σ_j ([`RootStressTable::peak`]); the reported value is the largest
//! maximum principal stress σ₁ = (σ_xx + σ_yy)/2 + √(((σ_xx − σ_yy)/2)² + σ_xy²) over the points,
//! the tensile root stress of the fillet on the loaded side (where a bending fatigue crack
//! starts; ISO 6336-3 §4, Niemann–Winter vol. 2 §21).
//!
//! # How the peak is located
//! The points are the fillet and root-circle boundary edges of the mesh, each sampled at five
//! points (its three nodes and the quarter points), the stress taken from the derivatives of the
//! Q9 displacement field of the element that owns the edge at the surface itself — no
//! extrapolation from Gauss points — and averaged where two edges share a node. The surface
//! is traction free, so σ₁ there is the tangential stress; the normal and shear components the
//! FE leaves at the surface are part of its discretisation error, which the convergence test
//! bounds (default → fine mesh). The peak is the largest point value, not interpolated further:
//! with 6 (default) or 10 (fine) elements along the fillet the points are 1/24 to 1/40 of the
//! fillet apart, where σ₁ is flat around its maximum.
//!
//! # What it neglects
//! The load is applied along the flank normal (the line of action) at the flank point: the
//! Hertzian pressure distribution and friction are left out, as in ISO 6336-3; both matter at
//! the flank, not at the fillet (Saint-Venant). The contact analysis applies its normal forces
//! along the same direction, as it does for the compliance.
//!
//! # References
//! ISO 6336-3:2019, *Calculation of load capacity of spur and helical gears — Part 3: Calculation
//! of tooth bending strength* (method B: the nominal root stress σ_F0 = F_t/(b m_n) Y_F Y_S).
//! O. C. Zienkiewicz, R. L. Taylor, *The Finite Element Method*, vol. 1, 6th ed., 2005, §14
//! (stress recovery).

use std::sync::OnceLock;

use serde::{Deserialize, Serialize};

use super::mesh::Mesh;
use super::sector::SectorMesh;
use super::{FeError, element};
use crate::gear::{Gear, rotate};

/// Samples per fillet edge, in the edge parameter t ∈ [−1, 1].
const EDGE_SAMPLES: [f64; 5] = [-1.0, -0.5, 0.0, 0.5, 1.0];

/// Stress influence table of the loaded-side fillet of one gear.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RootStressTable {
    /// Roll angles (rad) of the flank load points, those of the compliance table.
    pub rolls: Vec<f64>,
    /// Tooth offsets whose fillets are held, ascending, containing 0 (as in the compliance).
    pub offsets: Vec<i32>,
    /// Surface points of the fillet and root in the tooth frame (m), from the TIF to the middle
    /// of the space.
    pub points: Vec<[f64; 2]>,
    /// `values[(o * n + k) * p + i]` = (σ_xx, σ_yy, σ_xy) in Pa/N in the frame of tooth
    /// `offsets[o]` at point i under a unit load at roll k of tooth 0; n = `rolls.len()`,
    /// p = `points.len()`.
    pub values: Vec<[f64; 3]>,
    /// Per load column, a bound on σ₁ over its points (derived from `values` on first use).
    #[serde(skip)]
    column_bounds: ColumnBounds,
}

/// `max_i (|mean| + |Δ/2| + |σ_xy|)` of each column (o, k) of the table, computed once: it bounds
/// σ₁ ≤ mean + √((Δ/2)² + σ_xy²) at every point, so [`RootStressTable::peak_bound`] can rule a
/// tooth out without superposing its fillet. Derived data, so it takes no part in equality.
#[derive(Debug, Clone, Default)]
struct ColumnBounds(OnceLock<Vec<f64>>);

impl PartialEq for ColumnBounds {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// Relative margin, far above a few ulps of rounding, by which a point is kept as a candidate.
const ROUNDING_MARGIN: f64 = 1e-12;

/// Reusable buffers of [`RootStressTable::peak_with`]: the superposed tensor and an upper bound
/// of σ₁ at every point.
#[derive(Debug, Default)]
pub struct PeakScratch {
    sums: Vec<[f64; 3]>,
    upper: Vec<f64>,
}

/// The mean, half difference and shear of an in-plane tensor (σ_xx, σ_yy, σ_xy): σ₁ = mean +
/// √(half² + shear²).
fn parts(s: &[f64; 3]) -> (f64, f64, f64) {
    (0.5 * (s[0] + s[1]), 0.5 * (s[0] - s[1]), s[2])
}

/// Largest maximum principal stress of a set of point tensors, and where.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilletPeak {
    /// σ₁ (Pa).
    pub stress_pa: f64,
    /// Index into [`RootStressTable::points`].
    pub point: usize,
}

/// Maximum principal stress of the in-plane tensor (σ_xx, σ_yy, σ_xy).
pub fn max_principal(s: [f64; 3]) -> f64 {
    let (mean, half, shear) = parts(&s);
    mean + half.hypot(shear)
}

impl RootStressTable {
    /// Number of load points.
    pub fn n(&self) -> usize {
        self.rolls.len()
    }

    /// The largest maximum principal stress over the fillet points of tooth 0 under `loads`:
    /// (table offset, roll angle of the load on its flank, normal force in N), each read from the
    /// table of the tooth `offset` away, linearly between load samples and clamped to the sampled
    /// range (offsets not held contribute nothing).
    pub fn peak(&self, loads: &[(i32, f64, f64)]) -> FilletPeak {
        self.peak_with(loads, &mut PeakScratch::default())
    }

    /// [`Self::peak`] with a caller's scratch buffer: the contact analysis calls it per position,
    /// tooth and gear, so it neither allocates nor searches per point. Load by load, the two
    /// table columns that bracket the roll are added over all points at once (contiguous, so the
    /// loop vectorizes); each point sums its loads in the given order, as a point-by-point loop
    /// would, so the result is the same to the last bit.
    pub fn peak_with(&self, loads: &[(i32, f64, f64)], scratch: &mut PeakScratch) -> FilletPeak {
        let (n, p) = (self.n(), self.points.len());
        let PeakScratch { sums, upper } = scratch;
        sums.clear();
        sums.resize(p, [0.0; 3]);
        for &(offset, roll, force) in loads {
            let Some(o) = self.offsets.iter().position(|&x| x == offset) else {
                continue;
            };
            let (k, t) = self.locate(roll);
            let k1 = (k + 1).min(n - 1);
            let a = self.values[(o * n + k) * p..][..p].as_flattened();
            let b = self.values[(o * n + k1) * p..][..p].as_flattened();
            for ((s, a), b) in sums.as_flattened_mut().iter_mut().zip(a).zip(b) {
                *s += force * ((1.0 - t) * a + t * b);
            }
        }
        // Exact σ₁ (a hypot) only where it can reach the peak. σ₁ by a plain square root is
        // within a few ulps of it, so that value plus a margin far above the rounding bounds the
        // exact σ₁ from above, and less the margin from below: the largest lower bound is a floor
        // under the peak, and only points whose upper bound reaches the floor can hold it.
        upper.clear();
        let mut floor = f64::NEG_INFINITY;
        for s in sums.iter() {
            let (mean, half, shear) = parts(s);
            let sigma = mean + (half * half + shear * shear).sqrt();
            let margin = ROUNDING_MARGIN * (mean.abs() + half.abs() + shear.abs());
            floor = floor.max(sigma - margin);
            upper.push(sigma + margin);
        }
        let mut best = FilletPeak {
            stress_pa: f64::NEG_INFINITY,
            point: 0,
        };
        for (i, (s, &bound)) in sums.iter().zip(upper.iter()).enumerate() {
            if bound < floor {
                continue;
            }
            let sigma = max_principal(*s);
            if sigma > best.stress_pa {
                best = FilletPeak {
                    stress_pa: sigma,
                    point: i,
                };
            }
        }
        best
    }

    /// An upper bound of [`Self::peak`]`(loads)` for non-negative forces, from the column bounds
    /// alone: Σ_l F_l · max(bound of the two columns that bracket roll l), widened past rounding.
    pub fn peak_bound(&self, loads: &[(i32, f64, f64)]) -> f64 {
        let (n, p) = (self.n(), self.points.len());
        let bounds = self.column_bounds.0.get_or_init(|| {
            self.values
                .chunks(p)
                .map(|column| {
                    column
                        .iter()
                        .map(|s| {
                            (0.5 * (s[0] + s[1])).abs() + (0.5 * (s[0] - s[1])).abs() + s[2].abs()
                        })
                        .fold(0.0, f64::max)
                })
                .collect()
        });
        let sum: f64 = loads
            .iter()
            .filter_map(|&(offset, roll, force)| {
                let o = self.offsets.iter().position(|&x| x == offset)?;
                let (k, _) = self.locate(roll);
                let k1 = (k + 1).min(n - 1);
                Some(force * bounds[o * n + k].max(bounds[o * n + k1]))
            })
            .sum();
        sum * (1.0 + ROUNDING_MARGIN)
    }

    /// Whether the table is internally consistent and finite (used to reject corrupt caches).
    pub fn is_consistent(&self) -> bool {
        let n = self.n();
        n >= 2
            && self.rolls.windows(2).all(|w| w[1] > w[0])
            && self.offsets.contains(&0)
            && self.offsets.windows(2).all(|w| w[1] > w[0])
            && !self.points.is_empty()
            && self.values.len() == self.offsets.len() * n * self.points.len()
            && self
                .values
                .iter()
                .flatten()
                .chain(self.points.iter().flatten())
                .all(|v| v.is_finite())
    }

    /// Interval index and fraction of `roll` in the load grid, clamped.
    fn locate(&self, roll: f64) -> (usize, f64) {
        let n = self.n();
        let (first, last) = (self.rolls[0], self.rolls[n - 1]);
        let step = (last - first) / (n - 1) as f64;
        let s = ((roll - first) / step).clamp(0.0, (n - 1) as f64);
        let i = (s.floor() as usize).min(n - 2);
        (i, s - i as f64)
    }
}

/// A sample point of a fillet edge: its element, reference coordinates and place in the tooth
/// frame.
struct EdgeSample {
    element: usize,
    at: [f64; 2],
    point: [f64; 2],
}

/// Reference coordinates of parameter t along side `side` of the element (the sides of
/// [`Mesh::boundary_edges`], in element order).
fn side_point(side: usize, t: f64) -> [f64; 2] {
    match side {
        0 => [t, -1.0],
        1 => [1.0, t],
        2 => [-t, 1.0],
        _ => [-1.0, -t],
    }
}

/// Element sides that lie on the mesh boundary, as (element, side).
fn boundary_sides(mesh: &Mesh) -> Vec<(usize, usize)> {
    const SIDES: [[usize; 3]; 4] = [[0, 1, 2], [2, 5, 8], [8, 7, 6], [6, 3, 0]];
    let key = |el: &[usize; 9], s: usize| {
        let (a, b) = (el[SIDES[s][0]], el[SIDES[s][2]]);
        (a.min(b), a.max(b), el[SIDES[s][1]])
    };
    let mut count = std::collections::HashMap::new();
    for el in &mesh.elements {
        for s in 0..4 {
            *count.entry(key(el, s)).or_insert(0usize) += 1;
        }
    }
    let mut out = Vec::new();
    for (e, el) in mesh.elements.iter().enumerate() {
        for s in 0..4 {
            if count[&key(el, s)] == 1 {
                out.push((e, s));
            }
        }
    }
    out
}

/// The sample points of the loaded-side lower outline of tooth `offset`, ordered from the TIF
/// to the middle of the space (by polar angle in the tooth frame, which grows monotonically
/// along that outline), each with every element edge that holds it.
fn fillet_samples(
    gear: &Gear,
    mesh: &Mesh,
    sides: &[(usize, usize)],
    offset: i32,
) -> Vec<Vec<EdgeSample>> {
    let to_tooth = offset as f64 * gear.angular_pitch();
    let tol = 1e-9 * gear.tip_radius();
    let half_space = 0.5 * gear.angular_pitch();
    let in_region = |p: [f64; 2]| {
        let r = p[0].hypot(p[1]);
        let theta = p[0].atan2(p[1]);
        r <= gear.tif_radius + tol
            && r >= gear.root_radius() - tol
            && theta > 0.0
            && theta <= half_space + 1e-9
    };
    let mut samples: Vec<EdgeSample> = Vec::new();
    for &(e, side) in sides {
        let x = mesh.element_coords(e);
        let local = |t: f64| {
            let at = side_point(side, t);
            let (n, _) = element::shape(at[0], at[1]);
            let mut p = [0.0; 2];
            for i in 0..9 {
                p[0] += n[i] * x[i][0];
                p[1] += n[i] * x[i][1];
            }
            (at, rotate(p, to_tooth))
        };
        if !EDGE_SAMPLES.iter().all(|&t| in_region(local(t).1)) {
            continue;
        }
        samples.extend(EDGE_SAMPLES.iter().map(|&t| {
            let (at, point) = local(t);
            EdgeSample {
                element: e,
                at,
                point,
            }
        }));
    }
    samples.sort_by(|a, b| {
        let angle = |p: [f64; 2]| p[0].atan2(p[1]);
        angle(a.point).total_cmp(&angle(b.point))
    });
    let mut groups: Vec<Vec<EdgeSample>> = Vec::new();
    for s in samples {
        match groups.last_mut() {
            Some(g) if (g[0].point[0] - s.point[0]).hypot(g[0].point[1] - s.point[1]) < tol => {
                g.push(s)
            }
            _ => groups.push(vec![s]),
        }
    }
    groups
}

/// The root-stress table of `gear` on `sector` from the solutions of the unit flank loads at
/// `rolls` (`solutions[k]` the nodal displacements of load k), with elasticity matrix `d`.
pub(super) fn root_stress_table(
    gear: &Gear,
    sector: &SectorMesh,
    d: &[[f64; 3]; 3],
    rolls: &[f64],
    offsets: &[i32],
    solutions: &[Vec<f64>],
) -> Result<RootStressTable, FeError> {
    let mesh = &sector.mesh;
    let sides = boundary_sides(mesh);
    let per_tooth: Vec<_> = offsets
        .iter()
        .map(|&o| fillet_samples(gear, mesh, &sides, o))
        .collect();
    let zero = offsets
        .iter()
        .position(|&o| o == 0)
        .expect("offsets contain 0");
    let points: Vec<[f64; 2]> = per_tooth[zero].iter().map(|g| g[0].point).collect();
    if points.is_empty() || per_tooth.iter().any(|g| g.len() != points.len()) {
        return Err(FeError::Mesh(format!(
            "the loaded-side fillets of the modelled teeth carry {:?} surface points, not the same number on each",
            per_tooth.iter().map(Vec::len).collect::<Vec<_>>()
        )));
    }
    let mut values = Vec::with_capacity(offsets.len() * rolls.len() * points.len());
    for (&o, groups) in offsets.iter().zip(&per_tooth) {
        // Tensor into the frame of tooth o: rotate by +o·pitch (σ' = R σ Rᵀ).
        let (s, c) = (o as f64 * gear.angular_pitch()).sin_cos();
        for u in solutions {
            for group in groups {
                let mut sum = [0.0; 3];
                for sample in group {
                    let x = mesh.element_coords(sample.element);
                    let ue = mesh.elements[sample.element].map(|n| [u[2 * n], u[2 * n + 1]]);
                    let eps = element::strain(&x, &ue, sample.at[0], sample.at[1])
                        .expect("the mesh has positive Jacobians (checked when it was built)");
                    for r in 0..3 {
                        sum[r] += d[r][0] * eps[0] + d[r][1] * eps[1] + d[r][2] * eps[2];
                    }
                }
                let m = group.len() as f64;
                let [sx, sy, sxy] = sum.map(|v| v / m);
                values.push([
                    c * c * sx + s * s * sy - 2.0 * s * c * sxy,
                    s * s * sx + c * c * sy + 2.0 * s * c * sxy,
                    s * c * (sx - sy) + (c * c - s * s) * sxy,
                ]);
            }
        }
    }
    Ok(RootStressTable {
        rolls: rolls.to_vec(),
        offsets: offsets.to_vec(),
        points,
        values,
        column_bounds: ColumnBounds::default(),
    })
}

#[cfg(test)]
mod tests {
    use rand::RngExt;
    use rand_chacha::ChaCha8Rng;
    use rand_chacha::rand_core::SeedableRng;

    use super::*;

    /// A table of random tensors over 3 offsets, 7 load rolls and 40 points.
    fn random_table(rng: &mut ChaCha8Rng) -> RootStressTable {
        let (offsets, n, p) = (vec![-1, 0, 1], 7, 40);
        RootStressTable {
            rolls: (0..n).map(|k| 0.1 + 0.05 * k as f64).collect(),
            points: (0..p).map(|i| [i as f64, 0.0]).collect(),
            values: (0..offsets.len() * n * p)
                .map(|_| [(); 3].map(|_| rng.random_range(-1e6..1e6)))
                .collect(),
            offsets,
            column_bounds: ColumnBounds::default(),
        }
    }

    /// The superposition point by point, as written before `peak_with`: the reference.
    fn point_by_point(table: &RootStressTable, loads: &[(i32, f64, f64)]) -> FilletPeak {
        let (n, p) = (table.n(), table.points.len());
        let mut best = FilletPeak {
            stress_pa: f64::NEG_INFINITY,
            point: 0,
        };
        for i in 0..p {
            let mut s = [0.0; 3];
            for &(offset, roll, force) in loads {
                let Some(o) = table.offsets.iter().position(|&x| x == offset) else {
                    continue;
                };
                let (k, t) = table.locate(roll);
                let k1 = (k + 1).min(n - 1);
                let (a, b) = (
                    table.values[(o * n + k) * p + i],
                    table.values[(o * n + k1) * p + i],
                );
                for c in 0..3 {
                    s[c] += force * ((1.0 - t) * a[c] + t * b[c]);
                }
            }
            let sigma = max_principal(s);
            if sigma > best.stress_pa {
                best = FilletPeak {
                    stress_pa: sigma,
                    point: i,
                };
            }
        }
        best
    }

    #[test]
    fn the_pruned_peak_is_the_point_by_point_peak_to_the_bit_and_within_its_bound() {
        let mut rng = ChaCha8Rng::seed_from_u64(23);
        let mut scratch = PeakScratch::default();
        for _ in 0..200 {
            let table = random_table(&mut rng);
            let count = rng.random_range(0..=3);
            let loads: Vec<_> = (0..count)
                .map(|_| {
                    let offset = rng.random_range(-2..=2);
                    (
                        offset,
                        rng.random_range(0.0..0.5),
                        rng.random_range(0.0..5e3),
                    )
                })
                .collect();
            let reference = point_by_point(&table, &loads);
            let peak = table.peak_with(&loads, &mut scratch);
            assert_eq!(peak.stress_pa.to_bits(), reference.stress_pa.to_bits());
            assert_eq!(peak.point, reference.point);
            assert!(peak.stress_pa <= table.peak_bound(&loads), "{loads:?}");
        }
    }
}
