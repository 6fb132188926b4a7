//! The shape of `results.json`: everything a run computes, in the paper's units, and nothing
//! that varies between identical runs (wall times live in the manifest).
//!
//! A case's results also deserialize: a shard of a cluster run stores them in its partial
//! archive and the merge reads them back (`crate::archive`), so every type in [`CaseResult`]
//! derives `Deserialize` too.

mod diff_layout;

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::contact::{FaceResult, SteResult, ToothStress};
use crate::dynamics::Sweep;
use crate::dynamics::continuation::Frf;
use crate::fe::ComplianceModel;
use crate::gear::{
    EndRelief, IsoDynamicFactor, LeadModification, PairSummary, Relief, ReliefShape,
};
use crate::optimize::Generation;
use crate::optimize::benchmark::Comparison;
use crate::tolerance::MonteCarloResult;

pub use diff_layout::diff_layout;

/// One gear's relief in the units of the paper's Table 4 (deg and mm).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ReliefTable4 {
    pub tip_start_roll_deg: f64,
    pub tip_magnitude_mm: f64,
    pub root_start_roll_deg: f64,
    pub root_end_roll_deg: f64,
    pub root_magnitude_mm: f64,
    pub tip_shape: ReliefShape,
    pub root_shape: ReliefShape,
    /// The same relief in SI as it was run. The values above are rounded through degrees and
    /// millimetres (a roll angle moves by one rounding); these rebuild the run's relief bit for
    /// bit, so a report rendered again from the archive is the run's own. Archives written
    /// before it have none and fall back to the rounded values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub si: Option<ReliefSi>,
}

/// A relief's values in SI (rad, m), as run; the tip relief ends at the tip circle.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct ReliefSi {
    pub tip_start_roll_rad: f64,
    pub tip_magnitude_m: f64,
    pub root_start_roll_rad: f64,
    pub root_end_roll_rad: f64,
    pub root_magnitude_m: f64,
}

impl From<&Relief> for ReliefTable4 {
    fn from(r: &Relief) -> Self {
        Self {
            tip_start_roll_deg: r.tip_start_roll.to_degrees(),
            tip_magnitude_mm: r.tip_magnitude * 1e3,
            root_start_roll_deg: r.root_start_roll.to_degrees(),
            root_end_roll_deg: r.root_end_roll.to_degrees(),
            root_magnitude_mm: r.root_magnitude * 1e3,
            tip_shape: r.tip_shape,
            root_shape: r.root_shape,
            si: Some(ReliefSi {
                tip_start_roll_rad: r.tip_start_roll,
                tip_magnitude_m: r.tip_magnitude,
                root_start_roll_rad: r.root_start_roll,
                root_end_roll_rad: r.root_end_roll,
                root_magnitude_m: r.root_magnitude,
            }),
        }
    }
}

impl ReliefTable4 {
    /// Gear `i`'s relief on `pair`, the tip relief ending at the tip circle: the SI values as
    /// run where the archive has them, else these values from degrees and millimetres (a roll
    /// angle then differs from the run's by at most one rounding, a relative 1e-16).
    pub fn relief(&self, pair: &crate::gear::Pair, i: usize) -> Relief {
        let si = self.si.unwrap_or(ReliefSi {
            tip_start_roll_rad: self.tip_start_roll_deg.to_radians(),
            tip_magnitude_m: self.tip_magnitude_mm * 1e-3,
            root_start_roll_rad: self.root_start_roll_deg.to_radians(),
            root_end_roll_rad: self.root_end_roll_deg.to_radians(),
            root_magnitude_m: self.root_magnitude_mm * 1e-3,
        });
        Relief {
            tip_start_roll: si.tip_start_roll_rad,
            tip_end_roll: pair.tip_roll(i),
            tip_magnitude: si.tip_magnitude_m,
            root_start_roll: si.root_start_roll_rad,
            root_end_roll: si.root_end_roll_rad,
            root_magnitude: si.root_magnitude_m,
            tip_shape: self.tip_shape,
            root_shape: self.root_shape,
        }
    }
}

