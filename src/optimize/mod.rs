//! Box-constrained minimization of an expensive objective: the paper's genetic algorithm,
//! CMA-ES and differential evolution behind one interface.
//!
//! In: an [`Objective`] (a function of `dim` real parameters that may fail), a [`Bounds`] box
//! `lo ≤ x ≤ hi`, a [`Method`] with its settings, the study seed and the case index. Out: an
//! [`OptimizationResult`] (best objective and parameters, evaluation counts, a history per
//! generation), serializable as the `"optimization"` entry of results.json.
//!
//! - [`ga`]: Goldberg's simple genetic algorithm as the paper uses it (section 4, Table 3):
//!   binary strings over the discretized box, stochastic selection on linearly scaled fitness,
//!   crossover, mutation, elitism.
//! - [`cmaes`]: the (μ/μ_w, λ)-CMA-ES of Hansen's tutorial with its default parameters, the
//!   box handled by Hansen's linear-quadratic transformation, IPOP restarts within a budget.
//! - [`de`]: differential evolution (Storn & Price 1997) with a dithered scale factor, binomial
//!   crossover and bounce-back bounds.
//! - [`benchmark`]: many seeds of several methods on one objective, and the statistics that
//!   compare them (quartiles, evaluations to targets, rank-sum tests).
//!
//! # Evaluation
//! Each generation is one batch. The batch's points not seen before are evaluated in parallel
//! with rayon (`par_iter().map().collect()`, in order) and memoized by the exact bit pattern of
//! their `f64`s, so a repeated point (a GA string met again, an elite carried over) costs
//! nothing. A failed evaluation (`Err`) or a non-finite value counts as +∞, the worst, and is
//! recorded in [`OptimizationResult::failures`]; it never stops the run.
//!
//! # Constraints
//! An objective may return constraint values beside its value
//! ([`Objective::evaluate_constrained`]). Every method handles them by one rule, Deb's
//! feasibility rules ([`feasibility`]): feasible beats infeasible, of two infeasible points the
//! smaller total violation wins, of two feasible points the smaller objective. The GA's fitness,
//! CMA-ES's ranking and the best point use Deb's fitness within the population; DE's
//! one-to-one selection compares trial and target by the rules.
//!
//! # Determinism
//! Every random draw comes from `crate::seeds::stream(seed, Stage::Ga | Stage::Cmaes | Stage::De,
//! path)`
//! with a path that starts with the case index and names the generation and the task, and
//! every reduction runs sequentially in population order. The result is therefore
//! bit-identical for any rayon thread count.
//!
//! # References
//! - D. E. Goldberg, *Genetic Algorithms in Search, Optimization and Machine Learning*,
//!   Addison-Wesley 1989, ch. 3: the simple GA (`select`, `crossover`, `mutation`), the
//!   fitness of a minimized objective (C_max − g) and linear fitness scaling
//!   (`prescale`/`scale`).
//! - J. E. Baker, "Reducing bias and inefficiency in the selection algorithm", ICGA 1987
//!   (stochastic universal sampling).
//! - N. Hansen, "The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772, 2016 (Table 1
//!   defaults, Appendix A algorithm, Appendix B termination criteria).
//! - A. Auger, N. Hansen, "A restart CMA evolution strategy with increasing population size",
//!   IEEE CEC 2005 (IPOP).
//! - N. Hansen, pycma `BoxConstraintsLinQuadTransformation` (box handling).

pub mod benchmark;
pub mod cmaes;
pub mod de;
mod evaluator;
pub mod feasibility;
pub mod ga;
mod result;
pub mod zoo;

mod bounds;

pub use bounds::Bounds;
pub use cmaes::CmaesSettings;
pub use de::DeSettings;
pub use ga::GaSettings;
pub use result::{
    Failure, Generation, Infeasible, MethodName, OptimizationResult, Run, StopReason,
};

use serde::{Deserialize, Serialize};

