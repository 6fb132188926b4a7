//! The paper's gear pair (Table 2) for unit tests across the crate. Integration tests, benches and
//! examples read `studies/paper.yaml` instead.

use super::{GearData, Pair};

/// The paper's pinion (Table 2).
pub fn paper_pinion() -> GearData {
    GearData {
        teeth: 28,
        module: 3e-3,
        pressure_angle: 20f64.to_radians(),
        profile_shift: 1.927e-3,
        thickness_allowance: 0.0,
        face_width: 20e-3,
        hob_tip_radius: 0.9e-3,
        tip_radius: 93.1e-3 / 2.0,
        root_radius: 79.1e-3 / 2.0,
        bore_radius: 20e-3,
        mass: 0.71681,
        inertia: 0.0008076,
        youngs_modulus: 206e9,
        poisson_ratio: 0.3,
    }
}

/// The paper's gear (Table 2).
pub fn paper_gear() -> GearData {
    GearData {
        teeth: 43,
        profile_shift: 2.748e-3,
        tip_radius: 139.7e-3 / 2.0,
        root_radius: 126.2e-3 / 2.0,
        mass: 1.9823,
        inertia: 0.0047762,
        ..paper_pinion()
    }
}

/// The paper's pair at its 111 mm center distance.
pub fn paper_pair() -> Pair {
    Pair::new(paper_pinion(), paper_gear(), 111e-3).unwrap()
}