/// Both gears' relief.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Modifications {
    pub pinion: ReliefTable4,
    pub gear: ReliefTable4,
}

impl Modifications {
    /// Pinion's and gear's relief on `pair` ([`ReliefTable4::relief`]).
    pub fn reliefs(&self, pair: &crate::gear::Pair) -> [Relief; 2] {
        [self.pinion.relief(pair, 0), self.gear.relief(pair, 1)]
    }
}

impl From<&[Relief; 2]> for Modifications {
    fn from(r: &[Relief; 2]) -> Self {
        Self {
            pinion: (&r[0]).into(),
            gear: (&r[1]).into(),
        }
    }
}

/// Relief at one end of the face, in µm and mm.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct EndReliefTable {
    pub length_mm: f64,
    pub magnitude_um: f64,
    pub shape: ReliefShape,
}

/// One gear's lead modification and helix slope deviation, in the study's units.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct GearLeadTable {
    pub crowning_um: f64,
    /// At the first (y = 0) and the second (y = b) end of the face.
    pub end_relief: [EndReliefTable; 2],
    pub f_hb_um: f64,
}

/// Both gears' lead modifications.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct LeadTable {
    pub pinion: GearLeadTable,
    pub gear: GearLeadTable,
}

impl From<&LeadModification> for GearLeadTable {
    fn from(l: &LeadModification) -> Self {
        let end = |e: &EndRelief| EndReliefTable {
            length_mm: e.length * 1e3,
            magnitude_um: e.magnitude * 1e6,
            shape: e.shape,
        };
        Self {
            crowning_um: l.crowning * 1e6,
            end_relief: [end(&l.ends[0]), end(&l.ends[1])],
            f_hb_um: l.slope_deviation * 1e6,
        }
    }
}

impl GearLeadTable {
    /// The lead modification these values stand for, in SI.
    pub fn lead(&self) -> LeadModification {
        let end = |e: &EndReliefTable| EndRelief {
            length: e.length_mm * 1e-3,
            magnitude: e.magnitude_um * 1e-6,
            shape: e.shape,
        };
        LeadModification {
            crowning: self.crowning_um * 1e-6,
            ends: [end(&self.end_relief[0]), end(&self.end_relief[1])],
            slope_deviation: self.f_hb_um * 1e-6,
        }
    }
}

impl LeadTable {
    /// The table of `leads` (pinion, gear); `None` where neither gear has a lead modification
    /// or slope deviation, so that results.json of a plane design holds no lead.
    pub fn of(leads: &[LeadModification; 2]) -> Option<Self> {
        (!leads.iter().all(LeadModification::is_none)).then(|| Self {
            pinion: (&leads[0]).into(),
            gear: (&leads[1]).into(),
        })
    }

    /// The leads (pinion, gear) of an optional table: none without one.
    pub fn leads(table: Option<&Self>) -> [LeadModification; 2] {
        table.map_or_else(Default::default, |t| [t.pinion.lead(), t.gear.lead()])
    }
}

/// The STE of a case and load on the study's second compliance model.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ReferenceSte {
    pub compliance: ComplianceModel,
    #[serde(flatten)]
    pub ste: SteResult,
}

