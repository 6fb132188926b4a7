//! Tooth stresses along the path of contact from the loaded contact: the root stress of both
//! gears and the Hertzian contact pressure, per mesh position, for one load.
//!
//! # Root stress
//! The FE root-stress tables ([`RootStressTable`], one per gear) hold the stress tensor at the
//! loaded-side fillet of each modelled tooth under a unit normal load at each flank point.
//! Linear elasticity superposes the contacts of a position: the fillet of gear g's tooth in pair r
//! carries σ = Σ_l P_l σ_g[o(r, l)](ε_l), summed over the loaded pairs l with normal force P_l
//! at roll ε_l on gear g's flank, o the tooth offset of [`table_offset`]. The value reported per
//! position and gear is the largest maximum principal stress over the fillet points and the
//! teeth in mesh. As for the compliance, the table's flank-normal response is used for the
//! contact normal unchanged (they differ off the path by the relief slope, a few mrad).
//!
//! # Contact stress
//! Hertz's line contact (Johnson, *Contact Mechanics*, 1985, eq. 4.45): the peak pressure
//! p₀ = √(P' E*/(π R)), P' = P/b the normal force per unit face width, 1/R = 1/ρ₁ + 1/ρ₂ with
//! ρ_i = ε_i r_bi the involute radii of curvature at the contact rolls, 1/E* = Σ(1−ν_i²)/E_i.
//! A relief kink is a slope change of a few mrad between two involute arcs of the same curvature,
//! so at a kink the involutes' curvature is used (the blunt wedge adds a pressure peak over a
//! width of the order of the Hertz width that this does not resolve). A tip corner, or a point
//! against a fillet, is not a smooth line contact: a sharp corner has no finite Hertz pressure
//! (the edge radius that sets it is not modelled), so no pressure is reported for it and the
//! position is listed in [`ToothStress::corner_positions`].

use serde::{Deserialize, Serialize};

use super::gap::ContactLocation;
use super::geometry::table_offset;
use super::lcp::MAX_PAIRS;
use super::result::{ContactPoint, SteResult};
use crate::fe::{PeakScratch, RootStressTable, contact_modulus};
use crate::gear::Pair;

/// Root and contact stress of one load over one mesh cycle (results.json: `stress` of a load).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ToothStress {
    /// Largest tensile root stress σ₁ (MPa) per position: [pinion, gear], over the teeth in
    /// mesh and the loaded-side fillet points.
    pub root_stress_mpa: Vec<[f64; 2]>,
    /// Hertzian peak pressure p₀ (MPa) per position, the largest over the loaded line contacts;
    /// null where only corner contacts carry load.
    pub contact_stress_mpa: Vec<Option<f64>>,
    /// Positions where a tip-corner or fillet contact carries load (no line contact there).
    pub corner_positions: Vec<usize>,
    /// Largest root stress over the cycle (MPa): [pinion, gear].
    pub root_stress_max_mpa: [f64; 2],
    /// Largest line-contact pressure over the cycle (MPa).
    pub contact_stress_max_mpa: f64,
}

/// Hertz peak pressure (Pa) of a line contact: normal force `force_n` (N) over `face_width`
/// (m), involute radii of curvature `rho` (m) of the two flanks, contact modulus `e_star` (Pa).
pub fn hertz_pressure(force_n: f64, face_width: f64, rho: [f64; 2], e_star: f64) -> f64 {
    let radius = rho[0] * rho[1] / (rho[0] + rho[1]);
    (force_n.max(0.0) / face_width * e_star / (std::f64::consts::PI * radius)).sqrt()
}

/// The stresses of `ste` for `pair` from the two gears' root-stress tables (pinion, gear).
pub fn tooth_stress(pair: &Pair, tables: [&RootStressTable; 2], ste: &SteResult) -> ToothStress {
    let gears = [pair.loaded_gear(0), pair.loaded_gear(1)];
    let e_star = contact_modulus(
        gears[0].data.youngs_modulus,
        gears[0].data.poisson_ratio,
        gears[1].data.youngs_modulus,
        gears[1].data.poisson_ratio,
    );
    let face_width = gears[0].data.face_width;
    let mut root_stress_mpa = Vec::with_capacity(ste.positions);
    let mut contact_stress_mpa = Vec::with_capacity(ste.positions);
    let mut corner_positions = Vec::new();
    let mut scratch = PeakScratch::default();
    let is_loaded = |c: &&ContactPoint| c.normal_force_n > 0.0;
    for (i, contacts) in ste.contact_points.iter().enumerate() {
        let n_loaded = contacts.iter().filter(is_loaded).count();
        let mut root = [0.0f64; 2];
        for (g, table) in tables.iter().enumerate() {
            // Loaded teeth first: their peak is usually the largest, and a tooth whose bound
            // stays below the largest so far cannot change the maximum, so it is skipped.
            for response in contacts
                .iter()
                .filter(is_loaded)
                .chain(contacts.iter().filter(|c| !is_loaded(c)))
            {
                let mut loads = [(0, 0.0, 0.0); MAX_PAIRS];
                for (slot, l) in loads.iter_mut().zip(contacts.iter().filter(is_loaded)) {
                    *slot = (
                        table_offset(g, response.pair, l.pair),
                        l.rolls_rad[g],
                        l.normal_force_n,
                    );
                }
                let loads = &loads[..n_loaded.min(MAX_PAIRS)];
                if table.peak_bound(loads) * 1e-6 < root[g] {
                    continue;
                }
                let peak = table.peak_with(loads, &mut scratch);
                root[g] = root[g].max(peak.stress_pa * 1e-6);
            }
        }
        root_stress_mpa.push(root);
        let line = contacts
            .iter()
            .filter(is_loaded)
            .filter(|c| c.location == ContactLocation::Flank)
            .map(|c| {
                let rho = [0, 1].map(|g| c.rolls_rad[g] * gears[g].base_radius);
                hertz_pressure(c.normal_force_n, face_width, rho, e_star) * 1e-6
            })
            .fold(None, |m: Option<f64>, p| Some(m.map_or(p, |m| m.max(p))));
        contact_stress_mpa.push(line);
        if contacts
            .iter()
            .filter(is_loaded)
            .any(|c| c.location != ContactLocation::Flank)
        {
            corner_positions.push(i);
        }
    }
    let root_stress_max_mpa =
        [0, 1].map(|g| root_stress_mpa.iter().map(|r| r[g]).fold(0.0f64, f64::max));
    let contact_stress_max_mpa = contact_stress_mpa
        .iter()
        .flatten()
        .fold(0.0f64, |a, &b| a.max(b));
    ToothStress {
        root_stress_mpa,
        contact_stress_mpa,
        corner_positions,
        root_stress_max_mpa,
        contact_stress_max_mpa,
    }
}
