//! The physics chain of one design: relief → loaded contact (STE, k(t)) → dynamic model →
//! sweep, and the study's objectives on top of it, nominal or robust (their quantile over
//! tolerance samples). Built once per run from the FE compliance;
//! the optimizer calls [`Engine::objective`] thousands of times.

use std::sync::Arc;

use crate::contact::{
    ContactOptions, FaceAlignment, FaceEvaluator, FaceResult, FeLocalContact, FlankProfile,
    SteEvaluator, SteObjectives, SteResult, ToothStress, tooth_stress,
};
use crate::dynamics::continuation::{Frf, FrfSettings, gear_frf, worst_stable_mean};
use crate::dynamics::{
    GearMesh, Harmonic, Initial, MeshParameters, PERTURBED_START, Sweep, SweepSettings, sweep,
};
use crate::fe::{GearCompliance, RootStressTable};
use crate::gear::{LeadModification, Relief};
use crate::study::{Load, Objective, ObjectiveKind, Quantile, Study};
use crate::tolerance::{DrawnTilt, KChart, perturbed_mesh, robust};

use super::design::Design;

/// The contact evaluator and the dynamic constants of a study.
pub struct Engine<'a> {
    pub study: &'a Study,
    pub evaluator: SteEvaluator<FeLocalContact<'a>>,
    /// The slice model around `evaluator`, for designs and loads with lead or misalignment.
    pub face: FaceEvaluator<FeLocalContact<'a>>,
    /// The FE root-stress tables (pinion, gear), when the compliance model has them.
    root_stress: Option<[Arc<RootStressTable>; 2]>,
}

/// The flank profiles of a design without manufacturing errors.
pub fn profiles(relief: &[Relief; 2]) -> [FlankProfile; 2] {
    [
        FlankProfile::relieved(relief[0]),
        FlankProfile::relieved(relief[1]),
    ]
}

/// The contact analysis settings of a study: its positions per mesh cycle, the rest default.
pub fn contact_options(study: &Study) -> ContactOptions {
    ContactOptions {
        positions: study.ste.positions,
        ..ContactOptions::default()
    }
}

impl<'a> Engine<'a> {
    /// The engine over `compliance` (pinion, gear) with the study's positions per mesh cycle.
    pub fn new(study: &'a Study, compliance: &'a [Arc<GearCompliance>; 2]) -> Result<Self, String> {
        let tables = [&*compliance[0], &*compliance[1]];
        let evaluator = SteEvaluator::new(
            &study.pair,
            tables,
            FeLocalContact::new(tables),
            &contact_options(study),
        )
        .map_err(|e| e.to_string())?;
        let face =
            FaceEvaluator::new(evaluator.clone(), &study.ste.face).map_err(|e| e.to_string())?;
        Ok(Self {
            study,
            evaluator,
            face,
            root_stress: None,
        })
    }

    /// The engine with the root-stress tables (pinion, gear) of its compliance's FE solves, for
    /// [`Self::stress`]; a model without them (`None` for either gear) leaves it without.
    pub fn with_root_stress(mut self, tables: [Option<Arc<RootStressTable>>; 2]) -> Self {
        self.root_stress = match tables {
            [Some(p), Some(g)] => Some([p, g]),
            _ => None,
        };
        self
    }

    /// Root and contact stress along the path of `ste`, if the engine has root-stress tables.
    pub fn stress(&self, ste: &SteResult) -> Option<ToothStress> {
        self.root_stress
            .as_ref()
            .map(|[p, g]| tooth_stress(&self.study.pair, [p, g], ste))
    }

    /// STE of `relief` at `torque` (N m) on the plane model: no lead, no misalignment.
    pub fn ste(&self, relief: &[Relief; 2], torque: f64) -> Result<SteResult, String> {
        let [p, g] = profiles(relief);
        self.evaluator
            .evaluate([&p, &g], torque)
            .map_err(|e| e.to_string())
    }

