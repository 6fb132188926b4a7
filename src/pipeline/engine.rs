//! The physics chain of one design: relief → loaded contact (STE, k(t)) → dynamic model →
//! sweep, and the study's objectives on top of it. Built once per run from the FE compliance;
//! the optimizer calls [`Engine::objective`] thousands of times.

use std::sync::Arc;

use crate::contact::{
    ContactOptions, FeLocalContact, FlankProfile, SteEvaluator, SteObjectives, SteResult,
};
use crate::dynamics::continuation::{Frf, FrfSettings, gear_frf, worst_stable_mean};
use crate::dynamics::{
    GearMesh, Harmonic, Initial, MeshParameters, PERTURBED_START, Sweep, SweepSettings, sweep,
};
use crate::fe::GearCompliance;
use crate::gear::Relief;
use crate::study::{Objective, ObjectiveKind, Study};

/// The contact evaluator and the dynamic constants of a study.
pub struct Engine<'a> {
    pub study: &'a Study,
    pub evaluator: SteEvaluator<FeLocalContact<'a>>,
}

/// The flank profiles of a design without manufacturing errors.
pub fn profiles(relief: &[Relief; 2]) -> [FlankProfile; 2] {
    [
        FlankProfile::relieved(relief[0]),
        FlankProfile::relieved(relief[1]),
    ]
}

impl<'a> Engine<'a> {
    /// The engine over `compliance` (pinion, gear) with the study's positions per mesh cycle.
    pub fn new(study: &'a Study, compliance: &'a [Arc<GearCompliance>; 2]) -> Result<Self, String> {
        let tables = [&*compliance[0], &*compliance[1]];
        let options = ContactOptions {
            positions: study.ste.positions,
            ..ContactOptions::default()
        };
        let evaluator =
            SteEvaluator::new(&study.pair, tables, FeLocalContact::new(tables), &options)
                .map_err(|e| e.to_string())?;
        Ok(Self { study, evaluator })
    }

    /// STE of `relief` at `torque` (N m).
    pub fn ste(&self, relief: &[Relief; 2], torque: f64) -> Result<SteResult, String> {
        let [p, g] = profiles(relief);
        self.evaluator
            .evaluate([&p, &g], torque)
            .map_err(|e| e.to_string())
    }

    /// The dynamic model at the torque and with the mesh stiffness of `ste` (eq. 8), optionally
    /// excited by displacement harmonics (m).
    pub fn mesh(&self, ste: &SteResult, errors: Vec<Harmonic>) -> Result<GearMesh, String> {
        let mut params = MeshParameters::from_ste(
            &self.study.pair,
            ste,
            self.study.dynamics.damping_ratio,
            self.study.dynamics.lambda,
        );
        params.error_harmonics = errors;
        GearMesh::new(&params).map_err(|e| e.to_string())
    }

    /// The sweep of the design and torque of `ste` with `settings`.
    pub fn sweep(&self, ste: &SteResult, settings: &SweepSettings) -> Result<Sweep, String> {
        let mesh = self.mesh(ste, Vec::new())?;
        sweep(&mesh, settings).map_err(|e| e.to_string())
    }

    /// The frequency response of the design and torque of `ste` with `settings`, seeded by the
    /// perturbed-start and the up/down continuation sweeps of `base`'s speeds and tolerances:
    /// those of `given` whose settings match are reused, the others are run here. With the
    /// orbits at the speeds `at_rpm`.
    pub fn frf(
        &self,
        ste: &SteResult,
        settings: &FrfSettings,
        base: &SweepSettings,
        given: &[&Sweep],
        at_rpm: &[f64],
    ) -> Result<Frf, String> {
        let perturbed = match base.initial {
            Initial::Perturbed { .. } => *base,
            Initial::Continuation => SweepSettings {
                initial: PERTURBED_START,
                ..*base
            },
        };
        let continuation = SweepSettings {
            initial: Initial::Continuation,
            ..*base
        };
        let mut owned = Vec::new();
        for s in [perturbed, continuation] {
            if !given.iter().any(|g| g.settings == s) {
                owned.push(self.sweep(ste, &s)?);
            }
        }
        let mut seeds: Vec<&Sweep> = given
            .iter()
            .copied()
            .filter(|g| g.settings == perturbed || g.settings == continuation)
            .collect();
        seeds.extend(owned.iter());
        seeds.sort_by_key(|s| matches!(s.settings.initial, Initial::Continuation));
        let mesh = self.mesh(ste, Vec::new())?;
        gear_frf(&mesh, settings, &seeds, at_rpm).map_err(|e| e.to_string())
    }

    /// The value of `objective` for `relief`: STE measures in µm, DTE RMS in units of b (x̄),
    /// each the mean over the objective's loads.
    pub fn objective(&self, objective: &Objective, relief: &[Relief; 2]) -> Result<f64, String> {
        let torques: Vec<f64> = objective
            .loads
            .iter()
            .map(|&i| self.study.loads[i].torque)
            .collect();
        let n = torques.len() as f64;
        match objective.kind {
            ObjectiveKind::StePeakToPeak | ObjectiveKind::SteHarmonicMean => {
                let [p, g] = profiles(relief);
                let mut ws = self.evaluator.workspace();
                let mut out = vec![SteObjectives::default(); torques.len()];
                self.evaluator
                    .objectives_into([&p, &g], &torques, objective.harmonics, &mut ws, &mut out)
                    .map_err(|e| e.to_string())?;
                let pick = |o: &SteObjectives| match objective.kind {
                    ObjectiveKind::StePeakToPeak => o.peak_to_peak,
                    _ => o.mean_harmonic_amplitude,
                };
                Ok(out.iter().map(pick).sum::<f64>() / n * 1e6)
            }
            ObjectiveKind::DteRmsMean => {
                let mut total = 0.0;
                for &torque in &torques {
                    let ste = self.ste(relief, torque)?;
                    let sw = self.sweep(&ste, &objective.sweep)?;
                    total += sw.mean_rms().map_err(|e| e.to_string())?;
                }
                Ok(total / n)
            }
            ObjectiveKind::DteRmsWorstStable => {
                let mut total = 0.0;
                for &torque in &torques {
                    let ste = self.ste(relief, torque)?;
                    let sw = self.sweep(&ste, &objective.sweep)?;
                    sw.mean_rms().map_err(|e| e.to_string())?;
                    let mesh = self.mesh(&ste, Vec::new())?;
                    let frf =
                        gear_frf(&mesh, &objective.frf, &[&sw], &[]).map_err(|e| e.to_string())?;
                    total += worst_stable_mean(&frf, &[&sw]);
                }
                Ok(total / n)
            }
        }
    }
}
