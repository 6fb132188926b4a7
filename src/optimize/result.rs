//! What an optimization returns: the `"optimization"` entry of results.json.

use serde::{Deserialize, Serialize};

/// The optimizer that produced a result.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MethodName {
    /// [`super::ga`].
    Ga,
    /// [`super::cmaes`].
    Cmaes,
    /// [`super::de`].
    De,
}

impl MethodName {
    /// The name as written in a study and in results.json (`ga`, `cmaes`, `de`).
    pub fn key(self) -> &'static str {
        match self {
            MethodName::Ga => "ga",
            MethodName::Cmaes => "cmaes",
            MethodName::De => "de",
        }
    }

    /// The name for people (`GA`, `CMA-ES`, `DE`).
    pub fn label(self) -> &'static str {
        match self {
            MethodName::Ga => "GA",
            MethodName::Cmaes => "CMA-ES",
            MethodName::De => "DE",
        }
    }
}

/// The outcome of one optimization.
///
/// JSON keys: `"method"`, `"evaluations"`, `"requests"`, `"best_objective"`,
/// `"best_parameters"`, `"history"`, `"runs"`, `"failures"`; with constraints also
/// `"best_constraints"` and, when no point of the first generation was feasible,
/// `"first_generation_infeasible"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OptimizationResult {
    /// The optimizer.
    pub method: MethodName,
    /// Distinct objective evaluations: calls of [`super::Objective::evaluate`], the cost.
    pub evaluations: usize,
    /// Points requested by the optimizer, repeats included (repeats are served from memory).
    pub requests: usize,
    /// The objective of the best point by Deb's feasibility rules
    /// ([`super::feasibility`]): the lowest finite objective met where nothing is constrained.
    pub best_objective: f64,
    /// Where it was met (the first such point), in the units of the box.
    pub best_parameters: Vec<f64>,
    /// The constraint values `g_j` (feasible where ≤ 0) at the best point; empty without
    /// constraints.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub best_constraints: Vec<f64>,
    /// The least-violating point of the first generation, when none of that generation was
    /// feasible.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_generation_infeasible: Option<Infeasible>,
    /// One entry per evaluated generation, in order.
    pub history: Vec<Generation>,
    /// One entry per run: one for the GA and DE, one per restart for CMA-ES.
    pub runs: Vec<Run>,
    /// The failed evaluations (error or non-finite value), in the order met.
    pub failures: Vec<Failure>,
}

/// The state after one evaluated generation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Generation {
    /// Generation index, from 0 (the first population evaluated), counted across restarts.
    pub generation: usize,
    /// Distinct evaluations so far (cumulative).
    pub evaluations: usize,
    /// Objective of the best point so far (Deb's rules); `None` while no evaluation has
    /// succeeded.
    pub best: Option<f64>,
    /// That point's total constraint violation, when it violates any; absent when feasible.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub best_violation: Option<f64>,
    /// Mean objective of this generation's population over its finite values; `None` if all
    /// of them failed.
    pub mean: Option<f64>,
}

/// Summary of one run (a CMA-ES restart, or the whole GA or DE).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Run {
    /// Population size of the run.
    pub population: usize,
    /// Generations evaluated in the run.
    pub generations: usize,
    /// Points requested in the run.
    pub requests: usize,
    /// Best objective of the run (`None` if all its evaluations failed).
    pub best: Option<f64>,
    /// Why it ended.
    pub stop: StopReason,
}

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The GA completed its `n_iter` generations.
    Generations,
    /// The next generation would exceed the evaluation budget.
    Budget,
    /// CMA-ES: the recent best values and the current ones span less than `tol_fun`; DE: the
    /// population's values do.
    TolFun,
    /// CMA-ES: every coordinate's standard deviation and path component below `tol_x`.
    TolX,
    /// CMA-ES: a step of 0.1 σ along a principal axis leaves the mean unchanged.
    NoEffectAxis,
    /// CMA-ES: a step of 0.2 σ √c_ii in a coordinate leaves the mean unchanged.
    NoEffectCoord,
    /// CMA-ES: the condition number of C exceeds 1e14 (or C lost positive definiteness).
    ConditionCov,
    /// CMA-ES: `σ max D` grew beyond 1e4 σ0 (divergence).
    TolXUp,
}

/// The least-violating point of a generation none of whose points is feasible.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Infeasible {
    /// Where, in the units of the box.
    pub parameters: Vec<f64>,
    /// Its objective.
    pub objective: f64,
    /// Its total violation `Σ max(0, g_j)`, > 0.
    pub violation: f64,
}

/// A failed evaluation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Failure {
    /// Generation that requested it first.
    pub generation: usize,
    /// Where.
    pub parameters: Vec<f64>,
    /// The objective's error, or the non-finite value it returned.
    pub message: String,
}