    /// STE of the flanks `flanks` at `torque` (N m) with the leads `leads` at the mesh
    /// misalignment `misalignment` (m): the plane model's where nothing departs from a straight,
    /// aligned face (its numbers exactly), else the slice model's, with the load across the face.
    pub fn ste_aligned(
        &self,
        flanks: [&FlankProfile; 2],
        leads: &[LeadModification; 2],
        (torque, misalignment): (f64, f64),
    ) -> Result<(SteResult, Option<FaceResult>), String> {
        match aligned(leads, misalignment) {
            None => self
                .evaluator
                .evaluate(flanks, torque)
                .map(|ste| (ste, None)),
            Some(a) => self
                .face
                .evaluate(flanks, &a, torque)
                .map(|face| (face.ste.clone(), Some(face))),
        }
        .map_err(|e| e.to_string())
    }

    /// STE of `design` at `load` (its torque and misalignment): [`Self::ste_aligned`].
    pub fn design_ste(
        &self,
        design: &Design,
        load: &Load,
    ) -> Result<(SteResult, Option<FaceResult>), String> {
        let [p, g] = profiles(&design.relief);
        self.ste_aligned([&p, &g], &design.leads, (load.torque, load.misalignment))
    }

    /// The slice model's result for `design` at `load`, even where nothing departs from a
    /// straight, aligned face (a uniform line load, K_Hβ = 1).
    pub fn face_result(&self, design: &Design, load: &Load) -> Result<FaceResult, String> {
        let [p, g] = profiles(&design.relief);
        let alignment = FaceAlignment {
            leads: design.leads,
            misalignment: load.misalignment,
        };
        self.face
            .evaluate([&p, &g], &alignment, load.torque)
            .map_err(|e| e.to_string())
    }

    /// The design of `relief` with the gears' leads as the study draws them.
    pub fn design(&self, relief: &[Relief; 2]) -> Design {
        Design {
            relief: *relief,
            leads: self.study.leads,
        }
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
        let mut frf = gear_frf(&mesh, settings, &seeds, at_rpm).map_err(|e| e.to_string())?;
        crate::dynamics::mesh_force::add_dynamic_factors(&mesh, &mut frf);
        Ok(frf)
    }

    /// The value of `objective` for `relief` with the gears' leads ([`Self::objective_of`]).
    pub fn objective(&self, objective: &Objective, relief: &[Relief; 2]) -> Result<f64, String> {
        self.objective_of(objective, &self.design(relief))
    }

    /// The value of `objective` for `design`: STE measures in µm, DTE RMS in units of b (x̄),
    /// each the mean over the objective's loads and misalignments; for a robust objective, its
    /// quantile over the tolerance samples ([`crate::tolerance::robust`]).
    pub fn objective_of(&self, objective: &Objective, design: &Design) -> Result<f64, String> {
        match objective.quantile {
            None => self.nominal_objective(objective, design),
            Some(q) => self.robust_objective(objective, q, design),
        }
    }

    /// The objective's measure of the design without manufacturing errors.
    fn nominal_objective(&self, objective: &Objective, design: &Design) -> Result<f64, String> {
        let [p, g] = profiles(&design.relief);
        let ste = |point| {
            self.ste_aligned([&p, &g], &design.leads, point)
                .map(|(ste, _)| ste)
        };
        match objective.kind {
            ObjectiveKind::StePeakToPeak | ObjectiveKind::SteHarmonicMean => {
                self.static_value_with(objective, [&p, &g], &design.leads)
            }
            ObjectiveKind::DteRmsMean => self.mean_over_points(objective, |point| {
                let sw = self.sweep(&ste(point)?, &objective.sweep)?;
                sw.mean_rms().map_err(|e| e.to_string())
            }),
            ObjectiveKind::DteRmsWorstStable => self.mean_over_points(objective, |point| {
                let ste = ste(point)?;
                let sw = self.sweep(&ste, &objective.sweep)?;
                sw.mean_rms().map_err(|e| e.to_string())?;
                let mesh = self.mesh(&ste, Vec::new())?;
                let frf =
                    gear_frf(&mesh, &objective.frf, &[&sw], &[]).map_err(|e| e.to_string())?;
                Ok(worst_stable_mean(&frf, &[&sw]))
            }),
            ObjectiveKind::RootStressMax => self.mean_over_points(objective, |point| {
                let [p, g] = self.stress_of(&ste(point)?)?.root_stress_max_mpa;
                Ok(p.max(g))
            }),
            ObjectiveKind::ContactStressMax => self.mean_over_points(objective, |point| {
                Ok(self.stress_of(&ste(point)?)?.contact_stress_max_mpa)
            }),
            ObjectiveKind::DynamicFactorMean => self.mean_over_points(objective, |point| {
                let sw = self.sweep(&ste(point)?, &objective.sweep)?;
                mean_dynamic_factor(&sw)
            }),
        }
    }

