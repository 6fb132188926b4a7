//! Small statistics shared by the stages: sample quantiles, the normal tail, a distribution-free
//! confidence interval of a quantile, and the Wilcoxon–Mann–Whitney rank-sum test.
//!
//! - [`quantile`]: Hyndman & Fan's type 7 (linear between order statistics, R's and NumPy's
//!   default): `h = (n − 1) q`, `Q = x_(⌊h⌋) + (h − ⌊h⌋)(x_(⌊h⌋+1) − x_(⌊h⌋))`, 0-based.
//! - [`quantile_interval`]: order statistics `x_(l) ≤ Q_q ≤ x_(u)` that bracket the q-quantile
//!   of the population with at least the asked confidence, from the binomial law of the number
//!   of samples below it (Conover, *Practical Nonparametric Statistics*, 3rd ed., §3.2).
//! - [`rank_sum`]: the two-sided Wilcoxon–Mann–Whitney test of two independent samples
//!   (Mann & Whitney 1947): `U = Σ_i Σ_j [x_i > y_j] + ½ [x_i = y_j]`; the exact null
//!   distribution of U by the recursion `c(u; m, n) = c(u − n; m − 1, n) + c(u; m, n − 1)` when
//!   there are no ties and `m n ≤ 2500`, otherwise the normal approximation with the tie
//!   correction of the variance and a continuity correction of ½ (the method SciPy's
//!   `mannwhitneyu` calls `exact` and `asymptotic`).

use serde::{Deserialize, Serialize};

/// The q-quantile of `values` (type 7: linear between order statistics); `None` when empty.
pub fn quantile(mut values: Vec<f64>, q: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    Some(sorted_quantile(&values, q))
}

/// The q-quantile (type 7) of `sorted`, ascending and non-empty.
/// An order statistic that is hit exactly is returned as it is, so infinite values above it
/// (misses counted as +∞) do not turn it into NaN.
pub fn sorted_quantile(sorted: &[f64], q: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * q;
    let (i, t) = (h.floor() as usize, h - h.floor());
    if t == 0.0 {
        return sorted[i];
    }
    let j = (i + 1).min(sorted.len() - 1);
    sorted[i] + t * (sorted[j] - sorted[i])
}

/// Complementary error function, Chebyshev fit of Numerical Recipes (2nd ed., §6.2, `erfcc`):
/// relative error below 1.2e-7 everywhere.
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 { r } else { 2.0 - r }
}

/// P(Z > z) for a standard normal Z.
pub fn normal_sf(z: f64) -> f64 {
    0.5 * erfc(z / std::f64::consts::SQRT_2)
}

/// 0-based ranks `(l, u)` of the order statistics of `n` samples that bracket the population's
/// q-quantile with probability ≥ `confidence`: the number B of samples below the quantile is
/// Binomial(n, q), and `P(l < B ≤ u) ≥ confidence` with equal tails at most `(1 − confidence)/2`
/// each. `None` when n is too small for that confidence.
pub fn quantile_interval(n: usize, q: f64, confidence: f64) -> Option<(usize, usize)> {
    if n == 0 {
        return None;
    }
    // P(B = k), k = 0..=n, by the ratio recursion from the mode's side in log space.
    let ln_pmf =
        |k: usize| -> f64 { ln_choose(n, k) + k as f64 * q.ln() + (n - k) as f64 * (1.0 - q).ln() };
    let pmf: Vec<f64> = (0..=n).map(|k| ln_pmf(k).exp()).collect();
    let tail = (1.0 - confidence) / 2.0;
    // x_(l) ≤ Q unless B ≤ l: the largest l with P(B ≤ l) ≤ tail.
    let mut below = 0.0;
    let mut l = None;
    for (k, p) in pmf.iter().enumerate() {
        below += p;
        if below > tail {
            break;
        }
        l = Some(k);
    }
    // x_(u) ≥ Q unless B ≥ u + 1: the smallest u with P(B ≥ u + 1) ≤ tail.
    let mut above = 0.0;
    let mut u = None;
    for k in (1..=n).rev() {
        above += pmf[k];
        if above > tail {
            break;
        }
        u = Some(k - 1);
    }
    match (l, u) {
        (Some(l), Some(u)) if l <= u => Some((l, u)),
        _ => None,
    }
}

