//! CMA-ES with box bounds and IPOP restarts.
//!
//! # Algorithm (Hansen 2016, Appendix A, with the defaults of Table 1)
//! The search runs in coordinates `y` where each parameter's range has unit length. A
//! generation samples `λ` points `y_k = m + σ B D z_k`, `z_k ~ N(0, I)`, with `C = B D² Bᵀ`
//! the eigen-decomposition of the covariance (nalgebra `SymmetricEigen`), evaluates them
//! and ranks them, `y_{1:λ}` best. With `y_i = (y_{i:λ} − m)/σ` and
//! `⟨y⟩_w = Σ_{i≤μ} w_i y_i`:
//! - mean: `m ← m + c_m σ ⟨y⟩_w`, `c_m = 1`;
//! - step size: `p_σ ← (1 − c_σ) p_σ + √(c_σ(2 − c_σ) μ_eff) C^{−½} ⟨y⟩_w`,
//!   `σ ← σ exp((c_σ/d_σ)(‖p_σ‖/E‖N(0,I)‖ − 1))`;
//! - rank-one path: `p_c ← (1 − c_c) p_c + h_σ √(c_c(2 − c_c) μ_eff) ⟨y⟩_w`, with
//!   `h_σ = 1` iff `‖p_σ‖/√(1 − (1 − c_σ)^{2(g+1)}) < (1.4 + 2/(n+1)) E‖N(0,I)‖`;
//! - covariance (rank-one and rank-μ, negative weights active):
//!   `C ← (1 + c_1 δ(h_σ) − c_1 − c_μ Σ_j w_j) C + c_1 p_c p_cᵀ + c_μ Σ_{i≤λ} w°_i y_i y_iᵀ`,
//!   `w°_i = w_i` for `w_i ≥ 0`, else `w_i n / ‖C^{−½} y_i‖²`, `δ(h_σ) = (1 − h_σ) c_c (2 − c_c)`.
//!
//! Defaults (Table 1): `λ = 4 + ⌊3 ln n⌋`, `μ = ⌊λ/2⌋`, `w'_i = ln((λ+1)/2) − ln i`,
//! `μ_eff = (Σ_{i≤μ} w'_i)² / Σ_{i≤μ} w'_i²` (and `μ_eff⁻` over `i > μ`),
//! `c_1 = 2/((n+1.3)² + μ_eff)`,
//! `c_μ = min(1 − c_1, 2(¼ + μ_eff + 1/μ_eff − 2)/((n+2)² + μ_eff))`,
//! positive weights `w'_i / Σ w'⁺`, negative ones `w'_i min(1 + c_1/c_μ,
//! 1 + 2μ_eff⁻/(μ_eff + 2), (1 − c_1 − c_μ)/(n c_μ)) / Σ |w'⁻|`,
//! `c_σ = (μ_eff + 2)/(n + μ_eff + 5)`, `d_σ = 1 + 2 max(0, √((μ_eff − 1)/(n + 1)) − 1) + c_σ`,
//! `c_c = (4 + μ_eff/n)/(n + 4 + 2μ_eff/n)`, `E‖N(0,I)‖ ≈ √n (1 − 1/(4n) + 1/(21n²))`.
//! Since `C^{−½} y_i = B z_i` exactly, no inverse is formed.
//!
//! # Box bounds
//! A sampled `y` is mapped into the unit box by Hansen's linear-quadratic transformation
//! (pycma's `BoxConstraintsLinQuadTransformation`), per coordinate: `y` is first shifted by
//! the period `2(1 + 2a)` and mirrored into `[−a, 1 + a]`, then mapped to
//! `a' = (y + a)²/(4a)` on `[−a, a]`, `y` on `[a, 1 − a]` and `1 − (y − 1 − a)²/(4a)` on
//! `[1 − a, 1 + a]`, `a = 0.05` (of the range). The map is the identity inside, continuous
//! with its slope, lands exactly on a bound at `−a` or `1 + a`, and never produces an
//! infeasible point, so no penalty needs tuning; a bound optimum is a smooth interior optimum
//! of the composite. The objective is evaluated at the mapped point, scaled to the box.
//!
//! # Termination and restarts (Hansen 2016 Appendix B; Auger & Hansen 2005)
//! A run stops on `TolFun` (the best values of the last `10 + ⌈30n/λ⌉` generations and all of
//! the current one span less than `tol_fun`, in the objective's own units), `TolX`
//! (`σ max(|p_c,i|, √c_ii) < tol_x` for all i, in units of the range), `NoEffectAxis`,
//! `NoEffectCoord`, `ConditionCov` (cond C > 1e14), `TolXUp` (`σ max D` grew beyond 1e4 σ0)
//! or the budget. With restarts on, a run that did not exhaust the budget is followed by one
//! with the population multiplied by `ipop_factor`, from a new uniformly random mean, σ0 and
//! C = I. A generation is only started if its λ points fit in the remaining budget of
//! `max_evaluations` requests (repeats included; for CMA-ES requests and distinct evaluations
//! practically coincide).
//!
//! # Random streams
//! `seeds::stream(seed, Stage::Cmaes, [case, restart, 0, 0])` draws a run's initial mean,
//! `[case, restart, 1, generation, k]` the `z_k` of a generation of that run.

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use rand::RngExt;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