    /// [`Self::stress`], or why there is none.
    fn stress_of(&self, ste: &SteResult) -> Result<ToothStress, String> {
        self.stress(ste)
            .ok_or_else(|| "the compliance model has no root-stress tables".to_string())
    }

    /// The measure `kind` of `design` at load `load` (an index into the study's loads) alone,
    /// with the study's settings (7 STE harmonics, `dynamics.sweep`, `dynamics.frf`): the root
    /// stress of each gear (pinion, gear), one value for every other measure. The constraints'
    /// measure ([`super::constraints`]).
    pub fn measure_at(
        &self,
        kind: ObjectiveKind,
        design: &Design,
        load: usize,
    ) -> Result<Vec<f64>, String> {
        if kind == ObjectiveKind::RootStressMax {
            let (ste, _) = self.design_ste(design, &self.study.loads[load])?;
            return Ok(self.stress_of(&ste)?.root_stress_max_mpa.to_vec());
        }
        let study = self.study;
        let objective = Objective {
            name: format!("{} at {}", kind.key(), study.loads[load].name),
            title: String::new(),
            kind,
            loads: vec![load],
            misalignments: None,
            harmonics: crate::study::DEFAULT_OBJECTIVE_HARMONICS.min((study.ste.positions - 1) / 2),
            sweep: study.dynamics.sweep,
            frf: study.dynamics.frf,
            quantile: None,
        };
        Ok(vec![self.nominal_objective(&objective, design)?])
    }

    /// The mean over the objective's loads and misalignments ([`Self::points`]) of
    /// `at_point((torque, misalignment))`. The points run in parallel (a dynamic measure costs
    /// a sweep or a frequency response each, and the last design of an optimizer's batch would
    /// otherwise run its loads one after the other on one core); the values are summed in
    /// order and the first failure in order is returned, so the result does not depend on the
    /// thread count.
    fn mean_over_points(
        &self,
        objective: &Objective,
        at_point: impl Fn((f64, f64)) -> Result<f64, String> + Sync,
    ) -> Result<f64, String> {
        use rayon::prelude::*;
        let points = self.points(objective);
        let count = points.len() as f64;
        let values: Vec<Result<f64, String>> = points.into_par_iter().map(&at_point).collect();
        let mut total = 0.0;
        for v in values {
            total += v?;
        }
        Ok(total / count)
    }

    /// (torque N m, misalignment m) of every point the objective averages over: each of its
    /// loads at each of its misalignments, or at the load's own; load-major.
    fn points(&self, objective: &Objective) -> Vec<(f64, f64)> {
        let loads = objective.loads.iter().map(|&i| &self.study.loads[i]);
        match &objective.misalignments {
            None => loads.map(|l| (l.torque, l.misalignment)).collect(),
            Some(m) => loads
                .flat_map(|l| m.iter().map(|&m| (l.torque, m)))
                .collect(),
        }
    }

    /// [`Self::points`] with the sample's `tilt` added to each misalignment.
    fn tilted_points(&self, objective: &Objective, tilt: &DrawnTilt) -> Vec<(f64, f64)> {
        let points = self.points(objective);
        if *tilt == DrawnTilt::default() {
            return points;
        }
        points
            .into_iter()
            .map(|(t, m)| (t, m + tilt.misalignment))
            .collect()
    }

