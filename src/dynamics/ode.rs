//! The interface shared by the integrators: a 2-state model, tolerances, step statistics,
//! dense output of every accepted step and the errors that say when and why a run failed.
//!
//! Both integrators ([`Radau5`](super::Radau5), [`Dopri5`](super::Dopri5)) keep their state
//! between calls of [`Integrator::advance_to`], so a run split at every mesh period (the
//! Poincaré section) costs one shortened step per period and nothing else: step size, Jacobian
//! and the collocation polynomial that starts the next Newton iteration carry over.

use serde::{Deserialize, Serialize};

/// State (x, x') of a one-degree-of-freedom oscillator.
pub type State = [f64; 2];

/// y' = f(t, y) for a 2-state system.
///
/// The time dependence is split off: [`freeze`](OdeModel::freeze) evaluates everything that
/// depends on t alone (for the gear mesh: the stiffness series k̄(τ), k̄_bs(τ) and the error
/// ē(τ), a sine/cosine and three Horner sums), and [`rhs`](OdeModel::rhs) and
/// [`jacobian`](OdeModel::jacobian) use it. RADAU5 evaluates the right-hand side at the same
/// three stage times in every Newton iteration of a step, so it freezes them once per step
/// attempt; that halves its cost on the gear model.
pub trait OdeModel {
    /// The t-dependent coefficients at one time.
    type Frozen: Copy;
    /// Coefficients at time `t`.
    fn freeze(&self, t: f64) -> Self::Frozen;
    /// f(t, y) with the coefficients of t.
    fn rhs(&self, at: &Self::Frozen, y: State) -> State;
    /// ∂f/∂y (row i = component i of f).
    fn jacobian(&self, at: &Self::Frozen, y: State) -> [[f64; 2]; 2];
    /// The longest step [`Radau5`](super::Radau5) may take from (t, y) (`at` the coefficients
    /// of t): a time scale of the Jacobian that the error estimate of y does not see, such as
    /// the thin contact layer that the variational equations of the shooting must resolve.
    /// Default: none.
    fn step_limit(&self, _t: f64, _at: &Self::Frozen, _y: State) -> f64 {
        f64::INFINITY
    }
}

/// Error tolerances and work limit of one integration.
///
/// The local error of each component is kept below `atol + rtol·|y|` in the integrator's own
/// norm (RADAU5 transforms them as Hairer's code does: rtol' = 0.1 rtol^{2/3}, see
/// [`Radau5`](super::Radau5)).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IntegratorSettings {
    /// Relative tolerance, > 10 ε.
    pub rtol: f64,
    /// Absolute tolerance, > 0.
    pub atol: f64,
    /// Step attempts (accepted + rejected) allowed over the integrator's life.
    pub max_steps: u64,
}

/// Work done by an integrator.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SolverStats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (error test or Newton failure).
    pub rejected: u64,
    /// Simplified Newton iterations (RADAU5; 0 for DOPRI5).
    pub newton_iterations: u64,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Jacobian evaluations (RADAU5).
    pub jacobian_evaluations: u64,
    /// Decompositions of the real and complex iteration matrices (RADAU5, counted as pairs).
    pub lu_decompositions: u64,
}

impl std::ops::AddAssign for SolverStats {
    fn add_assign(&mut self, o: Self) {
        self.steps += o.steps;
        self.rejected += o.rejected;
        self.newton_iterations += o.newton_iterations;
        self.rhs_evaluations += o.rhs_evaluations;
        self.jacobian_evaluations += o.jacobian_evaluations;
        self.lu_decompositions += o.lu_decompositions;
    }
}

/// Why an integration stopped. `t` is the model's time (τ for the gear mesh) where it did.
#[derive(Debug, Clone, PartialEq, thiserror::Error, Serialize)]
pub enum IntegrationError {
    #[error("step size underflow at t = {t:.9e} (h = {h:.3e})")]
    StepSizeUnderflow { t: f64, h: f64 },
    #[error(
        "Newton iteration diverged {failures} times in a row at t = {t:.9e} (last h = {h:.3e})"
    )]
    NewtonDivergence { t: f64, h: f64, failures: u32 },
    #[error("iteration matrix singular 5 times in a row at t = {t:.9e} (h = {h:.3e})")]
    SingularMatrix { t: f64, h: f64 },
    #[error("non-finite {what} at t = {t:.9e}")]
    NonFinite { t: f64, what: &'static str },
    #[error("more than {max_steps} steps needed (stopped at t = {t:.9e})")]
    TooManySteps { t: f64, max_steps: u64 },
    #[error("invalid tolerances rtol = {rtol:e}, atol = {atol:e}: need rtol > 1e-15 and atol > 0")]
    InvalidTolerances { rtol: f64, atol: f64 },
}