use super::evaluator::Evaluator;
use super::feasibility::{Score, ranking_values};
use super::{
    Bounds, Generation, MethodName, Objective, OptimizationResult, OptimizeError, Run, StopReason,
};
use crate::seeds::{Stage, stream};

/// Settings of CMA-ES; defaults in [`CmaesSettings::DEFAULT`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CmaesSettings {
    /// Budget: points requested over all runs, ≥ the first population.
    pub max_evaluations: usize,
    /// Initial step size as a fraction of each parameter's range, in (0, 1].
    pub sigma0: f64,
    /// Population of the first run, ≥ 2; `None` for Hansen's `4 + ⌊3 ln n⌋`.
    pub lambda: Option<usize>,
    /// IPOP restarts until the budget is spent; off: a single run.
    pub restarts: bool,
    /// Population multiplier per restart, ≥ 1.
    pub ipop_factor: f64,
    /// `TolFun`, in the objective's units, ≥ 0.
    pub tol_fun: f64,
    /// `TolX`, as a fraction of the range, ≥ 0.
    pub tol_x: f64,
}

impl CmaesSettings {
    /// The defaults.
    pub const DEFAULT: CmaesSettings = CmaesSettings {
        // The GA's budget with Table 3's settings, 50 × 61 requests, so the two compare on
        // the same number of objective calls.
        max_evaluations: 3050,
        // Hansen: "the optimum should presumably be within m ± 2σ"; 0.3 of the range.
        sigma0: 0.3,
        lambda: None,
        restarts: true,
        ipop_factor: 2.0, // Auger & Hansen 2005
        tol_fun: 1e-12,   // Hansen 2016 Appendix B
        tol_x: 1e-12,     // Hansen 2016 Appendix B: 1e-12 σ0 in pycma; here of the range
    };

    /// Population of the first run for `dim` parameters.
    pub fn initial_lambda(&self, dim: usize) -> usize {
        self.lambda
            .unwrap_or(4 + (3.0 * (dim as f64).ln()).floor() as usize)
    }

    /// Checks every rule for a problem of `dim` parameters; the error names the first field
    /// that breaks one.
    pub fn validate(&self, dim: usize) -> Result<(), OptimizeError> {
        let setting =
            |field, value: String, rule| Err(OptimizeError::Setting { field, value, rule });
        if self.max_evaluations == 0 {
            return setting("max_evaluations", "0".into(), "the budget must be positive");
        }
        if let Some(lambda) = self.lambda
            && lambda < 2
        {
            return setting("lambda", lambda.to_string(), "need at least 2 points");
        }
        if self.max_evaluations < self.initial_lambda(dim) {
            return setting(
                "max_evaluations",
                self.max_evaluations.to_string(),
                "the budget must hold the first population",
            );
        }
        if !(self.sigma0 > 0.0 && self.sigma0 <= 1.0) {
            return setting("sigma0", self.sigma0.to_string(), "must lie in (0, 1]");
        }
        if !(self.ipop_factor >= 1.0 && self.ipop_factor.is_finite()) {
            return setting(
                "ipop_factor",
                self.ipop_factor.to_string(),
                "must be finite and ≥ 1",
            );
        }
        if !(self.tol_fun >= 0.0 && self.tol_fun.is_finite()) {
            return setting(
                "tol_fun",
                self.tol_fun.to_string(),
                "must be finite and ≥ 0",
            );
        }
        if !(self.tol_x >= 0.0 && self.tol_x.is_finite()) {
            return setting("tol_x", self.tol_x.to_string(), "must be finite and ≥ 0");
        }
        Ok(())
    }
}

