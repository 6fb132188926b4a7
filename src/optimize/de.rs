//! Differential evolution (Storn & Price 1997) with dither, binomial crossover and bounce-back
//! box handling.
//!
//! # One generation
//! The population `x_1 … x_NP` (NP = `population`) holds one point per slot. For each slot i a
//! trial vector is built and evaluated; the whole batch of NP trials is evaluated at once (in
//! parallel), then each slot keeps the better of its point and its trial:
//! 1. **Mutation** with a scale factor `F_i ~ U[f_min, f_max]` drawn anew for each trial vector
//!    (dither, Price, Storn & Lampinen 2005, §2.5; Das, Konar & Chakraborty 2005): with
//!    `r1, r2, r3` distinct random slots other than i,
//!    - `rand1`: `v = x_r1 + F (x_r2 − x_r3)` (DE/rand/1, the classic scheme);
//!    - `best1`: `v = x_best + F (x_r1 − x_r2)` (DE/best/1);
//!    - `current_to_best1`: `v = x_i + F (x_best − x_i) + F (x_r1 − x_r2)`,
//!
//!    `x_best` the best point of the current population (the first on ties).
//! 2. **Binomial crossover**: `u_j = v_j` if `U(0,1) < cr` or `j = j_rand` (one uniformly drawn
//!    coordinate, so that the trial differs from `x_i`), else `u_j = x_ij`.
//! 3. **Bounds** (bounce-back, Price et al. 2005, §4.3.1): a coordinate of `u` outside
//!    `[lo, hi]` is replaced by a uniform draw between the mutation's base coordinate (x_r1,
//!    x_best or x_i) and the bound it crossed, so every trial is feasible without a penalty
//!    and the search can still approach an optimum on the bound.
//! 4. **Selection**: `x_i ← u` if `f(u) ≤ f(x_i)` (≤ lets the population drift on plateaus).
//!
//! Generation 0 is NP points drawn uniformly in the box. A generation is only started if its NP
//! trials fit in the remaining budget of `max_evaluations` requests; the run also stops when
//! the population's values span less than `tol_fun` (converged: no trial can improve on the
//! differences left).
//!
//! # Random streams
//! `seeds::stream(seed, Stage::De, [case, generation, role, index])`: role 0 draws point
//! `index` of the initial population (generation 0), role 1 everything that trial `index` of a
//! generation needs (its slots, F, crossover mask, bounce-backs), so each trial is a pure
//! function of its stream and the population, whatever thread builds it.
//!
//! # References
//! - R. Storn, K. Price, "Differential evolution – a simple and efficient heuristic for global
//!   optimization over continuous spaces", J. Global Optim. 11 (1997) 341–359.
//! - K. V. Price, R. M. Storn, J. A. Lampinen, *Differential Evolution: A Practical Approach to
//!   Global Optimization*, Springer 2005 (dither, bounce-back).
//! - S. Das, A. Konar, U. K. Chakraborty, "Two improved differential evolution schemes for
//!   faster global search", GECCO 2005 (a random scale factor per vector).

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::evaluator::Evaluator;
use super::feasibility::ranking_values;
use super::{
    Bounds, Generation, MethodName, Objective, OptimizationResult, OptimizeError, Run, StopReason,
    check_probability,
};
use crate::seeds::{Stage, stream};

/// The mutation scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Strategy {
    /// `v = x_r1 + F (x_r2 − x_r3)`.
    Rand1,
    /// `v = x_best + F (x_r1 − x_r2)`.
    Best1,
    /// `v = x_i + F (x_best − x_i) + F (x_r1 − x_r2)`.
    CurrentToBest1,
}

/// Settings of differential evolution; defaults in [`DeSettings::DEFAULT`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DeSettings {
    /// Budget: points requested, the initial population included; ≥ `population`.
    pub max_evaluations: usize,
    /// Population size NP, ≥ 4 (three slots besides the current one).
    pub population: usize,
    /// Mutation scheme.
    pub strategy: Strategy,
    /// Lower end of the dithered scale factor, > 0.
    pub f_min: f64,
    /// Upper end of the dithered scale factor, `f_min ≤ f_max ≤ 2`; equal ends: no dither.
    pub f_max: f64,
    /// Crossover probability per coordinate, in [0, 1].
    pub cr: f64,
    /// Stop when the population's values span less than this, in the objective's units, ≥ 0.
    pub tol_fun: f64,
}

