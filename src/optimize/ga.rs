//! The paper's genetic algorithm: Goldberg's simple GA with linear fitness scaling and elitism.
//!
//! # Encoding
//! Each parameter is a gene of `bits` bits (most significant first); the string is the genes
//! of parameters 0, 1, … in order, `L = dim · bits` bits long. A gene reads as the integer
//! `k ∈ [0, 2^bits − 1]` (plain binary, or reflected Gray code: `b_0 = g_0`,
//! `b_j = b_{j−1} ⊕ g_j`), and decodes to `x = lo (1 − t) + hi t` with `t = k / (2^bits − 1)`:
//! a grid of `2^bits` values including both bounds, the same value every time the same string
//! appears (so repeats are served from memory).
//!
//! # One generation (Goldberg ch. 3)
//! 1. **Fitness.** The objective g is minimized; the fitness is Goldberg's `f = C_max − g`
//!    ("Mapping objective functions to fitness form"), with C_max the largest finite
//!    objective of the current population: the worst string gets 0, a failed one (g = +∞)
//!    gets 0 too. (1/(1 + g) was rejected: it needs g ≥ 0 and depends on g's units.)
//! 2. **Linear scaling** (`prescale`/`scale`): `f' = a f + b` with the mean kept,
//!    `f'_avg = f_avg`, and `f'_max = c_mult · f_avg`; when that would make the smallest
//!    scaled fitness negative, the scaling is pinned instead to `f'_min = 0` with the mean still
//!    kept (`a = f_avg / (f_avg − f_min)`, `b = −f_min f_avg / (f_avg − f_min)`). A population
//!    of equal fitness is left unscaled. Since the worst string has `f = 0`, the scaling is the
//!    identity unless one string is super-fit (`f_max > c_mult f_avg`), which it tames.
//! 3. **Elitism.** The `elitism` best strings (lowest objective, first in the population on
//!    ties) pass unchanged; the other `n_pop − elitism` places are filled by offspring.
//! 4. **Selection** of `2⌈(n_pop − elitism)/2⌉` mates in proportion to f': roulette wheel
//!    (Goldberg's `select`, one spin per mate) or stochastic universal sampling (Baker 1987,
//!    one spin, equally spaced pointers, then a shuffle so that mates pair at random).
//! 5. **Crossover** of consecutive mates with probability `p_c`: single point (Goldberg's
//!    `crossover`, site uniform in `1..L`), two points, or uniform (each bit swapped with
//!    probability ½). Otherwise the children are copies of the parents.
//! 6. **Mutation** of each child: per string (with probability `p_m` one uniformly chosen bit
//!    flips — the reading of Table 3's 0.4) or per bit (each bit flips with probability `p_m`,
//!    Goldberg's `mutation`).
//!
//! Generation 0 is the random initial population (each bit a fair coin); `n_iter` generations
//! follow, so a run requests `n_pop (n_iter + 1)` points (3050 with Table 3's settings),
//! fewer distinct ones being evaluated.
//!
//! # Random streams
//! `seeds::stream(seed, Stage::Ga, [case, generation, role, index])`: role 0 draws string
//! `index` of the initial population, role 1 the selection of a generation, role 2 the
//! crossover and mutation of mating pair `index`.

use rand::RngExt;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::evaluator::Evaluator;
use super::feasibility::ranking_values;
use super::{
    Bounds, Generation, MethodName, Objective, OptimizationResult, OptimizeError, Run, StopReason,
    check_probability,
};
use crate::seeds::{Stage, stream};

/// How a gene's bits read as an integer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Coding {
    /// Plain binary, most significant bit first (Goldberg's `decode`).
    Binary,
    /// Reflected Gray code: neighbouring grid values differ in one bit.
    Gray,
}

/// How mates are drawn in proportion to scaled fitness.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Selection {
    /// One roulette-wheel spin per mate (Goldberg's `select`).
    Roulette,
    /// Stochastic universal sampling (Baker 1987): one spin, equally spaced pointers.
    Sus,
}

