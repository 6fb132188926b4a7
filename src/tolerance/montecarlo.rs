//! Monte-Carlo of a design under random manufacturing errors (the paper's case F, Fig. 7).
//!
//! For each sample s (its own seeded stream, so the draw is the same for any thread count):
//! 1. draw a random deviation of each gear's profile inside the k-chart ([`KChart::draw`]),
//!    and the tilts across the face where the tolerances have them ([`KChart::tilt`]);
//! 2. run the loaded contact analysis of the perturbed pair at the load, STE_s(t) (the
//!    caller's: the plane model, or the slice model where the design, the load or the tilt
//!    departs from a straight, aligned face);
//! 3. the transmission error the deviation causes, e_s(t) = STE_s(t) − STE_nominal(t), is
//!    reduced to its first `harmonics` mesh harmonics and fed to the dynamic model as the
//!    displacement excitation e(τ) of the contact functions (x − e); k(t) stays that of the
//!    nominal profile, as in the paper (section 4.4), unless `own_stiffness` asks for the
//!    perturbed pair's own k(t);
//! 4. sweep the speeds.
//!
//! Per speed: median and 5–95 % band (linear interpolation between order statistics, Hyndman
//! & Fan type 7) of the DTE RMS over the samples; the share of samples below the reference
//! (case A) at every speed, and the share below it averaged over the speeds. Per sample: the
//! speed-averaged RMS, and the caller's static measures of the perturbed pair (the study's STE
//! objectives, e.g. the three-load mean of seven harmonics), so that their distribution over the
//! samples can be set beside a robust objective's.
//!
//! The samples are independent of each other, so [`MonteCarlo::outcomes`] computes any subset of
//! them (a shard of a cluster run computes its share) and [`MonteCarlo::summarize`] turns all of
//! them, wherever they were computed, into the statistics; [`MonteCarlo::run`] is both in one.

use std::collections::BTreeMap;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::contact::{FlankProfile, SteResult};
use crate::dynamics::{GearMesh, MeshParameters, SweepSettings, sweep};
use crate::gear::{Pair, Relief};
use crate::seeds::{Stage, stream};
use crate::signal::harmonics_of;
use crate::stats::quantile;
use crate::study::ToleranceSettings;

use super::kchart::{DrawnTilt, KChart, StandardDraw};
use super::robust::perturbed_profiles;

/// The STE of a perturbed pair at the Monte-Carlo's load: its flank profiles and its tilt.
pub type PerturbedSte<'a> =
    dyn Fn(&[FlankProfile; 2], &DrawnTilt) -> Result<SteResult, String> + Sync + 'a;

/// What the Monte-Carlo of one design at one load needs.
pub struct MonteCarlo<'a> {
    pub pair: &'a Pair,
    /// The STE of a sample's perturbed pair at the load.
    pub ste: &'a PerturbedSte<'a>,
    /// The design (nominal relief of both gears).
    pub relief: [Relief; 2],
    /// STE of the nominal design at the load.
    pub nominal: &'a SteResult,
    pub tolerance: ToleranceSettings,
    pub sweep: SweepSettings,
    pub damping_ratio: f64,
    /// λ of eq. (5) (1/m).
    pub smoothing: f64,
    pub seed: u64,
    /// The case's stream word ([`crate::seeds::name_word`]), part of every sample's stream.
    pub case_word: u64,
    /// Measures of each sample's perturbed profiles, beside its sweep.
    pub measures: Option<SampleMeasures<'a>>,
}

/// Measures of a perturbed pair (its flank profiles and its tilt), `None` where one failed.
pub type Measures<'a> = dyn Fn(&[FlankProfile; 2], &DrawnTilt) -> Vec<Option<f64>> + Sync + 'a;

/// Named measures of a perturbed pair, evaluated on every sample.
pub struct SampleMeasures<'a> {
    /// Their names, in the order `f` returns them.
    pub names: Vec<String>,
    /// The measures, in the order of `names`.
    pub f: &'a Measures<'a>,
}

/// A sample that could not be evaluated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleFailure {
    pub sample: usize,
    pub message: String,
}

/// One drawn profile pair sampled along the roll angle, for the k-chart figure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DrawnProfile {
    /// Per gear (pinion, gear): (roll angle in deg, deviation in µm).
    pub pinion: Vec<(f64, f64)>,
    pub gear: Vec<(f64, f64)>,
}

/// The k-chart band of one gear in report units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BandZone {
    pub roll_lo_deg: f64,
    pub roll_hi_deg: f64,
    pub half_width_um: f64,
    pub relief: bool,
}