impl Default for CmaesSettings {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Width of the quadratic zones of the box transformation, as a fraction of the range.
const BOX_ZONE: f64 = 0.05;

/// Hansen's linear-quadratic map of `y ∈ ℝ` into `[0, 1]` (see the module doc).
fn into_unit_box(y: f64) -> f64 {
    let a = BOX_ZONE;
    let mut y = y;
    let (low, high) = (-2.0 * a - 0.5, 1.0 + 2.0 * a + 0.5);
    if y < low || y > high {
        let period = 2.0 * (1.0 + 2.0 * a);
        y -= period * ((y - low) / period).floor();
    }
    if y > 1.0 + a {
        y -= 2.0 * (y - 1.0 - a);
    }
    if y < -a {
        y += 2.0 * (-a - y);
    }
    if y < a {
        (y + a).powi(2) / (4.0 * a)
    } else if y < 1.0 - a {
        y
    } else {
        (1.0 - (y - 1.0 - a).powi(2) / (4.0 * a)).min(1.0)
    }
}

/// The strategy parameters of Table 1 for dimension `n` and population `lambda`.
struct Parameters {
    mu: usize,
    /// `w_1 … w_λ`, positive for `i ≤ μ`, negative after.
    weights: Vec<f64>,
    mu_eff: f64,
    c_sigma: f64,
    d_sigma: f64,
    c_c: f64,
    c_1: f64,
    c_mu: f64,
    chi_n: f64,
}

impl Parameters {
    fn new(n: usize, lambda: usize) -> Self {
        let nf = n as f64;
        let mu = lambda / 2;
        let w: Vec<f64> = (1..=lambda)
            .map(|i| ((lambda as f64 + 1.0) / 2.0).ln() - (i as f64).ln())
            .collect();
        let effective = |w: &[f64]| {
            let s: f64 = w.iter().sum();
            s * s / w.iter().map(|v| v * v).sum::<f64>()
        };
        let mu_eff = effective(&w[..mu]);
        let c_1 = 2.0 / ((nf + 1.3).powi(2) + mu_eff);
        let c_mu = (1.0 - c_1)
            .min(2.0 * (0.25 + mu_eff + 1.0 / mu_eff - 2.0) / ((nf + 2.0).powi(2) + mu_eff));
        let positive: f64 = w.iter().filter(|&&v| v > 0.0).sum();
        let negative: f64 = w.iter().filter(|&&v| v < 0.0).map(|v| -v).sum();
        let alpha_negative = if negative > 0.0 {
            let mu_eff_minus = effective(&w[mu..]);
            (1.0 + c_1 / c_mu)
                .min(1.0 + 2.0 * mu_eff_minus / (mu_eff + 2.0))
                .min((1.0 - c_1 - c_mu) / (nf * c_mu))
                / negative
        } else {
            0.0
        };
        let weights = w
            .iter()
            .map(|&v| {
                if v >= 0.0 {
                    v / positive
                } else {
                    v * alpha_negative
                }
            })
            .collect();
        let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        Self {
            mu,
            weights,
            mu_eff,
            c_sigma,
            d_sigma: 1.0 + 2.0 * (((mu_eff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma,
            c_c: (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf),
            c_1,
            c_mu,
            chi_n: nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf)),
        }
    }
}

/// Runs CMA-ES; `settings` already validated.
pub(crate) fn run(
    objective: &dyn Objective,
    bounds: &Bounds,
    settings: &CmaesSettings,
    seed: u64,
    case: u64,
    observe: &mut dyn FnMut(&Generation),
) -> Result<OptimizationResult, OptimizeError> {
    let mut evaluator = Evaluator::new(objective);
    let mut runs = Vec::new();
    let mut lambda = settings.initial_lambda(bounds.dim());
    for restart in 0u64.. {
        let summary = one_run(
            &mut evaluator,
            bounds,
            settings,
            lambda,
            |path: &[u64]| {
                let mut full = vec![case, restart];
                full.extend_from_slice(path);
                stream(seed, Stage::Cmaes, &full)
            },
            observe,
        );
        let stop = summary.stop;
        runs.push(summary);
        if stop == StopReason::Budget || !settings.restarts {
            break;
        }
        lambda = (lambda as f64 * settings.ipop_factor).round() as usize;
        if evaluator.requests() + lambda > settings.max_evaluations {
            break;
        }
    }
    evaluator.finish(MethodName::Cmaes, runs)
}

/// One CMA-ES run of population `lambda` until a termination criterion or the budget.
fn one_run(
    evaluator: &mut Evaluator,
    bounds: &Bounds,
    settings: &CmaesSettings,
    lambda: usize,
    rng: impl Fn(&[u64]) -> rand_chacha::ChaCha8Rng,
    observe: &mut dyn FnMut(&Generation),
) -> Run {
    let n = bounds.dim();
    let p = Parameters::new(n, lambda);
    let requests_before = evaluator.requests();
    let mut init = rng(&[0, 0]);
    let mut m = DVector::from_fn(n, |_, _| init.random::<f64>());
    let mut sigma = settings.sigma0;
    let mut c = DMatrix::<f64>::identity(n, n);
    let mut p_sigma = DVector::<f64>::zeros(n);
    let mut p_c = DVector::<f64>::zeros(n);
    let history_length = 10 + (30 * n).div_ceil(lambda);
    let mut best_history: Vec<f64> = Vec::new();
    let mut run_best: Option<Score> = None;

    let mut generation = 0usize;
    let stop = loop {
        if evaluator.requests() + lambda > settings.max_evaluations {
            break StopReason::Budget;
        }
        // C = B D² Bᵀ.
        let c_sym = (&c + c.transpose()) * 0.5;
        if !c_sym.iter().all(|v| v.is_finite()) {
            break StopReason::ConditionCov;
        }
        let Some(eigen) = SymmetricEigen::try_new(c_sym, f64::EPSILON, 10_000) else {
            break StopReason::ConditionCov;
        };
        let (d2_min, d2_max) = eigen
            .eigenvalues
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        if d2_min.is_nan() || d2_min <= 0.0 || d2_max / d2_min > 1e14 {
            break StopReason::ConditionCov;
        }
        let b = eigen.eigenvectors;
        let d = eigen.eigenvalues.map(f64::sqrt);

        // Sample and evaluate.
        let z: Vec<DVector<f64>> = (0..lambda as u64)
            .map(|k| {
                let mut r = rng(&[1, generation as u64, k]);
                DVector::from_fn(n, |_, _| r.sample::<f64, _>(StandardNormal))
            })
            .collect();
        let y: Vec<DVector<f64>> = z.iter().map(|z| &b * d.component_mul(z)).collect();
        let points: Vec<Vec<f64>> = y
            .iter()
            .map(|y| {
                (0..n)
                    .map(|i| bounds.at_fraction(i, into_unit_box(m[i] + sigma * y[i])))
                    .collect()
            })
            .collect();
        let scores = evaluator.evaluate(&points);
        let values = ranking_values(&scores);
        observe(
            evaluator
                .history()
                .last()
                .expect("a generation was recorded"),
        );
        let mut order: Vec<usize> = (0..lambda).collect();
        order.sort_by(|&i, &j| values[i].total_cmp(&values[j]));
        if run_best.is_none_or(|b: Score| scores[order[0]].cmp_deb(&b).is_lt()) {
            run_best = Some(scores[order[0]]);
        }

        // Mean, paths, step size, covariance.
        let y_w = order[..p.mu]
            .iter()
            .zip(&p.weights)
            .fold(DVector::zeros(n), |acc, (&i, &w)| acc + &y[i] * w);
        let z_w = order[..p.mu]
            .iter()
            .zip(&p.weights)
            .fold(DVector::zeros(n), |acc, (&i, &w)| acc + &z[i] * w);
        m += &y_w * sigma;
        p_sigma = &p_sigma * (1.0 - p.c_sigma)
            + &b * z_w * (p.c_sigma * (2.0 - p.c_sigma) * p.mu_eff).sqrt();
        let p_sigma_norm = p_sigma.norm();
        let h_sigma = p_sigma_norm
            / (1.0 - (1.0 - p.c_sigma).powi(2 * (generation as i32 + 1))).sqrt()
            < (1.4 + 2.0 / (n as f64 + 1.0)) * p.chi_n;
        let h = if h_sigma { 1.0 } else { 0.0 };
        p_c = &p_c * (1.0 - p.c_c) + &y_w * (h * (p.c_c * (2.0 - p.c_c) * p.mu_eff).sqrt());
        let delta_h = (1.0 - h) * p.c_c * (2.0 - p.c_c);
        let weight_sum: f64 = p.weights.iter().sum();
        let mut rank_mu = DMatrix::<f64>::zeros(n, n);
        for (&i, &w) in order.iter().zip(&p.weights) {
            let w_circ = if w >= 0.0 {
                w
            } else {
                w * n as f64 / z[i].norm_squared()
            };
            rank_mu.ger(w_circ, &y[i], &y[i], 1.0);
        }
        c = &c * (1.0 + p.c_1 * delta_h - p.c_1 - p.c_mu * weight_sum)
            + &p_c * p_c.transpose() * p.c_1
            + rank_mu * p.c_mu;
        sigma *= ((p.c_sigma / p.d_sigma) * (p_sigma_norm / p.chi_n - 1.0)).exp();
        generation += 1;

        // Termination.
        best_history.push(values[order[0]]);
        if generation >= history_length {
            let recent = &best_history[best_history.len() - history_length..];
            let (lo, hi) = recent
                .iter()
                .chain(&values)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                    (lo.min(v), hi.max(v))
                });
            if hi - lo < settings.tol_fun {
                break StopReason::TolFun;
            }
        }
        if (0..n).all(|i| sigma * p_c[i].abs().max(c[(i, i)].sqrt()) < settings.tol_x) {
            break StopReason::TolX;
        }
        let axis = generation % n;
        let step = b.column(axis) * (0.1 * sigma * d[axis]);
        if (0..n).all(|i| m[i] + step[i] == m[i]) {
            break StopReason::NoEffectAxis;
        }
        if (0..n).any(|i| m[i] + 0.2 * sigma * c[(i, i)].sqrt() == m[i]) {
            break StopReason::NoEffectCoord;
        }
        if sigma * d.max() > 1e4 * settings.sigma0 {
            break StopReason::TolXUp;
        }
    };
    Run {
        population: lambda,
        generations: generation,
        requests: evaluator.requests() - requests_before,
        best: run_best
            .map(|b| b.objective)
            .filter(|objective| objective.is_finite()),
        stop,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_map_is_identity_inside_and_never_leaves_the_box() {
        for &y in &[0.05, 0.3, 0.5, 0.95] {
            assert_eq!(into_unit_box(y), y);
        }
        assert_eq!(into_unit_box(-BOX_ZONE), 0.0);
        assert_eq!(into_unit_box(1.0 + BOX_ZONE), 1.0);
        for k in -4000..4000 {
            let y = k as f64 * 0.00731;
            let u = into_unit_box(y);
            assert!((0.0..=1.0).contains(&u), "{y} -> {u}");
        }
        // Continuous with its slope at the joints: the quadratic zone meets the identity.
        let h = 1e-7;
        for joint in [BOX_ZONE, 1.0 - BOX_ZONE] {
            let left = (into_unit_box(joint) - into_unit_box(joint - h)) / h;
            let right = (into_unit_box(joint + h) - into_unit_box(joint)) / h;
            assert!((left - 1.0).abs() < 1e-6 && (right - 1.0).abs() < 1e-6);
        }
        // Mirror symmetry about each bound's preimage, periodicity 2(1 + 2a).
        let period = 2.0 * (1.0 + 2.0 * BOX_ZONE);
        for &y in &[-0.03, 0.2, 0.77, 1.02] {
            assert!((into_unit_box(y + 3.0 * period) - into_unit_box(y)).abs() < 1e-12);
            let mirrored = 2.0 * (-BOX_ZONE) - y;
            assert!((into_unit_box(mirrored) - into_unit_box(y)).abs() < 1e-12);
        }
    }

    #[test]
    fn default_parameters_match_hansens_table_for_n_8() {
        // Table 1's formulas for n = 8, λ = 10, rechecked term by term.
        let p = Parameters::new(8, 10);
        assert_eq!((p.weights.len(), p.mu), (10, 5));
        let positive: f64 = p.weights[..5].iter().sum();
        assert!((positive - 1.0).abs() < 1e-15);
        assert!(p.weights[..5].windows(2).all(|w| w[0] > w[1]));
        assert!(p.weights[5..].iter().all(|&w| w <= 0.0));
        // μ_eff for λ = 10: w' = ln 5.5 − ln i, i = 1..5.
        let w: Vec<f64> = (1..=5).map(|i| 5.5f64.ln() - (i as f64).ln()).collect();
        let mu_eff = w.iter().sum::<f64>().powi(2) / w.iter().map(|v| v * v).sum::<f64>();
        assert!((p.mu_eff - mu_eff).abs() < 1e-12);
        assert!(
            (p.mu_eff - 3.1673).abs() < 2e-4,
            "by hand: 3.7362² / 4.4074"
        );
        assert!((p.c_1 - 2.0 / (9.3f64.powi(2) + mu_eff)).abs() < 1e-15);
        assert!((p.c_sigma - (mu_eff + 2.0) / (13.0 + mu_eff)).abs() < 1e-15);
        assert!(
            (p.d_sigma - (1.0 + p.c_sigma)).abs() < 1e-15,
            "√((μ_eff−1)/9) < 1"
        );
        // The negative weights sum to −min(α_μ⁻, α_μeff⁻, α_posdef⁻).
        let negative: f64 = p.weights[5..].iter().sum();
        let alpha = (1.0 + p.c_1 / p.c_mu).min((1.0 - p.c_1 - p.c_mu) / (8.0 * p.c_mu));
        assert!(-negative <= alpha + 1e-12);
        assert!(p.c_1 + p.c_mu <= 1.0);
    }
}