/// ln C(n, k).
fn ln_choose(n: usize, k: usize) -> f64 {
    ln_factorial(n) - ln_factorial(k) - ln_factorial(n - k)
}

fn ln_factorial(n: usize) -> f64 {
    (2..=n).map(|i| (i as f64).ln()).sum()
}

/// The outcome of a rank-sum test of `x` against `y`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RankSum {
    /// Mann–Whitney U of x: the count of pairs with x above y, ties counting ½.
    pub u: f64,
    /// Two-sided p-value of the null "x and y come from the same distribution".
    pub p: f64,
    /// Whether `p` is exact (no ties, small samples) or from the normal approximation.
    pub exact: bool,
}

/// The two-sided Wilcoxon–Mann–Whitney rank-sum test; `None` if a sample is empty or holds a
/// non-finite value.
pub fn rank_sum(x: &[f64], y: &[f64]) -> Option<RankSum> {
    let (m, n) = (x.len(), y.len());
    if m == 0 || n == 0 || !x.iter().chain(y).all(|v| v.is_finite()) {
        return None;
    }
    let mut u = 0.0;
    for a in x {
        for b in y {
            u += if a > b {
                1.0
            } else if a == b {
                0.5
            } else {
                0.0
            };
        }
    }
    let mut all: Vec<f64> = x.iter().chain(y).copied().collect();
    all.sort_by(f64::total_cmp);
    // Σ (t³ − t) over the groups of tied values.
    let mut ties = 0.0;
    let mut i = 0;
    while i < all.len() {
        let j = all[i..].iter().take_while(|&&v| v == all[i]).count();
        ties += (j as f64).powi(3) - j as f64;
        i += j;
    }
    let (mf, nf) = (m as f64, n as f64);
    if ties == 0.0 && m * n <= 2500 {
        let counts = u_distribution(m, n);
        let total: f64 = counts.iter().sum();
        // Two-sided: twice the smaller tail at the observed U (U is an integer here).
        let k = u as usize;
        let lower: f64 = counts[..=k].iter().sum::<f64>() / total;
        let upper: f64 = counts[k..].iter().sum::<f64>() / total;
        return Some(RankSum {
            u,
            p: (2.0 * lower.min(upper)).min(1.0),
            exact: true,
        });
    }
    let mean = mf * nf / 2.0;
    let big_n = mf + nf;
    let variance = mf * nf / 12.0 * ((big_n + 1.0) - ties / (big_n * (big_n - 1.0)));
    let p = if variance > 0.0 {
        let z = ((u - mean).abs() - 0.5).max(0.0) / variance.sqrt();
        (2.0 * normal_sf(z)).min(1.0)
    } else {
        1.0
    };
    Some(RankSum { u, p, exact: false })
}

