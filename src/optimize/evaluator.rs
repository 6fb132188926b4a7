//! Memoized, parallel, order-preserving batch evaluation shared by the optimizers.

use std::collections::{HashMap, HashSet};

use rayon::prelude::*;

use super::feasibility::Score;
use super::{
    Failure, Generation, Infeasible, MethodName, Objective, OptimizationResult, OptimizeError, Run,
};

/// Evaluates batches of points, remembering every value by the bit pattern of the point.
pub(crate) struct Evaluator<'a> {
    objective: &'a dyn Objective,
    /// Score of each point seen ([`Score::FAILED`] for a failure), keyed by `f64::to_bits` of
    /// its coordinates.
    memo: HashMap<Vec<u64>, Score>,
    requests: usize,
    /// The best point by Deb's rules: its score, parameters and constraint values.
    best: Option<(Score, Vec<f64>, Vec<f64>)>,
    /// The least-violating point of the first generation when none of it is feasible.
    first_infeasible: Option<Infeasible>,
    failures: Vec<Failure>,
    history: Vec<Generation>,
}

fn key(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

impl<'a> Evaluator<'a> {
    pub(crate) fn new(objective: &'a dyn Objective) -> Self {
        Self {
            objective,
            memo: HashMap::new(),
            requests: 0,
            best: None,
            first_infeasible: None,
            failures: Vec::new(),
            history: Vec::new(),
        }
    }

    /// Scores of `points` ([`Score::FAILED`] where the evaluation failed), in order. Points not
    /// met before are evaluated in parallel, each once even if repeated within the batch; the
    /// memo, the best point (by Deb's rules) and the failure list are then updated sequentially
    /// in batch order, so the outcome does not depend on the thread count. Appends the
    /// generation to the history.
    pub(crate) fn evaluate(&mut self, points: &[Vec<f64>]) -> Vec<Score> {
        let generation = self.history.len();
        self.requests += points.len();
        let keys: Vec<Vec<u64>> = points.iter().map(|x| key(x)).collect();
        let mut fresh: Vec<(&Vec<f64>, &Vec<u64>)> = Vec::new();
        let mut fresh_keys: HashSet<&Vec<u64>> = HashSet::new();
        for (x, k) in points.iter().zip(&keys) {
            if !self.memo.contains_key(k) && fresh_keys.insert(k) {
                fresh.push((x, k));
            }
        }
        let objective = self.objective;
        let outcomes: Vec<Result<(f64, Vec<f64>), String>> = fresh
            .par_iter()
            .map(|(x, _)| match objective.evaluate_constrained(x) {
                Ok((v, g)) if v.is_finite() => Ok((v, g)),
                Ok((v, _)) => Err(format!("non-finite objective value {v}")),
                Err(message) => Err(message),
            })
            .collect();
        for ((x, k), outcome) in fresh.into_iter().zip(outcomes) {
            let score = match outcome {
                Ok((v, g)) => {
                    let score = Score::new(v, &g);
                    if self
                        .best
                        .as_ref()
                        .is_none_or(|(b, _, _)| score.cmp_deb(b).is_lt())
                    {
                        self.best = Some((score, x.clone(), g));
                    }
                    score
                }
                Err(message) => {
                    self.failures.push(Failure {
                        generation,
                        parameters: x.clone(),
                        message,
                    });
                    Score::FAILED
                }
            };
            self.memo.insert(k.clone(), score);
        }
        let scores: Vec<Score> = keys.iter().map(|k| self.memo[k]).collect();
        if generation == 0 && !scores.iter().any(Score::feasible) {
            self.first_infeasible = least_violating(points, &scores);
        }
        let finite: Vec<f64> = scores
            .iter()
            .map(|s| s.objective)
            .filter(|v| v.is_finite())
            .collect();
        let mean = (!finite.is_empty()).then(|| finite.iter().sum::<f64>() / finite.len() as f64);
        let best = self.best.as_ref().map(|(b, _, _)| *b);
        self.history.push(Generation {
            generation,
            evaluations: self.memo.len(),
            best: best.map(|b| b.objective),
            best_violation: best.map(|b| b.violation).filter(|&v| v > 0.0),
            mean,
        });
        scores
    }

    /// Points requested so far, repeats included.
    pub(crate) fn requests(&self) -> usize {
        self.requests
    }

    /// The history so far.
    pub(crate) fn history(&self) -> &[Generation] {
        &self.history
    }

    /// The result of a finished optimization; an error if no evaluation succeeded.
    pub(crate) fn finish(
        self,
        method: MethodName,
        runs: Vec<Run>,
    ) -> Result<OptimizationResult, OptimizeError> {
        let evaluations = self.memo.len();
        let Some((best, best_parameters, best_constraints)) = self.best else {
            let (parameters, message) = match self.failures.into_iter().next() {
                Some(f) => (f.parameters, f.message),
                None => (Vec::new(), "nothing was evaluated".to_string()),
            };
            return Err(OptimizeError::AllEvaluationsFailed {
                evaluations,
                parameters,
                message,
            });
        };
        Ok(OptimizationResult {
            method,
            evaluations,
            requests: self.requests,
            best_objective: best.objective,
            best_parameters,
            best_constraints,
            first_generation_infeasible: self.first_infeasible,
            history: self.history,
            runs,
            failures: self.failures,
        })
    }
}

/// The first point of smallest violation among `points` that did not fail; `None` if all did.
fn least_violating(points: &[Vec<f64>], scores: &[Score]) -> Option<Infeasible> {
    let (i, s) = scores
        .iter()
        .enumerate()
        .filter(|(_, s)| s.violation.is_finite())
        .min_by(|(_, a), (_, b)| a.violation.total_cmp(&b.violation))?;
    Some(Infeasible {
        parameters: points[i].clone(),
        objective: s.objective,
        violation: s.violation,
    })
}