impl DeSettings {
    /// The defaults.
    pub const DEFAULT: DeSettings = DeSettings {
        // The GA's budget with Table 3's settings, 50 × 61 requests.
        max_evaluations: 3050,
        // Measured on the zoo's 8-D problems at 3050 requests (5 seeds, current_to_best1):
        // 20 beat 40 and 80 on the sphere, the ellipsoid and Rosenbrock, and tied 10, which
        // stalls more often on Rastrigin. Storn & Price's 10·D is for budgets 10× larger.
        population: 20,
        // Measured on the same problems: current-to-best/1 converged fastest on the sphere,
        // ellipsoid and Rosenbrock; rand/1 is kept for multimodal problems.
        strategy: Strategy::CurrentToBest1,
        // Price et al.'s dither range for F: each vector gets F ~ U[0.5, 1].
        f_min: 0.5,
        f_max: 1.0,
        // Storn & Price: CR = 0.9 for non-separable problems (the relief parameters interact
        // along the path of contact).
        cr: 0.9,
        tol_fun: 1e-12, // as CMA-ES
    };

    /// Checks every rule; the error names the first field that breaks one.
    pub fn validate(&self) -> Result<(), OptimizeError> {
        let setting =
            |field, value: String, rule| Err(OptimizeError::Setting { field, value, rule });
        if self.population < 4 {
            return setting(
                "population",
                self.population.to_string(),
                "need at least 4 points (three besides the current one)",
            );
        }
        if self.max_evaluations < self.population {
            return setting(
                "max_evaluations",
                self.max_evaluations.to_string(),
                "the budget must hold the initial population",
            );
        }
        if !(self.f_min > 0.0 && self.f_min.is_finite()) {
            return setting("f_min", self.f_min.to_string(), "must be finite and > 0");
        }
        if !(self.f_max >= self.f_min && self.f_max <= 2.0) {
            return setting("f_max", self.f_max.to_string(), "must lie in [f_min, 2]");
        }
        check_probability("cr", self.cr)?;
        if !(self.tol_fun >= 0.0 && self.tol_fun.is_finite()) {
            return setting(
                "tol_fun",
                self.tol_fun.to_string(),
                "must be finite and ≥ 0",
            );
        }
        Ok(())
    }
}