/// Everything the Monte-Carlo found (results.json's "monte_carlo").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MonteCarloResult {
    pub samples: usize,
    pub seed: u64,
    pub load: String,
    /// Harmonics of e(t) fed to the dynamics.
    pub harmonics: usize,
    pub own_stiffness: bool,
    pub rpm: Vec<f64>,
    pub rms_median: Vec<Option<f64>>,
    pub rms_p05: Vec<Option<f64>>,
    pub rms_p95: Vec<Option<f64>>,
    /// Share of samples whose RMS lies below the reference at every speed.
    pub probability_below_case_a: Option<f64>,
    /// Share of samples below the reference, averaged over the speeds.
    pub probability_below_case_a_mean: Option<f64>,
    /// Peak-to-peak of each sample's STE (µm).
    pub ste_peak_to_peak_um: Vec<Option<f64>>,
    /// Mean over the samples of |e_j| (µm), j = 1..=harmonics.
    pub error_harmonic_mean_um: Vec<f64>,
    /// Speed-averaged RMS of each sample (`None` if the sample or one of its speeds failed).
    pub rms_mean: Vec<Option<f64>>,
    /// Per measure of [`MonteCarlo::measures`], its value on each sample's perturbed profiles.
    pub sample_measures: BTreeMap<String, Vec<Option<f64>>>,
    /// Share of the samples' nodes outside the band (the rule predicts `predicted_outside`).
    pub predicted_outside: f64,
    pub band: [Vec<BandZone>; 2],
    pub examples: Vec<DrawnProfile>,
    pub failures: Vec<SampleFailure>,
}

/// Profiles drawn for the figure.
const EXAMPLES: usize = 5;

/// What one sample found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// DTE RMS per speed (`None` where the speed failed).
    pub rms: Vec<Option<f64>>,
    /// Peak-to-peak of the perturbed STE (µm).
    pub ste_pp_um: f64,
    /// |e_j| (µm), j = 1..=harmonics.
    pub error_um: Vec<f64>,
    /// The values of [`MonteCarlo::measures`] on the sample's perturbed profiles.
    pub measures: Vec<Option<f64>>,
}

/// A sample's result, or why it could not be evaluated.
pub type SampleOutcome = Result<Sample, String>;

