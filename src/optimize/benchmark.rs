//! A benchmark of optimizers on one objective: every method at every budget from many seeds,
//! and the statistics that compare them.
//!
//! For each method and budget, the runs from seeds `s_0 … s_{k−1}` give the final (best)
//! objective of each run, summarized by its median and quartiles (type 7). Three targets are
//! set from all runs of the objective: the median final objective of the first method (the
//! reference, the paper's GA) at the first budget, and 1 % and 5 % above the best value any run
//! reached (`f_best + 0.01 |f_best|`, `f_best + 0.05 |f_best|`). For each run and target the
//! distinct evaluations spent until the best-so-far first reached it (from the run's history,
//! generation by generation) give an empirical cumulative distribution (ECDF) over the seeds: the
//! share of runs that reached the target within e evaluations (the "runtime distributions" of
//! COCO, Hansen et al. 2021). Each pair of methods at each budget is compared by the two-sided
//! rank-sum test of their final objectives ([`crate::stats::rank_sum`]).
//!
//! The runs are independent and are evaluated in parallel (each is a pure function of its
//! method, budget and seed, see [`super::minimize`]), collected in order: the outcome is the
//! same for any thread count.
//!
//! Reference: N. Hansen, A. Auger, R. Ros, O. Mersmann, T. Tušar, D. Brockhoff, "COCO: a
//! platform for comparing continuous optimizers in a black-box setting", Optim. Methods Softw.
//! 36 (2021) 114–144.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::{Bounds, Method, MethodName, Objective, OptimizeError, minimize};
use crate::stats::{RankSum, quantile, rank_sum};

/// One method of a benchmark: a name (the study's) and its settings.
#[derive(Debug, Clone)]
pub struct Contestant<'a> {
    pub name: &'a str,
    pub method: &'a Method,
}

/// A target value of the objective.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Target {
    /// What it is: `reference_median`, `best_plus_1_percent`, `best_plus_5_percent`.
    pub name: String,
    pub value: f64,
}

/// The runs of one method at one budget.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MethodRuns {
    /// The study's name of the optimizer.
    pub optimizer: String,
    pub method: MethodName,
    /// Points each run could request.
    pub budget: usize,
    /// Best objective of each run, in seed order.
    pub finals: Vec<f64>,
    /// Distinct evaluations each run spent.
    pub evaluations: Vec<usize>,
    /// First quartile, median and third quartile of `finals`.
    pub quartiles: [f64; 3],
    /// Per target (in [`Comparison::targets`] order), per seed: the distinct evaluations until
    /// the best-so-far reached it, `None` if it never did.
    pub hits: Vec<Vec<Option<usize>>>,
}

impl MethodRuns {
    /// The median over seeds of the evaluations to target `t`, the misses counting as +∞
    /// (`None` when more than half the runs missed).
    pub fn median_hit(&self, t: usize) -> Option<f64> {
        let mut v: Vec<f64> = self.hits[t]
            .iter()
            .map(|h| h.map_or(f64::INFINITY, |e| e as f64))
            .collect();
        v.sort_by(f64::total_cmp);
        let m = crate::stats::sorted_quantile(&v, 0.5);
        m.is_finite().then_some(m)
    }

    /// Share of the runs that reached target `t`.
    pub fn success(&self, t: usize) -> f64 {
        let hit = self.hits[t].iter().filter(|h| h.is_some()).count();
        hit as f64 / self.hits[t].len() as f64
    }

    /// The ECDF of target `t` as a staircase: `(evaluations, share of runs)` at each hit.
    pub fn ecdf(&self, t: usize) -> Vec<(f64, f64)> {
        let mut hits: Vec<usize> = self.hits[t].iter().flatten().copied().collect();
        hits.sort_unstable();
        let n = self.hits[t].len() as f64;
        hits.iter()
            .enumerate()
            .map(|(k, &e)| (e as f64, (k + 1) as f64 / n))
            .collect()
    }
}

/// The rank-sum test of two methods' final objectives at one budget.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairTest {
    pub budget: usize,
    /// Optimizer names, `a` against `b`.
    pub a: String,
    pub b: String,
    #[serde(flatten)]
    pub test: RankSum,
}

