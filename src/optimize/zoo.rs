//! Reference problems with known optima, shared by the tests and the benches.
//!
//! - [`Sphere`]: `f = Σ x_i²`, minimum 0 at 0.
//! - [`ShiftedSphere`]: `f = Σ (x_i − s_i)²`, minimum 0 at the shift s (not a grid point or
//!   the box's centre, so an optimizer cannot hit it by symmetry).
//! - [`Rosenbrock`]: `f = Σ_{i<n−1} 100 (x_{i+1} − x_i²)² + (1 − x_i)²`, minimum 0 at
//!   (1, …, 1), a curved narrow valley.
//! - [`Rastrigin`]: `f = 10n + Σ (x_i² − 10 cos 2π x_i)`, minimum 0 at 0, a local minimum
//!   near every integer point (≈ Σ k_i² there), box `[−5.12, 5.12]ⁿ`.
//! - [`Ellipsoid`]: `f = Σ κ^{i/(n−1)} z_i²`, `z = R (x − s)`, condition number κ, a fixed
//!   rotation R and shift s: minimum 0 at s.

use nalgebra::{DMatrix, DVector};

use super::Objective;

/// `f = Σ x_i²`.
pub struct Sphere {
    /// Number of parameters.
    pub dim: usize,
}

impl Objective for Sphere {
    fn dim(&self) -> usize {
        self.dim
    }
    fn evaluate(&self, x: &[f64]) -> Result<f64, String> {
        Ok(x.iter().map(|v| v * v).sum())
    }
}

/// The shift `s_i = 3 sin(1.7 i + 1)` of [`ShiftedSphere`] and [`Ellipsoid`], inside `[−3, 3]`.
fn shift(dim: usize) -> Vec<f64> {
    (0..dim)
        .map(|i| 3.0 * (1.7 * i as f64 + 1.0).sin())
        .collect()
}

/// `f = Σ (x_i − s_i)²`.
pub struct ShiftedSphere {
    shift: Vec<f64>,
}

impl ShiftedSphere {
    /// The shifted sphere of `dim` parameters.
    pub fn new(dim: usize) -> Self {
        Self { shift: shift(dim) }
    }

    /// The minimizer s.
    pub fn optimum(&self) -> Vec<f64> {
        self.shift.clone()
    }
}

impl Objective for ShiftedSphere {
    fn dim(&self) -> usize {
        self.shift.len()
    }
    fn evaluate(&self, x: &[f64]) -> Result<f64, String> {
        Ok(x.iter()
            .zip(&self.shift)
            .map(|(v, s)| (v - s).powi(2))
            .sum())
    }
}

/// `f = Σ_{i<n−1} 100 (x_{i+1} − x_i²)² + (1 − x_i)²`.
pub struct Rosenbrock {
    /// Number of parameters, ≥ 2.
    pub dim: usize,
}

impl Objective for Rosenbrock {
    fn dim(&self) -> usize {
        self.dim
    }
    fn evaluate(&self, x: &[f64]) -> Result<f64, String> {
        Ok(x.windows(2)
            .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
            .sum())
    }
}

/// `f = 10n + Σ (x_i² − 10 cos 2π x_i)`.
pub struct Rastrigin {
    /// Number of parameters.
    pub dim: usize,
}

impl Objective for Rastrigin {
    fn dim(&self) -> usize {
        self.dim
    }
    fn evaluate(&self, x: &[f64]) -> Result<f64, String> {
        Ok(10.0 * x.len() as f64
            + x.iter()
                .map(|v| v * v - 10.0 * (2.0 * std::f64::consts::PI * v).cos())
                .sum::<f64>())
    }
}

/// `f = Σ κ^{i/(n−1)} z_i²`, `z = R (x − s)`.
pub struct Ellipsoid {
    rotation: DMatrix<f64>,
    shift: DVector<f64>,
    scales: Vec<f64>,
}

impl Ellipsoid {
    /// The ellipsoid of `dim ≥ 2` parameters and condition number `condition`, with the shift
    /// `s_i = 3 sin(1.7 i + 1)` (inside `[−3, 3]`) and R the orthogonal factor of the QR
    /// decomposition of `A_ij = sin(i n + j + 1)`: fixed, dense, reproducible.
    pub fn new(dim: usize, condition: f64) -> Self {
        assert!(dim >= 2, "an ellipsoid needs two axes");
        let a = DMatrix::from_fn(dim, dim, |i, j| ((i * dim + j + 1) as f64).sin());
        Self {
            rotation: a.qr().q(),
            shift: DVector::from_vec(shift(dim)),
            scales: (0..dim)
                .map(|i| condition.powf(i as f64 / (dim - 1) as f64))
                .collect(),
        }
    }

    /// The minimizer s.
    pub fn optimum(&self) -> Vec<f64> {
        self.shift.iter().copied().collect()
    }
}

impl Objective for Ellipsoid {
    fn dim(&self) -> usize {
        self.shift.len()
    }
    fn evaluate(&self, x: &[f64]) -> Result<f64, String> {
        let z = &self.rotation * (DVector::from_column_slice(x) - &self.shift);
        Ok(z.iter().zip(&self.scales).map(|(z, s)| s * z * z).sum())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ellipsoid_is_zero_at_its_shift_and_has_the_stated_condition() {
        let e = Ellipsoid::new(8, 1e4);
        assert!(e.evaluate(&e.optimum()).unwrap() < 1e-28);
        let r = &e.rotation;
        assert!((r.transpose() * r - DMatrix::identity(8, 8)).norm() < 1e-13);
        // Steps of unit length along the first and last rotated axes from the optimum.
        let axis = |k: usize| -> Vec<f64> {
            let dir = r.row(k).transpose();
            (0..8).map(|i| e.shift[i] + dir[i]).collect()
        };
        assert!((e.evaluate(&axis(0)).unwrap() - 1.0).abs() < 1e-12);
        assert!((e.evaluate(&axis(7)).unwrap() - 1e4).abs() < 1e-8);
    }

    #[test]
    fn shifted_sphere_and_rosenbrock_vanish_at_their_optima_only() {
        let s = ShiftedSphere::new(8);
        assert_eq!(s.evaluate(&s.optimum()).unwrap(), 0.0);
        assert_eq!(
            s.evaluate(&[0.0; 8]).unwrap(),
            shift(8).iter().map(|v| v * v).sum::<f64>()
        );
        let r = Rosenbrock { dim: 8 };
        assert_eq!(r.evaluate(&[1.0; 8]).unwrap(), 0.0);
        // By hand at 0: each of the 7 terms is (1 − 0)² = 1.
        assert_eq!(r.evaluate(&[0.0; 8]).unwrap(), 7.0);
    }

    #[test]
    fn rastrigin_vanishes_at_zero_and_has_local_minima_near_integers() {
        let f = Rastrigin { dim: 8 };
        assert_eq!(f.evaluate(&[0.0; 8]).unwrap(), 0.0);
        let mut x = [0.0; 8];
        x[3] = 0.995; // near the local minimum at ≈ 0.995
        let v = f.evaluate(&x).unwrap();
        assert!((v - 0.995).abs() < 0.01, "{v}");
    }
}