/// A function of `dim()` real parameters to minimize.
///
/// `evaluate` is called from rayon worker threads, concurrently for the points of a batch,
/// hence `Sync`. It must be a pure function of `x` (the optimizer memoizes it). An `Err` or a
/// non-finite value marks the point as failed: it counts as +∞ and its message is recorded.
pub trait Objective: Sync {
    /// Number of parameters.
    fn dim(&self) -> usize;
    /// The objective at `x` (`x.len() == dim()`), or why it could not be computed.
    fn evaluate(&self, x: &[f64]) -> Result<f64, String>;
    /// The objective and the constraint values `g_j` at `x`, feasible where every `g_j ≤ 0`
    /// (dimensionless, so that violations add: [`feasibility`]). Default: no constraints.
    fn evaluate_constrained(&self, x: &[f64]) -> Result<(f64, Vec<f64>), String> {
        self.evaluate(x).map(|f| (f, Vec::new()))
    }
}

/// An [`Objective`] with constraints, made of a closure returning the objective and the
/// constraint values `g_j` (feasible where ≤ 0).
pub struct ConstrainedObjective<F> {
    /// Number of parameters.
    pub dim: usize,
    /// The objective and the constraint values.
    pub f: F,
}

impl<F> Objective for ConstrainedObjective<F>
where
    F: Fn(&[f64]) -> Result<(f64, Vec<f64>), String> + Sync,
{
    fn dim(&self) -> usize {
        self.dim
    }
    fn evaluate(&self, x: &[f64]) -> Result<f64, String> {
        (self.f)(x).map(|(f, _)| f)
    }
    fn evaluate_constrained(&self, x: &[f64]) -> Result<(f64, Vec<f64>), String> {
        (self.f)(x)
    }
}

/// An [`Objective`] made of a closure.
pub struct FnObjective<F> {
    /// Number of parameters.
    pub dim: usize,
    /// The objective.
    pub f: F,
}

impl<F> Objective for FnObjective<F>
where
    F: Fn(&[f64]) -> Result<f64, String> + Sync,
{
    fn dim(&self) -> usize {
        self.dim
    }
    fn evaluate(&self, x: &[f64]) -> Result<f64, String> {
        (self.f)(x)
    }
}

/// The optimizer and its settings. Serialized with the name in a `method` field beside the
/// settings: `{method: ga, n_pop: 50}`, `{method: cmaes, max_evaluations: 3050}`; omitted
/// settings take their defaults, unknown ones are rejected.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case")]
pub enum Method {
    /// The paper's genetic algorithm.
    Ga(GaSettings),
    /// CMA-ES with IPOP restarts.
    Cmaes(CmaesSettings),
    /// Differential evolution.
    De(DeSettings),
}

impl Method {
    /// Checks the settings for a problem of `dim` parameters; the error names the field.
    pub fn validate(&self, dim: usize) -> Result<(), OptimizeError> {
        match self {
            Method::Ga(s) => s.validate(),
            Method::Cmaes(s) => s.validate(dim),
            Method::De(s) => s.validate(),
        }
    }

    /// Points the method requests at most: `n_pop (n_iter + 1)` for the GA, the budget for the
    /// others.
    pub fn budget(&self) -> usize {
        match self {
            Method::Ga(s) => s.n_pop * (s.n_iter + 1),
            Method::Cmaes(s) => s.max_evaluations,
            Method::De(s) => s.max_evaluations,
        }
    }

    /// The same method with its budget cut or raised to about `requests` points: the GA keeps
    /// its population and runs `⌊requests / n_pop⌋ − 1` generations (at least 1), the others
    /// take `requests` as their budget.
    pub fn with_budget(&self, requests: usize) -> Method {
        match self {
            Method::Ga(s) => Method::Ga(GaSettings {
                n_iter: (requests / s.n_pop).saturating_sub(1).max(1),
                ..s.clone()
            }),
            Method::Cmaes(s) => Method::Cmaes(CmaesSettings {
                max_evaluations: requests,
                ..s.clone()
            }),
            Method::De(s) => Method::De(DeSettings {
                max_evaluations: requests,
                ..s.clone()
            }),
        }
    }

