//! Mass and polar moment of inertia of a gear body when the study does not give them: the solid
//! disc between the bore and the reference (pitch) circle, of the gear's face width,
//! m = ρ π (r² − r_bore²) b and I = m (r² + r_bore²)/2.
//!
//! The teeth above the pitch circle and the spaces below it roughly cancel; hubs, webs and
//! shafts are not included. The paper's pinion (Table 2: 0.7168 kg, 8.076e-4 kg m²) comes out
//! 6 % and 10 % lighter (test), so the estimate suits a first study, not a final one.

/// Density of steel (kg/m³) when the study gives none.
pub const STEEL_DENSITY: f64 = 7850.0;

/// (mass kg, polar moment of inertia kg m²) of a solid disc of `density` (kg/m³) from
/// `bore_radius` to `radius`, `width` wide (m).
pub fn solid_disc(radius: f64, bore_radius: f64, width: f64, density: f64) -> (f64, f64) {
    let (r2, b2) = (radius * radius, bore_radius * bore_radius);
    let mass = density * std::f64::consts::PI * (r2 - b2) * width;
    (mass, 0.5 * mass * (r2 + b2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_pinion_disc_is_close_to_table_2() {
        // r = 42 mm, bore 20 mm, b = 20 mm: m = 7850 π (0.042² − 0.02²) 0.02 = 0.6728 kg,
        // I = m (0.042² + 0.02²)/2 = 7.279e-4 kg m².
        let (m, i) = solid_disc(42e-3, 20e-3, 20e-3, STEEL_DENSITY);
        assert!((m - 0.6728).abs() < 1e-4, "{m}");
        assert!((i - 7.279e-4).abs() < 1e-7, "{i}");
        assert!((m / 0.71681 - 1.0).abs() < 0.07 && (i / 0.0008076 - 1.0).abs() < 0.11);
    }
}