    /// The measure of a static objective on the flank profiles `flanks` (which may carry
    /// profile deviations) with the gears' leads: [`Self::static_value_with`].
    pub fn static_value(
        &self,
        objective: &Objective,
        flanks: [&FlankProfile; 2],
    ) -> Result<f64, String> {
        self.static_value_with(objective, flanks, &self.study.leads)
    }

    /// The measure of a static objective (STE peak-to-peak or mean harmonic amplitude, µm, mean
    /// over its loads and misalignments) on the flank profiles `flanks` with the leads `leads`:
    /// on the plane model where no point has lead or misalignment, else on the slice model,
    /// the profile contacts found once per misalignment.
    pub fn static_value_with(
        &self,
        objective: &Objective,
        flanks: [&FlankProfile; 2],
        leads: &[LeadModification; 2],
    ) -> Result<f64, String> {
        self.static_value_tilted(objective, flanks, leads, &DrawnTilt::default())
    }

    /// [`Self::static_value_with`] for a tolerance sample tilted by `tilt` across the face: its
    /// slope deviations added to the leads', its misalignment to every point's.
    pub fn static_value_tilted(
        &self,
        objective: &Objective,
        flanks: [&FlankProfile; 2],
        leads: &[LeadModification; 2],
        tilt: &DrawnTilt,
    ) -> Result<f64, String> {
        let (leads, _) = tilt.apply(leads, 0.0);
        let leads = &leads;
        let pick: fn(&SteObjectives) -> f64 = match objective.kind {
            ObjectiveKind::StePeakToPeak => |o| o.peak_to_peak,
            ObjectiveKind::SteHarmonicMean => |o| o.mean_harmonic_amplitude,
            ObjectiveKind::DteRmsMean
            | ObjectiveKind::DteRmsWorstStable
            | ObjectiveKind::RootStressMax
            | ObjectiveKind::ContactStressMax
            | ObjectiveKind::DynamicFactorMean => {
                return Err(format!(
                    "objective {} is not an STE measure",
                    objective.name
                ));
            }
        };
        let points = self.tilted_points(objective, tilt);
        let mut out = vec![SteObjectives::default(); points.len()];
        if points.iter().all(|&(_, m)| aligned(leads, m).is_none()) {
            let torques: Vec<f64> = points.iter().map(|&(t, _)| t).collect();
            let mut ws = self.evaluator.workspace();
            self.evaluator
                .objectives_into(flanks, &torques, objective.harmonics, &mut ws, &mut out)
                .map_err(|e| e.to_string())?;
        } else {
            // Each misalignment's points in turn, the slices' separations set once for each.
            let mut ws = self.face.workspace();
            let mut filled = 0;
            for (m, torques) in by_misalignment(&points) {
                let alignment = FaceAlignment {
                    leads: *leads,
                    misalignment: m,
                };
                let part = &mut out[filled..filled + torques.len()];
                self.face
                    .objectives_into(
                        flanks,
                        (&[alignment], &torques),
                        objective.harmonics,
                        &mut ws,
                        part,
                    )
                    .map_err(|e| e.to_string())?;
                filled += torques.len();
            }
        }
        Ok(out.iter().map(pick).sum::<f64>() / points.len() as f64 * 1e6)
    }