impl Default for DeSettings {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Stream roles, the third word of the stream path.
const INIT: u64 = 0;
const TRIAL: u64 = 1;

/// Runs differential evolution; `settings` already validated.
pub(crate) fn run(
    objective: &dyn Objective,
    bounds: &Bounds,
    settings: &DeSettings,
    seed: u64,
    case: u64,
    observe: &mut dyn FnMut(&Generation),
) -> Result<OptimizationResult, OptimizeError> {
    let s = settings;
    let n = bounds.dim();
    let np = s.population;
    let mut evaluator = Evaluator::new(objective);
    let mut evaluate = |points: &[Vec<f64>], evaluator: &mut Evaluator| {
        let scores = evaluator.evaluate(points);
        observe(
            evaluator
                .history()
                .last()
                .expect("a generation was recorded"),
        );
        scores
    };
    let mut population: Vec<Vec<f64>> = (0..np as u64)
        .map(|i| {
            let mut rng = stream(seed, Stage::De, &[case, 0, INIT, i]);
            (0..n)
                .map(|j| bounds.at_fraction(j, rng.random::<f64>()))
                .collect()
        })
        .collect();
    let mut scores = evaluate(&population, &mut evaluator);
    let mut generations = 1;
    let stop = loop {
        let (lo, hi) = ranking_values(&scores)
            .into_iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
        if hi - lo < s.tol_fun {
            break StopReason::TolFun;
        }
        if evaluator.requests() + np > s.max_evaluations {
            break StopReason::Budget;
        }
        let best = (0..np)
            .min_by(|&a, &b| scores[a].cmp_deb(&scores[b]))
            .expect("a population");
        let trials: Vec<Vec<f64>> = (0..np)
            .map(|i| {
                let mut rng = stream(seed, Stage::De, &[case, generations, TRIAL, i as u64]);
                trial(&population, i, best, bounds, s, &mut rng)
            })
            .collect();
        let trial_scores = evaluate(&trials, &mut evaluator);
        for (i, (u, su)) in trials.into_iter().zip(trial_scores).enumerate() {
            if su.cmp_deb(&scores[i]).is_le() {
                population[i] = u;
                scores[i] = su;
            }
        }
        generations += 1;
    };
    let run = Run {
        population: np,
        generations: generations as usize,
        requests: evaluator.requests(),
        best: evaluator.history().last().and_then(|g| g.best),
        stop,
    };
    evaluator.finish(MethodName::De, vec![run])
}

/// `count` distinct slots of `0..np`, none equal to `exclude`.
fn distinct_slots<const K: usize>(np: usize, exclude: usize, rng: &mut ChaCha8Rng) -> [usize; K] {
    let mut out = [usize::MAX; K];
    for k in 0..K {
        out[k] = loop {
            let r = rng.random_range(0..np);
            if r != exclude && !out[..k].contains(&r) {
                break r;
            }
        };
    }
    out
}

/// The trial vector of slot `i` (mutation, binomial crossover, bounce-back).
fn trial(
    population: &[Vec<f64>],
    i: usize,
    best: usize,
    bounds: &Bounds,
    s: &DeSettings,
    rng: &mut ChaCha8Rng,
) -> Vec<f64> {
    let np = population.len();
    let n = bounds.dim();
    let f = if s.f_max > s.f_min {
        rng.random_range(s.f_min..s.f_max)
    } else {
        s.f_min
    };
    let x = &population[i];
    let (base, mutant): (&[f64], Vec<f64>) = match s.strategy {
        Strategy::Rand1 => {
            let [r1, r2, r3] = distinct_slots::<3>(np, i, rng);
            let (a, b, c) = (&population[r1], &population[r2], &population[r3]);
            (a, (0..n).map(|j| a[j] + f * (b[j] - c[j])).collect())
        }
        Strategy::Best1 => {
            let [r1, r2] = distinct_slots::<2>(np, i, rng);
            let (g, a, b) = (&population[best], &population[r1], &population[r2]);
            (g, (0..n).map(|j| g[j] + f * (a[j] - b[j])).collect())
        }
        Strategy::CurrentToBest1 => {
            let [r1, r2] = distinct_slots::<2>(np, i, rng);
            let (g, a, b) = (&population[best], &population[r1], &population[r2]);
            (
                x,
                (0..n)
                    .map(|j| x[j] + f * (g[j] - x[j]) + f * (a[j] - b[j]))
                    .collect(),
            )
        }
    };
    let j_rand = rng.random_range(0..n);
    (0..n)
        .map(|j| {
            let take = rng.random::<f64>() < s.cr || j == j_rand;
            if !take {
                return x[j];
            }
            let (lo, hi) = (bounds.lo()[j], bounds.hi()[j]);
            let v = mutant[j];
            if v < lo {
                lo + rng.random::<f64>() * (base[j] - lo)
            } else if v > hi {
                hi - rng.random::<f64>() * (hi - base[j])
            } else {
                v
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn population(np: usize) -> Vec<Vec<f64>> {
        (0..np)
            .map(|i| vec![i as f64 * 0.1, 1.0 - i as f64 * 0.1])
            .collect()
    }

    #[test]
    fn slots_are_distinct_and_never_the_current_one() {
        for trial in 0..500 {
            let mut rng = stream(1, Stage::De, &[trial]);
            let s = distinct_slots::<3>(4, trial as usize % 4, &mut rng);
            assert!(!s.contains(&(trial as usize % 4)));
            assert!(s[0] != s[1] && s[1] != s[2] && s[0] != s[2], "{s:?}");
        }
    }

    #[test]
    fn crossover_takes_at_least_one_mutant_coordinate_and_cr_zero_takes_exactly_one() {
        let bounds = Bounds::uniform(2, -10.0, 10.0).unwrap();
        let pop = population(6);
        let s = DeSettings {
            cr: 0.0,
            strategy: Strategy::Rand1,
            ..DeSettings::DEFAULT
        };
        for t in 0..200 {
            let mut rng = stream(2, Stage::De, &[t]);
            let u = trial(&pop, 0, 0, &bounds, &s, &mut rng);
            let changed = u.iter().zip(&pop[0]).filter(|(a, b)| a != b).count();
            assert_eq!(changed, 1, "{u:?}");
        }
    }

    #[test]
    fn bounce_back_lands_between_the_base_and_the_crossed_bound() {
        // Best1 from x_best = (0.9, 0.9) with a large F pushes past hi = 1 often.
        let bounds = Bounds::uniform(2, 0.0, 1.0).unwrap();
        let pop = vec![
            vec![0.9, 0.9],
            vec![0.0, 0.0],
            vec![1.0, 1.0],
            vec![0.0, 1.0],
            vec![1.0, 0.0],
        ];
        let s = DeSettings {
            cr: 1.0,
            f_min: 2.0,
            f_max: 2.0,
            strategy: Strategy::Best1,
            ..DeSettings::DEFAULT
        };
        // v_j = 0.9 + 2 (a_j − b_j) with a_j − b_j ∈ {−1, 0, 1}: −1.1, 0.9 or 2.9. The two
        // outside values bounce back into [0, 0.9) and (0.9, 1].
        let (mut below, mut above) = (0, 0);
        for t in 0..500 {
            let mut rng = stream(3, Stage::De, &[t]);
            for v in trial(&pop, 1, 0, &bounds, &s, &mut rng) {
                assert!((0.0..=1.0).contains(&v), "{v}");
                below += usize::from(v < 0.9);
                above += usize::from(v > 0.9);
            }
        }
        assert!(below > 100 && above > 100, "{below} below, {above} above");
    }
}
