//! Tooth stiffness of ISO 6336-1:2019, §9 (method B): the standard's empirical single-pair
//! stiffness c′ and mesh stiffness c_γα, in N/(mm µm) of face width.
//!
//! q′ = C1 + C2/z1 + C3/z2 + C4 x1 + C5 x1/z1 + C6 x2 + C7 x2/z2 + C8 x1² + C9 x2² (mm µm/N),
//! with C1…C9 = 0.04723, 0.15551, 0.25791, −0.00635, −0.11654, −0.00193, −0.24188, 0.00529,
//! 0.00182 (eq. 49, Table 8); c_th′ = 1/q′; c′ = c_th′ C_M C_R C_B (eq. 47) with C_M = 0.8,
//! C_R = 1 (solid disc), C_B = ½ Σ_i [1 + 0.5 (1.2 − h_fP,i/m)] [1 − 0.02 (20° − α)] with h_fP
//! the basic rack's dedendum (the nominal cutter addendum r + x m − r_f), times (F/b / 100)^0.25 below 100 N/mm;
//! c_γα = c′ (0.75 ε_α + 0.25) (eq. 51). For other materials than steel on steel both scale by
//! E/E_st, E = 2 E1 E2/(E1 + E2), E_st = 206 GPa.
//!
//! Used for an estimate of the teeth's deflection before any FE model exists (the loaded contact
//! ratio that sizes the FE sector) and as a published reference in tests. It does not know the
//! tooth height beyond h_fP, so it is a coarse reference for high-contact-ratio teeth.

use super::pair::Pair;

const C: [f64; 9] = [
    0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182,
];

/// E_st of ISO 6336-1 (Pa).
const STEEL_MODULUS: f64 = 206e9;

impl Pair {
    /// ISO 6336-1 single-pair stiffness c′ (N/(mm µm)) at the line load `force`/b (N over the
    /// common face width).
    pub fn iso_single_pair_stiffness(&self, force: f64) -> f64 {
        let [p, g] = &self.gears;
        let (z1, z2) = (p.teeth() as f64, g.teeth() as f64);
        let (x1, x2) = (p.shift_coefficient, g.shift_coefficient);
        let q = C[0]
            + C[1] / z1
            + C[2] / z2
            + C[3] * x1
            + C[4] * x1 / z1
            + C[5] * x2
            + C[6] * x2 / z2
            + C[7] * x1 * x1
            + C[8] * x2 * x2;
        let alpha_deg = p.data.pressure_angle.to_degrees();
        let c_b = self
            .gears
            .iter()
            .map(|gear| {
                // The basic rack's dedendum: the nominal one, before any thickness allowance.
                let m = gear.data.module;
                let h_fp = gear.reference_radius + gear.shift_coefficient * m - gear.root_radius();
                (1.0 + 0.5 * (1.2 - h_fp / m)) * (1.0 - 0.02 * (20.0 - alpha_deg))
            })
            .sum::<f64>()
            / 2.0;
        let (e1, e2) = (p.data.youngs_modulus, g.data.youngs_modulus);
        let material = 2.0 * e1 * e2 / (e1 + e2) / STEEL_MODULUS;
        let line_load = force / self.contact_face_width() * 1e-3; // N/mm
        let light = (line_load / 100.0).min(1.0).powf(0.25);
        0.8 * c_b * material * light / q
    }

    /// ISO 6336-1 mean mesh stiffness c_γα = c′ (0.75 ε_α + 0.25) (N/(mm µm)).
    pub fn iso_mesh_stiffness(&self, force: f64) -> f64 {
        self.iso_single_pair_stiffness(force) * (0.75 * self.contact_ratio + 0.25)
    }

    /// The face width both gears load: the smaller of the two.
    pub fn contact_face_width(&self) -> f64 {
        self.gears[0]
            .data
            .face_width
            .min(self.gears[1].data.face_width)
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_data::paper_pair;

    #[test]
    fn the_paper_pair_gets_the_hand_computed_iso_values() {
        // By hand: q′ = 0.04882 mm µm/N (x1 = 0.6423, x2 = 0.9160), c_th′ = 20.48;
        // C_B = ½[(1 + 0.5(1.2 − 1.459)) + (1 + 0.5(1.2 − 1.383))] = 0.8896; c′ = 20.48 · 0.8 ·
        // 0.8896 = 14.58 N/(mm µm); c_γα = c′ (0.75 · 1.28565 + 0.25) = 17.70.
        let pair = paper_pair();
        let force = 470.0 / pair.gears[0].base_radius;
        let c = pair.iso_single_pair_stiffness(force);
        assert!((c - 14.58).abs() < 0.02, "{c}");
        let cg = pair.iso_mesh_stiffness(force);
        assert!((cg - 17.70).abs() < 0.03, "{cg}");
        // Below 100 N/mm the stiffness drops with the fourth root of the line load.
        let light = pair.iso_single_pair_stiffness(50.0 * 20.0);
        assert!((light / c - 0.5f64.powf(0.25)).abs() < 1e-12);
    }
}