    /// The objective's q-quantile over its tolerance samples. A static measure is taken on the
    /// perturbed pair itself; the dynamic one through the Monte-Carlo's model (nominal k(t), the
    /// perturbation's e(t) as excitation, [`crate::tolerance::perturbed_mesh`]).
    fn robust_objective(
        &self,
        objective: &Objective,
        quantile: Quantile,
        design: &Design,
    ) -> Result<f64, String> {
        let study = self.study;
        let tolerance = study
            .tolerance
            .ok_or_else(|| format!("objective {} needs the study's tolerances", objective.name))?;
        let relief = &design.relief;
        let chart = KChart::new(&study.pair, relief, &tolerance);
        let spec = (quantile.q, quantile.samples);
        match objective.kind {
            ObjectiveKind::StePeakToPeak | ObjectiveKind::SteHarmonicMean => {
                robust::quantile_over_samples(
                    &chart,
                    relief,
                    study.seed,
                    &objective.name,
                    spec,
                    &|[p, g], tilt| {
                        self.static_value_tilted(objective, [p, g], &design.leads, tilt)
                    },
                )
            }
            ObjectiveKind::DteRmsMean => {
                let points = self.points(objective);
                let [p0, g0] = profiles(relief);
                let nominal: Vec<SteResult> = points
                    .iter()
                    .map(|&point| {
                        self.ste_aligned([&p0, &g0], &design.leads, point)
                            .map(|(ste, _)| ste)
                    })
                    .collect::<Result<_, _>>()?;
                let sample =
                    |[p, g]: &[FlankProfile; 2], tilt: &DrawnTilt| -> Result<f64, String> {
                        let mut total = 0.0;
                        for (&(torque, m), nominal) in points.iter().zip(&nominal) {
                            let (leads, m) = tilt.apply(&design.leads, m);
                            let (perturbed, _) = self.ste_aligned([p, g], &leads, (torque, m))?;
                            let (params, _) = perturbed_mesh(
                                &study.pair,
                                nominal,
                                &perturbed,
                                &tolerance,
                                (study.dynamics.damping_ratio, study.dynamics.lambda),
                            );
                            let mesh = GearMesh::new(&params).map_err(|e| e.to_string())?;
                            let sw = sweep(&mesh, &objective.sweep).map_err(|e| e.to_string())?;
                            total += sw.mean_rms().map_err(|e| e.to_string())?;
                        }
                        Ok(total / points.len() as f64)
                    };
                robust::quantile_over_samples(
                    &chart,
                    relief,
                    study.seed,
                    &objective.name,
                    spec,
                    &sample,
                )
            }
            ObjectiveKind::DteRmsWorstStable
            | ObjectiveKind::RootStressMax
            | ObjectiveKind::ContactStressMax
            | ObjectiveKind::DynamicFactorMean => Err(format!(
                "objective {}: a quantile of {} is not offered",
                objective.name,
                objective.kind.key()
            )),
        }
    }
}

/// The dynamic factor K_v of `sweep` averaged over the speeds that have one (every speed
/// with a steady response), or why there is none.
fn mean_dynamic_factor(sweep: &Sweep) -> Result<f64, String> {
    let factors: Vec<f64> = crate::dynamics::mesh_force::sweep_dynamic_factors(&[sweep])
        .into_iter()
        .flatten()
        .collect();
    if factors.is_empty() {
        return Err("no speed of the sweep has a dynamic factor".to_string());
    }
    Ok(factors.iter().sum::<f64>() / factors.len() as f64)
}

/// What departs from a straight, aligned face for `leads` at `misalignment` (m); `None` where
/// nothing does, so that the plane model serves with its numbers exactly.
fn aligned(leads: &[LeadModification; 2], misalignment: f64) -> Option<FaceAlignment> {
    let alignment = FaceAlignment {
        leads: *leads,
        misalignment,
    };
    (alignment != FaceAlignment::default()).then_some(alignment)
}

/// `points` (torque, misalignment) grouped by misalignment, in the order each first appears,
/// the torques of each group in point order (a static objective sums its points' measures in
/// this order).
fn by_misalignment(points: &[(f64, f64)]) -> Vec<(f64, Vec<f64>)> {
    let mut groups: Vec<(f64, Vec<f64>)> = Vec::new();
    for &(t, m) in points {
        match groups.iter_mut().find(|(g, _)| g.to_bits() == m.to_bits()) {
            Some((_, torques)) => torques.push(t),
            None => groups.push((m, vec![t])),
        }
    }
    groups
}
