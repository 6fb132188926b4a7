//! Robust objectives: the q-quantile of a design's objective over K samples of manufacturing
//! errors inside the k-chart (section 4.4, the error model of the Monte-Carlo).
//!
//! For a design x (the relief of both gears) and an objective f of the flank profiles,
//!
//! R_q(x) = Q_q{ f(x + ε_k(x)) : k = 0 … K − 1 },
//!
//! where ε_k(x) are the profile deviations that the k-chart of design x ([`KChart::new`]: its
//! zones and band widths follow the design's relief) gives to the k-th standard draw z_k
//! ([`KChart::deviations`]), with the tilts across the face it draws where the tolerances
//! have them ([`KChart::tilt`]), and Q_q is the type-7 sample quantile
//! ([`crate::stats::quantile`]).
//! With q = 0.9, R is the value that 90 % of the manufactured pairs stay below, as far as K
//! samples can tell.
//!
//! # Common random numbers
//! z_k is drawn from `seeds::stream(seed, Stage::Robust, [name_word(objective), k])` by
//! [`StandardDraw::sample`]: it depends on the study seed, the objective's name and the sample
//! index only. Every design of an optimization (and every optimizer on that objective, and the
//! objectives table of every case) sees the same K draws, so two designs are compared on the
//! same manufactured errors and R is a deterministic function of the design; and any sample can
//! be computed alone, on any thread or machine, with the same numbers.
//!
//! # What is evaluated
//! [`sample_values`] builds the K perturbed profile pairs and evaluates the caller's `f` on them
//! in parallel (rayon, collected in order); [`quantile_over_samples`] reduces them. The caller
//! (the runner's engine, `crate::run::Engine`) supplies f: the static objective of the
//! perturbed pair, or the Monte-Carlo's dynamic model of it. A sample whose evaluation fails fails the design (its
//! quantile would be undefined), with the sample named.

use rayon::prelude::*;

use crate::contact::FlankProfile;
use crate::gear::Relief;
use crate::seeds::{Stage, name_word, stream};
use crate::stats::quantile;

use super::kchart::{DrawnTilt, KChart, StandardDraw};

/// Draw `k` of the robust objective named `objective` under study seed `seed`, for
/// `profile_points` even nodes per gear.
pub fn draw(seed: u64, objective: &str, profile_points: usize, k: usize) -> StandardDraw {
    let mut rng = stream(seed, Stage::Robust, &[name_word(objective), k as u64]);
    StandardDraw::sample(profile_points, &mut rng)
}

/// The perturbed flank profiles of sample `k`: the design's relief with the deviations of
/// `draw` on its k-chart.
pub fn perturbed_profiles(
    chart: &KChart,
    relief: &[Relief; 2],
    draw: &StandardDraw,
) -> [FlankProfile; 2] {
    let [dp, dg] = chart.deviations(draw);
    [
        FlankProfile {
            relief: relief[0],
            deviation: Some(dp),
        },
        FlankProfile {
            relief: relief[1],
            deviation: Some(dg),
        },
    ]
}

/// A measure of a perturbed pair: its flank profiles and its tilt across the face.
pub type SampleMeasure<'a> =
    dyn Fn(&[FlankProfile; 2], &DrawnTilt) -> Result<f64, String> + Sync + 'a;

/// `f` on each of the `samples` perturbed pairs of `relief` (draws 0 … K − 1 of `objective`:
/// profiles and tilt), in sample order; the first failure, named by its sample, if any.
pub fn sample_values(
    chart: &KChart,
    relief: &[Relief; 2],
    seed: u64,
    objective: &str,
    samples: usize,
    f: &SampleMeasure,
) -> Result<Vec<f64>, String> {
    let values: Vec<Result<f64, String>> = (0..samples)
        .into_par_iter()
        .map(|k| {
            let d = draw(seed, objective, chart.profile_points, k);
            f(&perturbed_profiles(chart, relief, &d), &chart.tilt(&d))
        })
        .collect();
    values
        .into_iter()
        .enumerate()
        .map(|(k, v)| v.map_err(|e| format!("tolerance sample {k}: {e}")))
        .collect()
}

/// The q-quantile of `f` over the `samples` perturbed profile pairs of `relief`.
pub fn quantile_over_samples(
    chart: &KChart,
    relief: &[Relief; 2],
    seed: u64,
    objective: &str,
    (q, samples): (f64, usize),
    f: &SampleMeasure,
) -> Result<f64, String> {
    let values = sample_values(chart, relief, seed, objective, samples, f)?;
    quantile(values, q).ok_or_else(|| "no tolerance samples".to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study;

    fn paper() -> study::Study {
        let text =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/paper.yaml"))
                .unwrap();
        study::parse(&text).unwrap()
    }

    #[test]
    fn draws_depend_on_seed_objective_and_index_only() {
        let a = draw(1, "robust", 8, 3);
        assert_eq!(a, draw(1, "robust", 8, 3));
        assert_ne!(a, draw(1, "robust", 8, 4));
        assert_ne!(a, draw(2, "robust", 8, 3));
        assert_ne!(a, draw(1, "other", 8, 3));
        assert_eq!(a.gears[0].len(), 10);
    }

    #[test]
    fn designs_see_the_same_normal_at_the_same_node() {
        // Two designs that differ in the gear's tip-relief start only: the pinion's deviation
        // is the same, and so are the gear's even nodes far from the moved boundary.
        let s = paper();
        let t = s.tolerance.unwrap();
        let mut relief = match &s.case("D_paper").unwrap().profile {
            study::CaseProfile::Fixed(r) => *r,
            _ => unreachable!(),
        };
        let d = draw(s.seed, "robust", t.profile_points, 0);
        let one = KChart::new(&s.pair, &relief, &t).deviations(&d);
        relief[1].tip_start_roll += 0.3f64.to_radians();
        let chart = KChart::new(&s.pair, &relief, &t);
        let two = chart.deviations(&d);
        assert_eq!(one[0], two[0]);
        let band = &chart.gears[1];
        let mut shared = 0;
        for (x, v) in band.nodes.iter().zip(&two[1].values) {
            if let Some(i) = one[1].rolls.iter().position(|r| r == x) {
                assert_eq!(one[1].values[i], *v);
                shared += 1;
            }
        }
        assert!(
            shared >= band.nodes.len() - 2,
            "{shared} of {}",
            band.nodes.len()
        );
    }
}