    /// The method's name.
    pub fn name(&self) -> MethodName {
        match self {
            Method::Ga(_) => MethodName::Ga,
            Method::Cmaes(_) => MethodName::Cmaes,
            Method::De(_) => MethodName::De,
        }
    }
}

/// Why the optimizer could not run or produced nothing.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptimizeError {
    /// A setting breaks its rule.
    #[error("setting `{field}` = {value}: {rule}")]
    Setting {
        /// Name of the field, as in the settings struct.
        field: &'static str,
        /// The offending value.
        value: String,
        /// The rule it breaks.
        rule: &'static str,
    },
    /// The box has no parameter.
    #[error("the box has no parameters")]
    NoParameters,
    /// The lower and upper bound lists differ in length.
    #[error("the box has {lo} lower and {hi} upper bounds")]
    BoundsLength {
        /// Number of lower bounds.
        lo: usize,
        /// Number of upper bounds.
        hi: usize,
    },
    /// Parameter `index` has an empty (or non-finite) interval.
    #[error("bounds of parameter {index}: lo = {lo}, hi = {hi}; need finite lo < hi")]
    EmptyBox {
        /// Parameter index.
        index: usize,
        /// Its lower bound.
        lo: f64,
        /// Its upper bound.
        hi: f64,
    },
    /// The objective and the box disagree on the number of parameters.
    #[error("the objective has {objective} parameters but the box has {bounds}")]
    DimensionMismatch {
        /// `Objective::dim()`.
        objective: usize,
        /// `Bounds::dim()`.
        bounds: usize,
    },
    /// Not one evaluation returned a finite value.
    #[error("all {evaluations} evaluations failed; the first, at {parameters:?}: {message}")]
    AllEvaluationsFailed {
        /// Number of distinct evaluations.
        evaluations: usize,
        /// Parameters of the first failure.
        parameters: Vec<f64>,
        /// Its message.
        message: String,
    },
}

/// Minimizes `objective` over `bounds` with `method`; random streams keyed by `seed` and
/// `case` (a stream word of the case, e.g. [`crate::seeds::name_word`] of its name).
pub fn minimize(
    objective: &dyn Objective,
    bounds: &Bounds,
    method: &Method,
    seed: u64,
    case: u64,
) -> Result<OptimizationResult, OptimizeError> {
    minimize_observed(objective, bounds, method, seed, case, &mut |_| {})
}

/// As [`minimize`], calling `observe` after each generation (for progress reporting).
pub fn minimize_observed(
    objective: &dyn Objective,
    bounds: &Bounds,
    method: &Method,
    seed: u64,
    case: u64,
    observe: &mut dyn FnMut(&Generation),
) -> Result<OptimizationResult, OptimizeError> {
    if objective.dim() != bounds.dim() {
        return Err(OptimizeError::DimensionMismatch {
            objective: objective.dim(),
            bounds: bounds.dim(),
        });
    }
    method.validate(bounds.dim())?;
    match method {
        Method::Ga(s) => ga::run(objective, bounds, s, seed, case, observe),
        Method::Cmaes(s) => cmaes::run(objective, bounds, s, seed, case, observe),
        Method::De(s) => de::run(objective, bounds, s, seed, case, observe),
    }
}

/// Checks a probability setting.
fn check_probability(field: &'static str, p: f64) -> Result<(), OptimizeError> {
    if (0.0..=1.0).contains(&p) {
        Ok(())
    } else {
        Err(OptimizeError::Setting {
            field,
            value: p.to_string(),
            rule: "a probability must lie in [0, 1]",
        })
    }
}

#[cfg(test)]
mod tests;
