//! The settings of a frequency response ([`FrfSettings`]), every default in one place.

use serde::{Deserialize, Serialize};

use crate::dynamics::DynamicsError;
use crate::dynamics::ode::IntegratorSettings;

/// Settings of the shooting, the continuation and the branch switching. Lengths along a
/// branch are Euclidean in (x̄, x̄', 10 Ω) on the Poincaré section (see `arclength`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FrfSettings {
    /// Relative and absolute local error tolerances of RADAU5 on the map.
    pub rtol: f64,
    pub atol: f64,
    /// Step attempts allowed per map evaluation.
    pub max_steps: u64,
    /// The relative error of det M aimed at per map (Liouville's check): it sets the steps on
    /// the oscillation of the tangent dynamics (see `shooting`).
    pub liouville_target: f64,
    /// Largest change of a = λb(x̄ − ē ∓ 1) per step at the middle of a contact layer (see
    /// `shooting::ResolvedMesh`).
    pub layer_step: f64,
    /// Newton converges when its step (max norm in x̄, x̄', Ω) is at most this.
    pub newton_tol: f64,
    /// Map evaluations allowed per Newton solve.
    pub newton_iterations: u32,
    /// First, smallest and largest arclength step.
    pub step_initial: f64,
    pub step_min: f64,
    pub step_max: f64,
    /// Largest turn of the tangent between two points (deg); a larger one halves the step.
    pub max_turn_deg: f64,
    /// Largest move of a Floquet multiplier between two points (and half their distance from
    /// ±1, but at least 0.02); a larger one halves the step.
    pub max_multiplier_change: f64,
    /// Longest period (in mesh periods) of a branch: starts of longer periods are skipped.
    pub max_period: u32,
    /// Longest period that branch switching at a period doubling creates (1 → 2 → 4 by
    /// default): further doublings of a cascade are located and reported, not followed; a
    /// longer periodic attractor of a sweep still starts its own branch.
    pub max_switch_period: u32,
    /// Points allowed per branch.
    pub max_points: usize,
    /// Distance from a period-doubling point along the critical eigenvector at which the
    /// doubled branch is first solved.
    pub switch_offset: f64,
    /// A branch ends where an orbit's amplitude (max x̄ − min x̄)/2 exceeds this, in half
    /// backlashes: the model's range. Near the parametric resonance the branches of the
    /// backlash model grow without bound towards a vertical asymptote in speed (the
    /// large-amplitude orbits of a piecewise-linear oscillator exist only where its linear
    /// parametric system has a multiplier 1); 5 half backlashes are 20 times the static
    /// deflection of the paper's pair.
    pub max_amplitude: f64,
}

impl Default for FrfSettings {
    /// RADAU5 at rtol = 1e-9, atol = 1e-11, 10⁶ steps per map, det M to 3·10⁻⁹ per map,
    /// contact layers in steps of Δa ≤ 0.5; Newton to 1e-7 in at most 8 evaluations;
    /// arclength steps from 0.02 in [10⁻⁷, 0.2] with at most 20° of turn and 0.4 of
    /// multiplier change; periods up to 8, branch switching up to period 4 at 10⁻² from the
    /// period-doubling point; 5000 points per branch; branches end at an amplitude of 5.
    fn default() -> Self {
        Self {
            rtol: 1e-9,
            atol: 1e-11,
            max_steps: 1_000_000,
            liouville_target: 3e-9,
            layer_step: 0.5,
            newton_tol: 1e-7,
            newton_iterations: 8,
            step_initial: 0.02,
            step_min: 1e-7,
            step_max: 0.2,
            max_turn_deg: 20.0,
            max_multiplier_change: 0.4,
            max_period: 8,
            max_switch_period: 4,
            max_points: 5000,
            switch_offset: 1e-2,
            max_amplitude: 5.0,
        }
    }
}

impl FrfSettings {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        let bad = |field: &'static str, reason: String| {
            Err(DynamicsError::InvalidSettings { field, reason })
        };
        for (field, v) in [
            ("atol", self.atol),
            ("liouville_target", self.liouville_target),
            ("layer_step", self.layer_step),
            ("newton_tol", self.newton_tol),
            ("step_initial", self.step_initial),
            ("step_min", self.step_min),
            ("step_max", self.step_max),
            ("max_turn_deg", self.max_turn_deg),
            ("max_multiplier_change", self.max_multiplier_change),
            ("switch_offset", self.switch_offset),
            ("max_amplitude", self.max_amplitude),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(field, format!("must be finite and > 0, is {v}"));
            }
        }
        if !(self.rtol.is_finite() && self.rtol > 1e-15 && self.rtol < 1.0) {
            return bad("rtol", format!("must be in (1e-15, 1), is {}", self.rtol));
        }
        if !(self.step_min <= self.step_initial && self.step_initial <= self.step_max) {
            return bad(
                "step_initial",
                format!(
                    "must lie in [step_min, step_max] = [{}, {}], is {}",
                    self.step_min, self.step_max, self.step_initial
                ),
            );
        }
        if self.max_turn_deg >= 90.0 {
            return bad(
                "max_turn_deg",
                format!("must be < 90, is {}", self.max_turn_deg),
            );
        }
        for (field, v) in [
            ("max_steps", self.max_steps),
            ("newton_iterations", self.newton_iterations as u64),
            ("max_period", self.max_period as u64),
            ("max_switch_period", self.max_switch_period as u64),
            ("max_points", self.max_points as u64),
        ] {
            if v == 0 {
                return bad(field, "must be ≥ 1".into());
            }
        }
        Ok(())
    }

    /// τ, the half-width of the band around the unit circle within which an orbit's largest
    /// multiplier modulus counts as 1 ([`Stability::Neutral`](super::floquet::Stability)):
    /// τ = 10·max(newton_tol, liouville_target).
    ///
    /// Why these two: a computed multiplier carries the integration error of M, whose relative
    /// size is what `liouville_target` aims at per map (and the Liouville check measures), and
    /// the error of the orbit it belongs to, which Newton leaves below `newton_tol` and which
    /// moves μ by |∂μ/∂x|·δx, of order one where the contact's stiffness does not change along
    /// the orbit. The factor 10 covers the eigenvalue's condition (1/|μ₁ − μ₂| ≤ 10 for the
    /// paper's pair, μ₂ ≈ 0.88 on the period-doubled families). Measured on case A at 470 N m
    /// with the defaults (τ = 10⁻⁶): the vertical period-2 families at the period doublings
    /// of 19 451 and 21 153 rpm have |μ − 1| ≤ 1.3·10⁻⁸, and the first orbit off them
    /// (contact just lost) 9.7·10⁻⁶. A band this narrow is also below anything a sweep can
    /// see: |μ| = 1 ± 10⁻⁶ changes a perturbation by a factor e in 10⁶ map periods, against
    /// the sweeps' at most 3000.
    pub fn neutral_tolerance(&self) -> f64 {
        10.0 * self.newton_tol.max(self.liouville_target)
    }

    pub fn integrator(&self) -> IntegratorSettings {
        IntegratorSettings {
            rtol: self.rtol,
            atol: self.atol,
            max_steps: self.max_steps,
        }
    }
}