/// Results at one load of one case.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct LoadResult {
    pub name: String,
    pub torque_nm: f64,
    /// Loaded contact analysis over one mesh cycle: the slice model's where the design or the
    /// load has lead or misalignment, else the plane model's.
    pub ste: SteResult,
    /// The slice model's load across the face at this load's own misalignment, where the design
    /// or the load departs from a straight, aligned face (its `ste` is the one above).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub face: Option<FaceResult>,
    /// The slice model at each of the case's misalignments (`cases.*.misalignments_um`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub misaligned: Vec<FaceResult>,
    /// Root and contact stress along the path from that analysis (with the FE compliance
    /// model, which has the root-stress tables).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stress: Option<ToothStress>,
    /// The same analysis on the study's reference compliance model, when it names one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference_ste: Option<ReferenceSte>,
    /// Speed sweep of the DTE (when the case asks for one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sweep: Option<Sweep>,
    /// The same sweep by continuation, up and down (when the case asks for it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub continuation: Option<Sweep>,
    /// The frequency response: branches of periodic orbits, stability, bifurcations (when the
    /// case asks for it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frf: Option<Frf>,
    /// The dynamic factor over the sweep's speeds (when the case has a sweep).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dynamic_factor: Option<DynamicFactors>,
}

/// The dynamic factor K_v = max F_dyn / F_static per speed of a load's sweep
/// ([`crate::dynamics::mesh_force`]), beside ISO 6336-1 method B's.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DynamicFactors {
    pub rpm: Vec<f64>,
    /// The largest K_v among the sweeps' responses (perturbed start, and up and down when the
    /// case continues), `None` where every one failed.
    pub sweeps: Vec<Option<f64>>,
    /// The largest K_v among the stable orbits of the frequency response and the sweeps'
    /// attractors (when the case has a frequency response).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub worst_stable: Option<Vec<Option<f64>>>,
    /// ISO 6336-1:2019 method B at the same speeds, torque and relief.
    pub iso_6336: IsoDynamicFactor,
}

/// One optimizer's run on a case.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Optimization {
    /// The study's name of the optimizer settings.
    pub optimizer: String,
    /// `ga` or `cmaes`.
    pub method: String,
    pub objective: String,
    /// Distinct objective evaluations (the cost).
    pub evaluations: usize,
    /// Points requested, repeats (served from memory) included.
    pub requests: usize,
    pub best_objective: f64,
    /// The best design, in the units of the paper's Table 4.
    pub best_parameters: Modifications,
    /// The best design's lead modifications, where it has any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub best_lead: Option<LeadTable>,
    pub history: Vec<Generation>,
    /// Evaluations that failed (they count as worst).
    pub failures: usize,
    /// The optimization's constraints at the optimum, one per load (and gear for the root
    /// stress); empty without constraints.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub constraints: Vec<ConstraintValue>,
    /// When no design of the first generation satisfied the constraints: the least-violating
    /// one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_generation_infeasible: Option<InfeasibleDesign>,
}

/// One bound of a constraint at the optimum.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ConstraintValue {
    /// The measure's key (`root_stress_max`).
    pub measure: String,
    /// The load's name.
    pub load: String,
    /// `pinion` or `gear` for the root stress.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gear: Option<String>,
    /// The bound, in the measure's unit (MPa, µm, or none).
    pub limit: f64,
    /// The case whose value at this load and gear is the bound, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limit_from: Option<String>,
    /// The optimum's value.
    pub value: f64,
    /// `value ≤ limit`.
    pub satisfied: bool,
    /// Within 1 % of the limit or beyond it: the optimum leans on this bound.
    pub active: bool,
}

/// The least-violating design of a first generation none of whose designs was feasible.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct InfeasibleDesign {
    pub design: Modifications,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lead: Option<LeadTable>,
    pub objective: f64,
    /// Its total violation Σ max(0, value/limit − 1).
    pub violation: f64,
}

/// Results of one case.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CaseResult {
    pub title: String,
    pub modifications: Modifications,
    /// The lead modifications of both gears, where either has any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lead: Option<LeadTable>,
    /// Every objective of the study evaluated on this case's modifications (STE measures in
    /// µm, DTE RMS in units of b).
    pub objectives: BTreeMap<String, f64>,
    /// The optimization that produced the modifications.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub optimization: Option<Optimization>,
    /// Other optimizers run on the same objective, budget and seed, for comparison.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub comparison: Vec<Optimization>,
    pub loads: Vec<LoadResult>,
    /// Monte-Carlo of manufacturing errors at the case's first load.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub monte_carlo: Option<MonteCarloResult>,
}