/// How two mates recombine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Crossover {
    /// Tails after one uniformly drawn site are swapped (Goldberg's `crossover`).
    SinglePoint,
    /// The segment between two distinct sites is swapped.
    TwoPoint,
    /// Each bit is swapped with probability ½.
    Uniform,
}

/// What the mutation probability `p_m` applies to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mutation {
    /// With probability `p_m`, one uniformly chosen bit of the string flips.
    PerString,
    /// Each bit flips with probability `p_m`.
    PerBit,
}

/// Settings of the genetic algorithm; defaults in [`GaSettings::DEFAULT`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GaSettings {
    /// Number of strings in the population, ≥ 2.
    pub n_pop: usize,
    /// Number of generations after the initial one, ≥ 1.
    pub n_iter: usize,
    /// Crossover probability per mating pair, in [0, 1].
    pub p_c: f64,
    /// Mutation probability, in [0, 1], per string or per bit as `mutation` says.
    pub p_m: f64,
    /// Fitness-scaling multiplier: the best string expects `c_mult` copies; > 1.
    pub c_mult: f64,
    /// Bits per parameter, 1 ..= 30: each parameter takes `2^bits` values.
    pub bits: u32,
    /// Gene reading.
    pub coding: Coding,
    /// Selection scheme.
    pub selection: Selection,
    /// Crossover type.
    pub crossover: Crossover,
    /// Mutation reading.
    pub mutation: Mutation,
    /// Best strings carried unchanged into the next generation, < `n_pop`.
    pub elitism: usize,
}

impl GaSettings {
    /// The defaults: Table 3 of the paper where it speaks, our readings elsewhere.
    pub const DEFAULT: GaSettings = GaSettings {
        n_pop: 50,   // Table 3
        n_iter: 60,  // Table 3
        p_c: 1.0,    // Table 3
        p_m: 0.4,    // Table 3, read per string (READING-NOTES 7)
        c_mult: 1.5, // Table 3
        // Not in the paper: 2^10 = 1024 levels, 1/1023 of each range (0.05 µm on a 50 µm
        // relief range), an 80-bit string for the 8 parameters.
        bits: 10,
        // Not in the paper. Measured on the zoo's 8-D sphere, Rastrigin and ellipsoid (5
        // seeds, 60 and 600 generations): SUS's median final objective was below roulette's
        // (or level, ellipsoid/Gray at 60); Gray beat plain binary at 600 generations on
        // Rastrigin (0.08 against 3.3) and the ellipsoid (30 against 85) and tied on the
        // sphere. SUS has the roulette's expected counts with the least spread (Baker 1987).
        coding: Coding::Gray,
        selection: Selection::Sus,
        crossover: Crossover::SinglePoint, // Goldberg's simple GA
        mutation: Mutation::PerString,     // READING-NOTES 7
        elitism: 1,                        // keeps the best design found in the population
    };

    /// Checks every rule; the error names the first field that breaks one.
    pub fn validate(&self) -> Result<(), OptimizeError> {
        let setting =
            |field, value: String, rule| Err(OptimizeError::Setting { field, value, rule });
        if self.n_pop < 2 {
            return setting("n_pop", self.n_pop.to_string(), "need at least 2 strings");
        }
        if self.n_iter < 1 {
            return setting(
                "n_iter",
                self.n_iter.to_string(),
                "need at least 1 generation",
            );
        }
        check_probability("p_c", self.p_c)?;
        check_probability("p_m", self.p_m)?;
        if !(self.c_mult > 1.0 && self.c_mult.is_finite()) {
            return setting("c_mult", self.c_mult.to_string(), "must be finite and > 1");
        }
        if !(1..=30).contains(&self.bits) {
            return setting("bits", self.bits.to_string(), "must lie in 1 ..= 30");
        }
        if self.elitism >= self.n_pop {
            return setting(
                "elitism",
                self.elitism.to_string(),
                "must be below n_pop, leaving room for offspring",
            );
        }
        Ok(())
    }
}