/// The continuous solution over one accepted step [t_old, t_new].
pub trait DenseStep {
    fn t_old(&self) -> f64;
    fn t_new(&self) -> f64;
    /// The interpolant at t in [t_old, t_new].
    fn eval(&self, t: f64) -> State;
}

/// Receives every accepted step.
pub trait StepObserver {
    fn accepted<D: DenseStep>(&mut self, step: &D);
}

/// Observes nothing.
impl StepObserver for () {
    fn accepted<D: DenseStep>(&mut self, _: &D) {}
}

/// A one-step integrator with error control that keeps its state between calls.
pub trait Integrator: Sized {
    /// Integrator at (t0, y0); errors on invalid tolerances.
    fn new(settings: &IntegratorSettings, t0: f64, y0: State) -> Result<Self, IntegrationError>;
    /// Current time.
    fn time(&self) -> f64;
    /// Current state.
    fn state(&self) -> State;
    /// Work so far.
    fn stats(&self) -> SolverStats;
    /// Moves the clock to `t` without touching the state or the step history; only valid when
    /// the model is periodic with period `t - time()` (the Poincaré section at each period).
    fn set_time(&mut self, t: f64);
    /// Restarts from (t, y), forgetting the step history (keeps the step size and statistics).
    fn restart(&mut self, t: f64, y: State);
    /// Integrates to exactly `t_end` > `time()`, calling `observer` after each accepted step.
    fn advance_to<M: OdeModel, O: StepObserver>(
        &mut self,
        model: &M,
        t_end: f64,
        observer: &mut O,
    ) -> Result<(), IntegrationError>;
}

pub(crate) fn check_tolerances(s: &IntegratorSettings) -> Result<(), IntegrationError> {
    if s.rtol.is_finite() && s.atol.is_finite() && s.rtol > 1e-15 && s.atol > 0.0 {
        Ok(())
    } else {
        Err(IntegrationError::InvalidTolerances {
            rtol: s.rtol,
            atol: s.atol,
        })
    }
}

pub(crate) fn is_finite(y: State) -> bool {
    y[0].is_finite() && y[1].is_finite()
}

/// Smallest step allowed at time t: |h| ≤ 1e-14·max(|t|, 1) is an underflow. The floor of 1
/// keeps the test meaningful at t = 0, where each period starts (the models are scaled so that
/// their time constants are of order 1).
pub(crate) fn step_underflow(t: f64, h: f64) -> bool {
    h.abs() <= 1e-14 * t.abs().max(1.0)
}

/// Initial step size of Hairer's HINIT (DOPRI5): an explicit Euler step of size h0 with
/// ‖h0 f‖ = 0.01‖y‖ in the error norm, and h1 from the second-derivative estimate, so that
/// h1^order · max(‖f'‖, ‖f‖) = 0.01.
pub(crate) fn initial_step<M: OdeModel>(
    model: &M,
    t: f64,
    y: State,
    f0: State,
    s: &IntegratorSettings,
    order: i32,
    remaining: f64,
) -> (f64, u64) {
    let sk = [s.atol + s.rtol * y[0].abs(), s.atol + s.rtol * y[1].abs()];
    let norm = |v: State| ((v[0] / sk[0]).powi(2) + (v[1] / sk[1]).powi(2)).sqrt() / 2f64.sqrt();
    let dnf = norm(f0);
    let dny = norm(y);
    let mut h = if dnf <= 1e-5 || dny <= 1e-5 {
        1e-6
    } else {
        0.01 * dny / dnf
    };
    h = h.min(remaining);
    let y1 = [y[0] + h * f0[0], y[1] + h * f0[1]];
    let f1 = model.rhs(&model.freeze(t + h), y1);
    let der2 = norm([f1[0] - f0[0], f1[1] - f0[1]]) / h;
    let der12 = der2.max(dnf);
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / order as f64)
    };
    let h = (100.0 * h).min(h1).min(remaining);
    (if h.is_finite() && h > 0.0 { h } else { 1e-6 }, 1)
}
