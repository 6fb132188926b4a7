//! How many tooth pairs can carry load at once, and how many teeth the FE model needs for that.
//!
//! Under load the teeth deflect by about the STE δ, so a tip corner keeps touching the mate past
//! the end of the theoretical path (and a mate's corner before its start) until its unloaded gap
//! (`tip_path.rs`) exceeds δ. Before any FE model exists, δ is estimated from the ISO 6336-1
//! single-pair stiffness c′ ([`Pair::iso_single_pair_stiffness`]) as the deflection of the
//! ⌊ε_α⌋ pairs that carry the load when a pair leaves the path: δ = F/(max(⌊ε_α⌋, 1) c′ b). That
//! is an upper estimate (the relieved or stiffer real mesh deflects less), which is the safe side
//! for sizing the model. Each extension is capped at half a base pitch, the contact analysis's
//! search range for corner contacts. The load-extended contact ratio is
//! ε_L = ε_α + (d_pinion + d_gear)/p_b.
//!
//! At most ⌈ε_L⌉ pairs are loaded at once, so the compliance tables must couple tooth offsets up
//! to ⌈ε_L⌉ − 1 on either side of the loaded tooth: the FE model needs 2⌈ε_L⌉ − 1 teeth
//! ([`LoadedContact::sector_teeth`]), 3 for ε_L ≤ 2, 5 for ε_L ≤ 3. The convergence tests check
//! that two more teeth change the STE by less than 2 % for contact ratios up to 2.5.

use serde::Serialize;

use super::pair::Pair;

/// The load-extended contact of a pair at its largest load.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LoadedContact {
    /// ε_L, the contact ratio with the extensions under load.
    pub ratio: f64,
    /// Extension (m along the line of action) past the end of the path on the pinion tip and
    /// before its start on the gear tip.
    pub extension: [f64; 2],
    /// The deflection δ (m) assumed.
    pub deflection: f64,
    /// The torque (N m) it was estimated at.
    pub torque: f64,
}

impl LoadedContact {
    /// Tooth pairs that can be loaded at once, ⌈ε_L⌉.
    pub fn pairs(&self) -> usize {
        (self.ratio - 1e-9).ceil().max(1.0) as usize
    }

    /// Teeth the FE model of a gear needs so that every loaded pair is coupled to every other,
    /// 2⌈ε_L⌉ − 1 (at least 3).
    pub fn sector_teeth(&self) -> usize {
        (2 * self.pairs() - 1).max(3)
    }
}

impl Pair {
    /// The load-extended contact at pinion torque `torque` (N m).
    pub fn loaded_contact(&self, torque: f64) -> LoadedContact {
        let force = torque / self.gears[0].base_radius;
        let pairs = self.contact_ratio.floor().max(1.0);
        let stiffness = self.iso_single_pair_stiffness(force) * 1e9; // N/m per m of face width
        let deflection = force / (pairs * stiffness * self.contact_face_width());
        let limit = 0.5 * self.base_pitch;
        let extension = [0, 1].map(|i| self.tip_path(i).extension(deflection, limit));
        LoadedContact {
            ratio: self.contact_ratio + (extension[0] + extension[1]) / self.base_pitch,
            extension,
            deflection,
            torque,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_data::paper_pair;
    use super::*;

    #[test]
    fn the_paper_pair_needs_three_teeth_at_its_nominal_load() {
        let pair = paper_pair();
        let loaded = pair.loaded_contact(470.0);
        eprintln!("{loaded:?}");
        assert!(loaded.ratio > pair.contact_ratio && loaded.ratio < 2.0);
        assert_eq!(loaded.sector_teeth(), 3);
        // More load, more extension.
        assert!(pair.loaded_contact(940.0).ratio > loaded.ratio);
    }

    #[test]
    fn sector_teeth_follow_the_pairs_in_contact() {
        let at = |ratio| LoadedContact {
            ratio,
            extension: [0.0; 2],
            deflection: 0.0,
            torque: 0.0,
        };
        assert_eq!(at(1.3).sector_teeth(), 3);
        assert_eq!(at(2.0).sector_teeth(), 3);
        assert_eq!(at(2.01).sector_teeth(), 5);
        assert_eq!(at(2.9).sector_teeth(), 5);
        assert_eq!(at(3.2).sector_teeth(), 7);
    }
}