/// Counts of each U = 0..=m n under the null, for samples of m and n distinct values.
fn u_distribution(m: usize, n: usize) -> Vec<f64> {
    // c[a][b] = counts for sizes (a, b), built up in b for each a.
    let mut c: Vec<Vec<Vec<f64>>> = vec![vec![Vec::new(); n + 1]; m + 1];
    for a in 0..=m {
        for b in 0..=n {
            c[a][b] = if a == 0 || b == 0 {
                vec![1.0]
            } else {
                let mut v = vec![0.0; a * b + 1];
                // The largest value is in x (adds b to U) or in y (adds nothing).
                for (k, w) in c[a - 1][b].iter().enumerate() {
                    v[k + b] += w;
                }
                for (k, w) in c[a][b - 1].iter().enumerate() {
                    v[k] += w;
                }
                v
            };
        }
    }
    std::mem::take(&mut c[m][n])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_interpolate_between_order_statistics() {
        let v = vec![4.0, 1.0, 3.0, 2.0, 5.0];
        assert_eq!(quantile(v.clone(), 0.5), Some(3.0));
        assert_eq!(quantile(v.clone(), 0.0), Some(1.0));
        assert_eq!(quantile(v.clone(), 1.0), Some(5.0));
        assert!((quantile(v, 0.05).unwrap() - 1.2).abs() < 1e-12);
        assert_eq!(quantile(vec![], 0.5), None);
        // The median of 8 hits and 7 misses is the 8th hit, not NaN.
        let mut hits: Vec<f64> = (1..=8).map(f64::from).collect();
        hits.extend([f64::INFINITY; 7]);
        assert_eq!(sorted_quantile(&hits, 0.5), 8.0);
    }

    #[test]
    fn erfc_matches_tabulated_values() {
        // erfc(0) = 1, erfc(1) = 0.157299207050285, erfc(3/√2) = 0.00269979606326019.
        assert!((erfc(0.0) - 1.0).abs() < 1e-7);
        assert!((erfc(1.0) / 0.157_299_207_050_285 - 1.0).abs() < 2e-7);
        assert!((erfc(3.0 / 2f64.sqrt()) / 0.002_699_796_063_260_19 - 1.0).abs() < 2e-7);
        assert!((erfc(-1.0) - (2.0 - 0.157_299_207_050_285)).abs() < 2e-7);
        assert!((normal_sf(1.959_963_985) - 0.025).abs() < 1e-8);
    }

    #[test]
    fn exact_rank_sum_matches_counting_by_hand() {
        // Complete separation of 5 and 5: U = 0, P = 2 / C(10, 5) = 2/252.
        let r = rank_sum(&[1.0, 2.0, 3.0, 4.0, 5.0], &[6.0, 7.0, 8.0, 9.0, 10.0]).unwrap();
        assert_eq!(r.u, 0.0);
        assert!(r.exact);
        assert!((r.p - 2.0 / 252.0).abs() < 1e-15);
        // SciPy's documented example (mannwhitneyu, males against females): U = 17,
        // exact p = 0.1111 (= 14/126 by enumeration of the C(9, 4) = 126 orderings).
        let males = [19.0, 22.0, 16.0, 29.0, 24.0];
        let females = [20.0, 11.0, 17.0, 12.0];
        let r = rank_sum(&males, &females).unwrap();
        assert_eq!(r.u, 17.0);
        assert!((r.p - 14.0 / 126.0).abs() < 1e-12, "{}", r.p);
        // The distribution sums to C(m + n, m) and is symmetric.
        let c = u_distribution(4, 6);
        assert_eq!(c.iter().sum::<f64>(), 210.0);
        assert!(c.iter().zip(c.iter().rev()).all(|(a, b)| a == b));
    }

    #[test]
    fn rank_sum_with_ties_uses_the_corrected_normal_approximation() {
        // x = [1, 2, 2, 3], y = [2, 3, 4, 5], by hand: x = 1 is above nothing; each x = 2 ties
        // y = 2 (½); x = 3 is above y = 2 and ties y = 3 (1½): U = 2.5.
        let x = [1.0, 2.0, 2.0, 3.0];
        let y = [2.0, 3.0, 4.0, 5.0];
        let r = rank_sum(&x, &y).unwrap();
        assert!(!r.exact);
        assert_eq!(r.u, 2.5);
        // Ties: {2, 2, 2} and {3, 3}: Σ t³ − t = 24 + 6 = 30; σ² = 16/12 (9 − 30/56).
        let sd = (16.0 / 12.0 * (9.0 - 30.0 / 56.0f64)).sqrt();
        let z = ((2.5f64 - 8.0).abs() - 0.5) / sd;
        assert!((r.p - 2.0 * normal_sf(z)).abs() < 1e-15);
        assert!((0.05..0.2).contains(&r.p), "{}", r.p);
    }

    #[test]
    fn the_quantile_interval_has_its_coverage() {
        // n = 200, q = 0.9: B ~ Bin(200, 0.9), mean 180, sd 4.24: about ranks 171–188.
        let (l, u) = quantile_interval(200, 0.9, 0.95).unwrap();
        assert!(
            (169..=173).contains(&l) && (186..=190).contains(&u),
            "{l} {u}"
        );
        // Coverage by simulation of a uniform population (Q_0.9 = 0.9).
        use rand::RngExt;
        let mut covered = 0;
        for t in 0..2000 {
            let mut rng = crate::seeds::stream(5, crate::seeds::Stage::MonteCarlo, &[t]);
            let mut v: Vec<f64> = (0..200).map(|_| rng.random::<f64>()).collect();
            v.sort_by(f64::total_cmp);
            covered += usize::from(v[l] <= 0.9 && 0.9 <= v[u]);
        }
        assert!(covered as f64 / 2000.0 >= 0.94, "{covered}");
        assert_eq!(quantile_interval(5, 0.9, 0.95), None);
    }
}