impl MonteCarlo<'_> {
    /// Runs `self.tolerance.samples` samples in parallel and summarizes them; `tick` is called
    /// after each. `reference_rms` is case A's RMS at the same speeds, when known.
    pub fn run(
        &self,
        load: &str,
        reference_rms: Option<&[Option<f64>]>,
        tick: &(dyn Fn() + Sync),
    ) -> MonteCarloResult {
        let all: Vec<usize> = (0..self.tolerance.samples).collect();
        self.summarize(load, self.outcomes(&all, tick), reference_rms)
    }

    /// The outcomes of the samples numbered `samples`, in that order, computed in parallel;
    /// `tick` is called after each. A sample draws from its own stream, so its outcome does not
    /// depend on which others are computed with it.
    pub fn outcomes(&self, samples: &[usize], tick: &(dyn Fn() + Sync)) -> Vec<SampleOutcome> {
        let chart = KChart::new(self.pair, &self.relief, &self.tolerance);
        samples
            .par_iter()
            .map(|&s| {
                let r = self.sample(&chart, s);
                tick();
                r
            })
            .collect()
    }

    /// The statistics of all `self.tolerance.samples` outcomes, sample 0 first.
    pub fn summarize(
        &self,
        load: &str,
        outcomes: Vec<SampleOutcome>,
        reference_rms: Option<&[Option<f64>]>,
    ) -> MonteCarloResult {
        let chart = KChart::new(self.pair, &self.relief, &self.tolerance);
        let n = self.tolerance.samples;
        assert_eq!(outcomes.len(), n, "one outcome per sample");
        let mut failures = Vec::new();
        let mut ok = Vec::new();
        let mut ste_pp = Vec::with_capacity(n);
        let mut rms_mean = Vec::with_capacity(n);
        let names = self.measures.as_ref().map_or(&[][..], |m| &m.names[..]);
        let mut sample_measures: BTreeMap<String, Vec<Option<f64>>> = names
            .iter()
            .map(|name| (name.clone(), Vec::with_capacity(n)))
            .collect();
        for (sample, o) in outcomes.into_iter().enumerate() {
            match o {
                Ok(s) => {
                    ste_pp.push(Some(s.ste_pp_um));
                    let speeds: Option<Vec<f64>> = s.rms.iter().copied().collect();
                    rms_mean.push(speeds.map(|v| v.iter().sum::<f64>() / v.len() as f64));
                    for (name, v) in names.iter().zip(&s.measures) {
                        sample_measures.get_mut(name).expect("named").push(*v);
                    }
                    ok.push(s);
                }
                Err(message) => {
                    ste_pp.push(None);
                    rms_mean.push(None);
                    for v in sample_measures.values_mut() {
                        v.push(None);
                    }
                    failures.push(SampleFailure { sample, message });
                }
            }
        }
        let speeds = self.sweep.speeds;
        let column = |i: usize| -> Vec<f64> { ok.iter().filter_map(|s| s.rms[i]).collect() };
        let quantile_at =
            |q: f64| -> Vec<Option<f64>> { (0..speeds).map(|i| quantile(column(i), q)).collect() };
        let (below_all, below_mean) = match reference_rms {
            Some(reference) if !ok.is_empty() => {
                let below = |s: &Sample, i: usize| match (s.rms[i], reference[i]) {
                    (Some(a), Some(b)) => a < b,
                    _ => false,
                };
                let all = ok
                    .iter()
                    .filter(|s| (0..speeds).all(|i| below(s, i)))
                    .count() as f64
                    / ok.len() as f64;
                let mean = (0..speeds)
                    .map(|i| ok.iter().filter(|s| below(s, i)).count() as f64 / ok.len() as f64)
                    .sum::<f64>()
                    / speeds as f64;
                (Some(all), Some(mean))
            }
            _ => (None, None),
        };
        let harmonics = self.tolerance.harmonics;
        let error_harmonic_mean_um = (0..harmonics)
            .map(|j| ok.iter().map(|s| s.error_um[j]).sum::<f64>() / ok.len().max(1) as f64)
            .collect();
        let band = [0, 1].map(|g| {
            chart.gears[g]
                .zones
                .iter()
                .map(|z| BandZone {
                    roll_lo_deg: z.roll_lo.to_degrees(),
                    roll_hi_deg: z.roll_hi.to_degrees(),
                    half_width_um: z.half_width * 1e6,
                    relief: z.relief,
                })
                .collect()
        });
        let examples = (0..EXAMPLES.min(n))
            .map(|s| {
                let d = chart.draw(&mut self.rng(s));
                let curve = |g: usize| {
                    let z = &chart.gears[g].zones;
                    let (lo, hi) = (z[0].roll_lo, z[z.len() - 1].roll_hi);
                    (0..=100)
                        .map(|k| {
                            let x = lo + (hi - lo) * k as f64 / 100.0;
                            (x.to_degrees(), d[g].at(x) * 1e6)
                        })
                        .collect()
                };
                DrawnProfile {
                    pinion: curve(0),
                    gear: curve(1),
                }
            })
            .collect();
        let rpm = (0..speeds)
            .map(|i| {
                if speeds == 1 {
                    self.sweep.rpm_min
                } else {
                    self.sweep.rpm_min
                        + (self.sweep.rpm_max - self.sweep.rpm_min) * i as f64 / (speeds - 1) as f64
                }
            })
            .collect();
        MonteCarloResult {
            samples: n,
            seed: self.seed,
            load: load.to_string(),
            harmonics,
            own_stiffness: self.tolerance.own_stiffness,
            rpm,
            rms_median: quantile_at(0.5),
            rms_p05: quantile_at(0.05),
            rms_p95: quantile_at(0.95),
            probability_below_case_a: below_all,
            probability_below_case_a_mean: below_mean,
            ste_peak_to_peak_um: ste_pp,
            error_harmonic_mean_um,
            rms_mean,
            sample_measures,
            predicted_outside: chart.predicted_share_outside(),
            band,
            examples,
            failures,
        }
    }

    fn rng(&self, sample: usize) -> rand_chacha::ChaCha8Rng {
        stream(
            self.seed,
            Stage::MonteCarlo,
            &[self.case_word, sample as u64],
        )
    }

    fn sample(&self, chart: &KChart, s: usize) -> Result<Sample, String> {
        let draw = StandardDraw::sample(chart.profile_points, &mut self.rng(s));
        let profiles = perturbed_profiles(chart, &self.relief, &draw);
        let tilt = chart.tilt(&draw);
        let perturbed =
            (self.ste)(&profiles, &tilt).map_err(|e| format!("contact analysis: {e}"))?;
        let (params, error_um) = perturbed_mesh(
            self.pair,
            self.nominal,
            &perturbed,
            &self.tolerance,
            (self.damping_ratio, self.smoothing),
        );
        let mesh = GearMesh::new(&params).map_err(|e| e.to_string())?;
        let sw = sweep(&mesh, &self.sweep).map_err(|e| e.to_string())?;
        Ok(Sample {
            rms: sw.response.rms,
            ste_pp_um: perturbed.peak_to_peak_um,
            error_um,
            measures: self
                .measures
                .as_ref()
                .map_or(Vec::new(), |m| (m.f)(&profiles, &tilt)),
        })
    }
}

/// The dynamic model of a perturbed pair (steps 3 of the module doc): the mesh stiffness of
/// `nominal` (or of `perturbed` with `tolerance.own_stiffness`) and the displacement excitation
/// e(t) = STE_perturbed(t) − STE_nominal(t) reduced to its first `tolerance.harmonics`
/// harmonics; with (ζ, λ) = `(damping_ratio, smoothing)`. Also returns |e_j| in µm.
pub fn perturbed_mesh(
    pair: &Pair,
    nominal: &SteResult,
    perturbed: &SteResult,
    tolerance: &ToleranceSettings,
    (damping_ratio, smoothing): (f64, f64),
) -> (MeshParameters, Vec<f64>) {
    let error: Vec<f64> = perturbed
        .ste_um
        .iter()
        .zip(&nominal.ste_um)
        .map(|(p, n)| (p - n) * 1e-6)
        .collect();
    let (_, e) = harmonics_of(&error, tolerance.harmonics);
    let stiffness = if tolerance.own_stiffness {
        perturbed
    } else {
        nominal
    };
    let mut params = MeshParameters::from_ste(pair, stiffness, damping_ratio, smoothing);
    let error_um = e.iter().map(|h| h.amplitude * 1e6).collect();
    params.error_harmonics = e;
    (params, error_um)
}