/// Everything a benchmark on one objective found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    pub seeds: Vec<u64>,
    pub budgets: Vec<usize>,
    pub targets: Vec<Target>,
    /// Per method, per budget (method-major).
    pub runs: Vec<MethodRuns>,
    pub tests: Vec<PairTest>,
}

impl Comparison {
    /// The runs of optimizer `name` at `budget`.
    pub fn runs_of(&self, name: &str, budget: usize) -> Option<&MethodRuns> {
        self.runs
            .iter()
            .find(|r| r.optimizer == name && r.budget == budget)
    }
}

/// One run's outcome and its best-so-far after each generation.
struct Trace {
    best: f64,
    evaluations: usize,
    /// (distinct evaluations, best so far) after each generation with a finite best.
    steps: Vec<(usize, f64)>,
}

impl Trace {
    fn hit(&self, target: f64) -> Option<usize> {
        self.steps.iter().find(|s| s.1 <= target).map(|s| s.0)
    }
}

/// Runs every contestant at every budget from every seed on `objective` over `bounds`, with
/// the random streams of `case` (so that seed s of a method repeats the study's own run of that
/// case and seed). The first contestant is the reference of the median target.
pub fn compare(
    objective: &dyn Objective,
    bounds: &Bounds,
    contestants: &[Contestant],
    budgets: &[usize],
    seeds: &[u64],
    case: u64,
    tick: &(dyn Fn() + Sync),
) -> Result<Comparison, OptimizeError> {
    let tasks: Vec<(usize, usize, u64)> = (0..contestants.len())
        .flat_map(|c| (0..budgets.len()).flat_map(move |b| seeds.iter().map(move |&s| (c, b, s))))
        .collect();
    let traces: Vec<Result<Trace, OptimizeError>> = tasks
        .par_iter()
        .map(|&(c, b, seed)| {
            let method = contestants[c].method.with_budget(budgets[b]);
            let r = minimize(objective, bounds, &method, seed, case)?;
            tick();
            Ok(Trace {
                best: r.best_objective,
                evaluations: r.evaluations,
                steps: r
                    .history
                    .iter()
                    .filter_map(|g| g.best.map(|b| (g.evaluations, b)))
                    .collect(),
            })
        })
        .collect();
    let traces: Vec<Trace> = traces.into_iter().collect::<Result<_, _>>()?;
    let group = |c: usize, b: usize| {
        let start = (c * budgets.len() + b) * seeds.len();
        &traces[start..start + seeds.len()]
    };
    let finals = |c: usize, b: usize| -> Vec<f64> { group(c, b).iter().map(|t| t.best).collect() };
    let best = traces.iter().map(|t| t.best).fold(f64::INFINITY, f64::min);
    let reference = quantile(finals(0, 0), 0.5).expect("at least one seed");
    let targets = vec![
        Target {
            name: "reference_median".into(),
            value: reference,
        },
        Target {
            name: "best_plus_1_percent".into(),
            value: best + 0.01 * best.abs(),
        },
        Target {
            name: "best_plus_5_percent".into(),
            value: best + 0.05 * best.abs(),
        },
    ];
    let mut runs = Vec::new();
    for (c, contestant) in contestants.iter().enumerate() {
        for (b, &budget) in budgets.iter().enumerate() {
            let f = finals(c, b);
            let q = |p| quantile(f.clone(), p).expect("at least one seed");
            runs.push(MethodRuns {
                optimizer: contestant.name.to_string(),
                method: contestant.method.name(),
                budget,
                quartiles: [q(0.25), q(0.5), q(0.75)],
                evaluations: group(c, b).iter().map(|t| t.evaluations).collect(),
                hits: targets
                    .iter()
                    .map(|t| group(c, b).iter().map(|r| r.hit(t.value)).collect())
                    .collect(),
                finals: f,
            });
        }
    }
    let mut tests = Vec::new();
    for (b, &budget) in budgets.iter().enumerate() {
        for i in 0..contestants.len() {
            for j in i + 1..contestants.len() {
                if let Some(test) = rank_sum(&finals(i, b), &finals(j, b)) {
                    tests.push(PairTest {
                        budget,
                        a: contestants[i].name.to_string(),
                        b: contestants[j].name.to_string(),
                        test,
                    });
                }
            }
        }
    }
    Ok(Comparison {
        seeds: seeds.to_vec(),
        budgets: budgets.to_vec(),
        targets,
        runs,
        tests,
    })
}
