//! Constraints by Deb's feasibility rules, the one method every optimizer uses.
//!
//! A point's [`Score`] is its objective `f` and its total violation `v = Σ_j max(0, g_j)` of
//! the constraints `g_j ≤ 0` (each `g_j` dimensionless, e.g. `value / limit − 1`, so that
//! violations of different measures add). Two scores compare by Deb's rules ([`Score::cmp_deb`]):
//! 1. a feasible point (`v = 0`) beats an infeasible one;
//! 2. of two infeasible points the smaller `v` wins;
//! 3. of two feasible points the smaller `f` wins.
//!
//! A failed evaluation is infeasible with `v = +∞` and `f = +∞`: it loses to every other point.
//! Without constraints every `v` is 0 and the rules are the plain order of `f`.
//!
//! Where an optimizer needs one number per point of a population (the GA's fitness, CMA-ES's
//! ranking and its `TolFun` span) it takes Deb's fitness within the population
//! ([`ranking_values`]): `F = f` for a feasible point, `F = f_max + v` for an infeasible one,
//! with `f_max` the largest objective of the population's feasible points (0 if none). `F`
//! orders the population exactly as the rules do, and equals `f` when nothing is violated.
//!
//! K. Deb, "An efficient constraint handling method for genetic algorithms", Computer Methods
//! in Applied Mechanics and Engineering 186 (2000) 311–338, section 3.

use std::cmp::Ordering;

/// The objective and the total constraint violation of one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Score {
    /// The objective, +∞ for a failure.
    pub objective: f64,
    /// `Σ max(0, g_j)`, 0 when feasible, +∞ for a failure.
    pub violation: f64,
}

impl Score {
    /// The score of a failed evaluation: worse than any other.
    pub const FAILED: Score = Score {
        objective: f64::INFINITY,
        violation: f64::INFINITY,
    };

    /// The score of objective `objective` with constraint values `g` (feasible where ≤ 0).
    pub fn new(objective: f64, g: &[f64]) -> Score {
        Score {
            objective,
            violation: total_violation(g),
        }
    }

    /// Whether no constraint is violated.
    pub fn feasible(&self) -> bool {
        self.violation == 0.0
    }

    /// Deb's order: `Less` where `self` is the better point (see the module doc).
    pub fn cmp_deb(&self, other: &Score) -> Ordering {
        match (self.feasible(), other.feasible()) {
            (true, true) => self.objective.total_cmp(&other.objective),
            (true, false) => Ordering::Less,
            (false, true) => Ordering::Greater,
            (false, false) => self.violation.total_cmp(&other.violation),
        }
    }
}

/// `Σ_j max(0, g_j)`; a NaN constraint value counts as an infinite violation.
pub fn total_violation(g: &[f64]) -> f64 {
    g.iter()
        .map(|&g| {
            if g.is_nan() {
                f64::INFINITY
            } else {
                g.max(0.0)
            }
        })
        .sum()
}

/// Deb's fitness of each point of a population (see the module doc): `f` where feasible,
/// `f_max + v` where not; +∞ for a failure.
pub fn ranking_values(scores: &[Score]) -> Vec<f64> {
    let f_max = scores
        .iter()
        .filter(|s| s.feasible())
        .map(|s| s.objective)
        .fold(None, |m: Option<f64>, f| Some(m.map_or(f, |m| m.max(f))))
        .unwrap_or(0.0);
    scores
        .iter()
        .map(|s| {
            if s.feasible() {
                s.objective
            } else {
                f_max + s.violation
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(objective: f64, violation: f64) -> Score {
        Score {
            objective,
            violation,
        }
    }

    #[test]
    fn feasible_beats_infeasible_and_infeasible_compare_by_violation() {
        assert_eq!(s(10.0, 0.0).cmp_deb(&s(1.0, 0.1)), Ordering::Less);
        assert_eq!(s(1.0, 0.2).cmp_deb(&s(10.0, 0.1)), Ordering::Greater);
        assert_eq!(s(1.0, 0.0).cmp_deb(&s(2.0, 0.0)), Ordering::Less);
        assert_eq!(s(5.0, 1.0).cmp_deb(&Score::FAILED), Ordering::Less);
        assert_eq!(
            s(f64::INFINITY, 0.0).cmp_deb(&Score::FAILED),
            Ordering::Less
        );
    }

    #[test]
    fn ranking_values_order_the_population_as_the_rules_do() {
        let pop = [
            s(3.0, 0.0),
            s(0.5, 0.4),
            s(7.0, 0.0),
            s(0.1, 0.1),
            Score::FAILED,
        ];
        let f = ranking_values(&pop);
        assert_eq!(f, vec![3.0, 7.4, 7.0, 7.1, f64::INFINITY]);
        for a in 0..pop.len() {
            for b in 0..pop.len() {
                assert_eq!(
                    f[a].total_cmp(&f[b]),
                    pop[a].cmp_deb(&pop[b]),
                    "points {a} and {b}"
                );
            }
        }
    }

    #[test]
    fn without_violations_the_ranking_values_are_the_objectives() {
        let pop = [s(3.0, 0.0), s(-2.0, 0.0), s(1.5, 0.0)];
        assert_eq!(ranking_values(&pop), vec![3.0, -2.0, 1.5]);
    }

    #[test]
    fn violation_sums_the_positive_parts_and_a_nan_is_infinite() {
        assert_eq!(total_violation(&[-1.0, 0.25, 0.5]), 0.75);
        assert_eq!(total_violation(&[-1.0, f64::NAN]), f64::INFINITY);
        assert_eq!(total_violation(&[]), 0.0);
    }
}