/// The whole of `results.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Results {
    /// [`crate::report::RESULTS_SCHEMA`]: readers refuse other layouts.
    pub schema: u32,
    pub study: String,
    pub title: String,
    pub seed: u64,
    pub geometry: PairSummary,
    pub cases: BTreeMap<String, CaseResult>,
    /// The optimizer benchmark per case, when the study asks for one.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub benchmark: BTreeMap<String, CaseBenchmark>,
}

/// The benchmark of one case's objective (results.json's `benchmark.<case>`).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CaseBenchmark {
    pub case: String,
    pub objective: String,
    #[serde(flatten)]
    pub comparison: Comparison,
}

/// One finished case.
#[derive(Debug, Serialize, Deserialize)]
pub struct CaseRun {
    pub name: String,
    pub relief: [Relief; 2],
    /// Lead modifications (pinion, gear).
    #[serde(default)]
    pub leads: [LeadModification; 2],
    pub result: CaseResult,
}

/// Everything a run computed; [`RunData::results_with`] is what goes into `results.json`.
pub struct RunData {
    pub study: String,
    pub title: String,
    pub seed: u64,
    pub cases: Vec<CaseRun>,
    /// The optimizer benchmark, when the study asks for one.
    pub benchmark: Vec<CaseBenchmark>,
}

impl RunData {
    /// The `results.json` view.
    pub fn results_with(&self, geometry: PairSummary) -> Results {
        Results {
            schema: crate::report::RESULTS_SCHEMA,
            study: self.study.clone(),
            title: self.title.clone(),
            seed: self.seed,
            geometry,
            cases: self
                .cases
                .iter()
                .map(|c| (c.name.clone(), c.result.clone()))
                .collect(),
            benchmark: self
                .benchmark
                .iter()
                .map(|b| (b.case.clone(), b.clone()))
                .collect(),
        }
    }

    /// The finished case named `name`.
    pub fn case(&self, name: &str) -> Option<&CaseRun> {
        self.cases.iter().find(|c| c.name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gear::test_data::paper_pair;

    /// A relief whose roll angles do not survive a trip through degrees.
    fn awkward_relief(pair: &crate::gear::Pair, i: usize) -> Relief {
        let through_degrees = |x: f64| x.to_degrees().to_radians();
        let roll = (1..200)
            .map(|k| 0.3 + k as f64 * 1e-3)
            .find(|&x| through_degrees(x) != x)
            .expect("a roll angle that moves through degrees");
        Relief {
            tip_start_roll: roll,
            tip_end_roll: pair.tip_roll(i),
            tip_magnitude: 13.7e-6,
            root_start_roll: 0.1 * roll,
            root_end_roll: 0.05 * roll,
            root_magnitude: 7.3e-6,
            tip_shape: ReliefShape::Linear,
            root_shape: ReliefShape::Linear,
        }
    }

    #[test]
    fn a_stored_relief_comes_back_bit_for_bit_and_an_old_one_through_degrees() {
        let pair = paper_pair();
        for i in 0..2 {
            let run = awkward_relief(&pair, i);
            let stored: ReliefTable4 =
                serde_json::from_str(&serde_json::to_string(&ReliefTable4::from(&run)).unwrap())
                    .unwrap();
            assert_eq!(stored.relief(&pair, i), run);
            // An archive from before the SI record: the rounded values, within one rounding.
            let old = ReliefTable4 { si: None, ..stored };
            let back = old.relief(&pair, i);
            assert_ne!(back, run);
            assert!((back.tip_start_roll - run.tip_start_roll).abs() <= 1e-15 * run.tip_start_roll);
            assert!((back.tip_magnitude - run.tip_magnitude).abs() <= 1e-15 * run.tip_magnitude);
        }
    }
}