impl Default for GaSettings {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Stream roles, the third word of the stream path.
const INIT: u64 = 0;
const SELECTION: u64 = 1;
const MATING: u64 = 2;

/// Runs the GA; `settings` already validated.
pub(crate) fn run(
    objective: &dyn Objective,
    bounds: &Bounds,
    settings: &GaSettings,
    seed: u64,
    case: u64,
    observe: &mut dyn FnMut(&Generation),
) -> Result<OptimizationResult, OptimizeError> {
    let s = settings;
    let len = bounds.dim() * s.bits as usize;
    let mut evaluator = Evaluator::new(objective);
    let mut evaluate = |population: &[Vec<bool>], evaluator: &mut Evaluator| {
        let points: Vec<Vec<f64>> = population
            .iter()
            .map(|string| decode(string, bounds, s.bits, s.coding))
            .collect();
        let values = ranking_values(&evaluator.evaluate(&points));
        observe(
            evaluator
                .history()
                .last()
                .expect("a generation was recorded"),
        );
        values
    };

    let mut population: Vec<Vec<bool>> = (0..s.n_pop as u64)
        .map(|i| {
            let mut rng = stream(seed, Stage::Ga, &[case, 0, INIT, i]);
            (0..len).map(|_| rng.random::<bool>()).collect()
        })
        .collect();
    let mut values = evaluate(&population, &mut evaluator);
    for generation in 1..=s.n_iter as u64 {
        population = offspring(&population, &values, s, |role, index| {
            stream(seed, Stage::Ga, &[case, generation, role, index])
        });
        values = evaluate(&population, &mut evaluator);
    }
    let run = Run {
        population: s.n_pop,
        generations: s.n_iter + 1,
        requests: evaluator.requests(),
        best: evaluator.history().last().and_then(|g| g.best),
        stop: StopReason::Generations,
    };
    evaluator.finish(MethodName::Ga, vec![run])
}

/// Parameters of a string (see the module doc).
fn decode(string: &[bool], bounds: &Bounds, bits: u32, coding: Coding) -> Vec<f64> {
    let levels = ((1u64 << bits) - 1) as f64;
    string
        .chunks_exact(bits as usize)
        .enumerate()
        .map(|(i, gene)| {
            let mut k = 0u64;
            let mut previous = false;
            for &g in gene {
                let bit = match coding {
                    Coding::Binary => g,
                    Coding::Gray => previous ^ g,
                };
                previous = bit;
                k = (k << 1) | bit as u64;
            }
            bounds.at_fraction(i, k as f64 / levels)
        })
        .collect()
}

/// The next population from the current one and its objective values; `rng(role, index)`
/// gives the stream of a task.
fn offspring(
    population: &[Vec<bool>],
    values: &[f64],
    s: &GaSettings,
    rng: impl Fn(u64, u64) -> ChaCha8Rng,
) -> Vec<Vec<bool>> {
    let mut order: Vec<usize> = (0..population.len()).collect();
    order.sort_by(|&i, &j| values[i].total_cmp(&values[j]));
    let mut next: Vec<Vec<bool>> = order[..s.elitism]
        .iter()
        .map(|&i| population[i].clone())
        .collect();

    let scaled = scaled_fitness(&fitness(values), s.c_mult);
    let pairs = (s.n_pop - s.elitism).div_ceil(2);
    let mates = select(&scaled, 2 * pairs, s.selection, &mut rng(SELECTION, 0));
    for (pair, m) in mates.chunks_exact(2).enumerate() {
        let mut rng = rng(MATING, pair as u64);
        let mut a = population[m[0]].clone();
        let mut b = population[m[1]].clone();
        if rng.random_bool(s.p_c) {
            crossover(&mut a, &mut b, s.crossover, &mut rng);
        }
        mutate(&mut a, s.p_m, s.mutation, &mut rng);
        mutate(&mut b, s.p_m, s.mutation, &mut rng);
        next.push(a);
        if next.len() < s.n_pop {
            next.push(b);
        }
    }
    next
}

/// Goldberg's fitness of a minimized objective: `C_max − g`, C_max the largest finite value;
/// 0 for a failed (infinite) value.
fn fitness(values: &[f64]) -> Vec<f64> {
    let c_max = values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(f64::NEG_INFINITY, f64::max);
    values
        .iter()
        .map(|&v| if v.is_finite() { c_max - v } else { 0.0 })
        .collect()
}

/// Coefficients `(a, b)` of the linear scaling `f' = a f + b` (Goldberg's `prescale`): mean
/// kept and `f'_max = c_mult f_avg`, unless that makes `f'_min < 0`, then `f'_min = 0`
/// with the mean kept. `(1, 0)` when the fitness is uniform.
fn scaling_coefficients(f_min: f64, f_avg: f64, f_max: f64, c_mult: f64) -> (f64, f64) {
    if f_min > (c_mult * f_avg - f_max) / (c_mult - 1.0) {
        let delta = f_max - f_avg;
        if delta > 0.0 {
            return (
                (c_mult - 1.0) * f_avg / delta,
                f_avg * (f_max - c_mult * f_avg) / delta,
            );
        }
    } else {
        let delta = f_avg - f_min;
        if delta > 0.0 {
            return (f_avg / delta, -f_min * f_avg / delta);
        }
    }
    (1.0, 0.0)
}

/// Linearly scaled fitness (Goldberg's `scale`), clamped at 0 against rounding.
fn scaled_fitness(fitness: &[f64], c_mult: f64) -> Vec<f64> {
    let f_min = fitness.iter().copied().fold(f64::INFINITY, f64::min);
    let f_max = fitness.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let f_avg = fitness.iter().sum::<f64>() / fitness.len() as f64;
    let (a, b) = scaling_coefficients(f_min, f_avg, f_max, c_mult);
    fitness.iter().map(|&f| (a * f + b).max(0.0)).collect()
}

/// `count` indices drawn in proportion to `weights` (uniformly if they are all zero).
fn select(weights: &[f64], count: usize, scheme: Selection, rng: &mut ChaCha8Rng) -> Vec<usize> {
    let total: f64 = weights.iter().sum();
    let uniform;
    let weights = if total > 0.0 {
        weights
    } else {
        uniform = vec![1.0; weights.len()];
        &uniform[..]
    };
    let total: f64 = weights.iter().sum();
    // Index of the slot holding `point ∈ [0, total)` on the wheel; the last slot of positive
    // width when rounding carries `point` past the partial sums.
    let last = weights
        .iter()
        .rposition(|&w| w > 0.0)
        .expect("a positive weight");
    let slot = |point: f64, from: usize, partial: &mut f64| {
        let mut i = from;
        while i < last && *partial + weights[i] <= point {
            *partial += weights[i];
            i += 1;
        }
        i
    };
    match scheme {
        Selection::Roulette => (0..count)
            .map(|_| {
                let point = rng.random::<f64>() * total;
                slot(point, 0, &mut 0.0)
            })
            .collect(),
        Selection::Sus => {
            let spacing = total / count as f64;
            let start = rng.random::<f64>() * spacing;
            let (mut i, mut partial) = (0, 0.0);
            let mut chosen: Vec<usize> = (0..count)
                .map(|k| {
                    i = slot(start + k as f64 * spacing, i, &mut partial);
                    i
                })
                .collect();
            chosen.shuffle(rng);
            chosen
        }
    }
}

/// Recombines `a` and `b` in place.
fn crossover(a: &mut [bool], b: &mut [bool], kind: Crossover, rng: &mut ChaCha8Rng) {
    let len = a.len();
    if len < 2 {
        return;
    }
    let (from, to) = match kind {
        Crossover::SinglePoint => (rng.random_range(1..len), len),
        Crossover::TwoPoint if len >= 3 => {
            let s1 = rng.random_range(1..len);
            let mut s2 = rng.random_range(1..len - 1);
            if s2 >= s1 {
                s2 += 1;
            }
            (s1.min(s2), s1.max(s2))
        }
        Crossover::TwoPoint => (1, len),
        Crossover::Uniform => {
            for (x, y) in a.iter_mut().zip(b.iter_mut()) {
                if rng.random::<bool>() {
                    std::mem::swap(x, y);
                }
            }
            return;
        }
    };
    a[from..to].swap_with_slice(&mut b[from..to]);
}

/// Mutates `string` in place.
fn mutate(string: &mut [bool], p_m: f64, kind: Mutation, rng: &mut ChaCha8Rng) {
    match kind {
        Mutation::PerString => {
            if rng.random_bool(p_m) {
                let j = rng.random_range(0..string.len());
                string[j] = !string[j];
            }
        }
        Mutation::PerBit => {
            for bit in string.iter_mut() {
                if rng.random_bool(p_m) {
                    *bit = !*bit;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stats(f: &[f64]) -> (f64, f64, f64) {
        let min = f.iter().copied().fold(f64::INFINITY, f64::min);
        let max = f.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (min, f.iter().sum::<f64>() / f.len() as f64, max)
    }

    #[test]
    fn scaling_keeps_the_mean_and_sets_the_max_to_c_mult_times_the_mean() {
        // Moderate spread: f_min = 4 > (1.5·5 − 6)/0.5 = 3, the normal case.
        let f = [4.0, 5.0, 5.0, 6.0];
        let (a, b) = scaling_coefficients(4.0, 5.0, 6.0, 1.5);
        // By hand: a = 0.5·5/1 = 2.5, b = 5·(6 − 7.5)/1 = −7.5.
        assert_eq!((a, b), (2.5, -7.5));
        let (min, mean, max) = stats(&scaled_fitness(&f, 1.5));
        assert!((mean - 5.0).abs() < 1e-12);
        assert!((max - 1.5 * 5.0).abs() < 1e-12);
        assert!((min - 2.5).abs() < 1e-12);
    }

    #[test]
    fn scaling_is_pinned_at_a_zero_minimum_when_the_stretch_would_go_negative() {
        // f_avg = 8, f_max = 11: the normal stretch (a = 4/3, b = −8/3) would map f_min = 1
        // to −4/3. Goldberg's test: f_min = 1 ≤ (1.5·8 − 11)/0.5 = 2, so pin f'_min = 0:
        // a = 8/7, b = −8/7 by hand.
        let f = [1.0, 10.0, 10.0, 11.0];
        let (a, b) = scaling_coefficients(1.0, 8.0, 11.0, 1.5);
        assert!((a - 8.0 / 7.0).abs() < 1e-15 && (b + 8.0 / 7.0).abs() < 1e-15);
        let scaled = scaled_fitness(&f, 1.5);
        let (min, mean, max) = stats(&scaled);
        assert!(min.abs() < 1e-12, "min {min}");
        assert!((mean - 8.0).abs() < 1e-12);
        assert!(
            (max - 80.0 / 7.0).abs() < 1e-12,
            "max {max} stays below c_mult·mean"
        );
        // A population whose worst is already 0 is left as is in this branch.
        assert_eq!(scaling_coefficients(0.0, 7.5, 11.0, 1.5), (1.0, 0.0));
    }

    #[test]
    fn scaling_tames_a_super_fit_string_without_going_negative() {
        // The GA's own fitness C_max − g has f_min = 0; one super-fit string.
        let f = [0.0, 1.0, 1.0, 10.0];
        let (min, mean, max) = stats(&scaled_fitness(&f, 1.5));
        assert!((mean - 3.0).abs() < 1e-12);
        assert!((max - 4.5).abs() < 1e-12);
        assert!(min > 0.0);
    }

    #[test]
    fn uniform_fitness_is_left_unscaled() {
        assert_eq!(scaling_coefficients(2.0, 2.0, 2.0, 1.5), (1.0, 0.0));
        assert_eq!(scaled_fitness(&[0.0, 0.0], 2.0), vec![0.0, 0.0]);
    }

    #[test]
    fn fitness_is_worst_minus_objective_and_failures_get_zero() {
        assert_eq!(
            fitness(&[3.0, 1.0, f64::INFINITY, 2.0]),
            vec![0.0, 2.0, 0.0, 1.0]
        );
    }

    #[test]
    fn gray_and_binary_genes_decode_to_the_grid_including_both_bounds() {
        let b = Bounds::new(vec![-1.0, 0.0], vec![1.0, 7.0]).unwrap();
        let bits = |s: &str| s.chars().map(|c| c == '1').collect::<Vec<_>>();
        // 3 bits: 8 levels, t = k/7.
        assert_eq!(
            decode(&bits("000111"), &b, 3, Coding::Binary),
            vec![-1.0, 7.0]
        );
        // Gray 111 → binary 101 = 5; Gray 010 → binary 011 = 3.
        let x = decode(&bits("111010"), &b, 3, Coding::Gray);
        assert!((x[0] - (-1.0 + 2.0 * 5.0 / 7.0)).abs() < 1e-15);
        assert_eq!(x[1], 3.0);
        // Neighbouring Gray codes decode to neighbouring levels.
        let gray = ["000", "001", "011", "010", "110", "111", "101", "100"];
        for (k, g) in gray.iter().enumerate() {
            let one = Bounds::new(vec![0.0], vec![7.0]).unwrap();
            assert_eq!(decode(&bits(g), &one, 3, Coding::Gray), vec![k as f64]);
        }
    }

    #[test]
    fn selection_frequencies_follow_the_weights() {
        let weights = [1.0, 0.0, 3.0, 4.0];
        for scheme in [Selection::Roulette, Selection::Sus] {
            let mut counts = [0usize; 4];
            for trial in 0..2000 {
                let mut rng = stream(1, Stage::Ga, &[99, trial]);
                for i in select(&weights, 8, scheme, &mut rng) {
                    counts[i] += 1;
                }
            }
            assert_eq!(counts[1], 0, "{scheme:?} picked a zero-weight string");
            let share = |i: usize| counts[i] as f64 / 16000.0;
            for (i, w) in weights.iter().enumerate() {
                assert!(
                    (share(i) - w / 8.0).abs() < 0.01,
                    "{scheme:?} {i}: {counts:?}"
                );
            }
        }
        // SUS hands each string its expected count, rounded up or down.
        let mut rng = stream(1, Stage::Ga, &[98]);
        let mut counts = [0usize; 4];
        for i in select(&weights, 8, Selection::Sus, &mut rng) {
            counts[i] += 1;
        }
        assert_eq!(counts, [1, 0, 3, 4]);
    }

    #[test]
    fn crossover_swaps_segments_and_keeps_the_bit_multiset() {
        for kind in [
            Crossover::SinglePoint,
            Crossover::TwoPoint,
            Crossover::Uniform,
        ] {
            for trial in 0..50 {
                let mut rng = stream(2, Stage::Ga, &[trial]);
                let mut a = vec![true; 40];
                let mut b = vec![false; 40];
                crossover(&mut a, &mut b, kind, &mut rng);
                // Complementary children: each position holds one true and one false.
                assert!(a.iter().zip(&b).all(|(x, y)| x != y));
                let changes = a.windows(2).filter(|w| w[0] != w[1]).count();
                match kind {
                    Crossover::SinglePoint => {
                        assert_eq!(changes, 1, "one site");
                        assert!(a[0], "site ≥ 1");
                    }
                    Crossover::TwoPoint => {
                        assert!(changes == 2 || (changes == 1 && !a[39]), "{a:?}");
                        assert!(a[0]);
                    }
                    Crossover::Uniform => {}
                }
            }
        }
    }

    #[test]
    fn per_string_mutation_flips_one_bit_with_probability_p_m() {
        let mut flipped = 0;
        for trial in 0..4000 {
            let mut rng = stream(3, Stage::Ga, &[trial]);
            let mut s = vec![false; 80];
            mutate(&mut s, 0.4, Mutation::PerString, &mut rng);
            let ones = s.iter().filter(|&&b| b).count();
            assert!(ones <= 1);
            flipped += ones;
        }
        assert!((flipped as f64 / 4000.0 - 0.4).abs() < 0.03, "{flipped}");
        let mut rng = stream(3, Stage::Ga, &[5000]);
        let mut s = vec![false; 10_000];
        mutate(&mut s, 0.1, Mutation::PerBit, &mut rng);
        let ones = s.iter().filter(|&&b| b).count();
        assert!((ones as f64 - 1000.0).abs() < 100.0, "{ones}");
    }
}
