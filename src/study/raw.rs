//! The study file exactly as written: paper units in the key names (`_mm`, `_um`, `_deg`, `_nm`),
//! no derived values, unknown keys rejected.
//!
//! Nothing outside `study` sees these types: [`super::validate`] turns them into the SI, typed
//! [`super::Study`]. Every default lives in one `fn default_*` here and is named in the field's doc.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::gear::ReliefShape;

/// Top level of a study file.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawStudy {
    /// Short identifier; the default report folder is `reports/<name>/`.
    pub name: String,
    /// Human title used in reports.
    #[serde(default)]
    pub title: Option<String>,
    /// Master seed of every random stream (GA, CMA-ES, Monte-Carlo).
    pub seed: u64,
    /// The gear pair (the paper's Table 2).
    pub pair: RawPair,
    /// Named torques on the pinion.
    pub loads: Vec<RawLoad>,
    /// Parameter box of the profile modifications (Table 1), per gear.
    pub relief_box: RawReliefBoxes,
    /// Static transmission error settings.
    #[serde(default)]
    pub ste: RawSte,
    /// Dynamic model and speed sweep settings.
    pub dynamics: RawDynamics,
    /// Named objectives; cases refer to them by name.
    pub objectives: BTreeMap<String, RawObjective>,
    /// Named optimizer settings (`method: ga` or `method: cmaes` and the settings of
    /// [`crate::optimize::GaSettings`] or [`crate::optimize::CmaesSettings`], whose defaults
    /// apply); cases refer to them by name.
    #[serde(default)]
    pub optimizers: BTreeMap<String, crate::optimize::Method>,
    /// Manufacturing tolerances (section 4.4).
    #[serde(default)]
    pub tolerance: Option<RawTolerance>,
    /// A many-seed benchmark of optimizers on the objectives of some optimized cases.
    #[serde(default)]
    pub benchmark: Option<RawBenchmark>,
    /// Report settings.
    #[serde(default)]
    pub report: RawReport,
    /// Published values that the report shows beside ours.
    #[serde(default)]
    pub paper: Option<RawPaper>,
    /// The cases, run in the order given by their names.
    pub cases: BTreeMap<String, RawCase>,
}

/// The gear pair: two gears and how they are mounted.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPair {
    /// Operating center distance.
    pub center_distance_mm: f64,
    /// Normal backlash j_bn of the pair at the operating center distance, as a drawing gives it
    /// (= 2b on the line of action). The teeth are thinned equally to give it; exclusive with the
    /// gears' `thickness_allowance_um`. Default: none (the backlash of the center distance).
    #[serde(default)]
    pub normal_backlash_um: Option<f64>,
    /// Misalignment f_ma of the mesh in the plane of action over the face width (µm), positive
    /// when it opens the flanks toward the second end of the face; each load may give its own.
    /// Default 0. With it, or a gear's lead keys, the face is cut into slices (`ste.face_slices`).
    #[serde(default)]
    pub misalignment_um: Option<f64>,
    /// The driving gear (index 1 in the paper).
    pub pinion: RawGear,
    /// The driven gear (index 2).
    pub gear: RawGear,
}

/// One external involute spur gear cut by a rack with rounded tip.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawGear {
    pub teeth: u32,
    pub module_mm: f64,
    pub pressure_angle_deg: f64,
    /// Addendum modification x·m (positive away from the center).
    pub profile_shift_mm: f64,
    /// Tooth thickness allowance: how much thinner than nominal the tooth is cut, as an arc on
    /// the reference circle (the drawing's tooth thickness deviation, as a positive number).
    /// Default 0.
    #[serde(default)]
    pub thickness_allowance_um: Option<f64>,
    /// Face width; the gears load the smaller of the two.
    pub face_width_mm: f64,
    /// Tip radius of the rack cutter (hob).
    pub hob_tip_radius_mm: f64,
    pub outer_diameter_mm: f64,
    /// Root diameter; the cutter addendum follows from it.
    pub root_diameter_mm: f64,
    /// Bore diameter; the FE model is fixed there.
    pub bore_diameter_mm: f64,
    /// Mass (reported only; the dynamics uses the inertia). Default: the solid disc between the
    /// bore and the reference circle ([`crate::gear::solid_disc`]).
    #[serde(default)]
    pub mass_kg: Option<f64>,
    /// Polar moment of inertia about the gear axis. Default: the same solid disc.
    #[serde(default)]
    pub inertia_kg_m2: Option<f64>,
    /// Density for the solid-disc mass and inertia. Default: steel, 7850 kg/m³.
    #[serde(default)]
    pub density_kg_m3: Option<f64>,
    pub youngs_modulus_mpa: f64,
    pub poisson_ratio: f64,
    /// Lead crowning C_β (parabolic, C_β removed at both ends of the face, none mid-face).
    /// Default 0.
    #[serde(default)]
    pub lead_crowning_um: Option<f64>,
    /// End relief at the first (y = 0) and the second (y = b) end of the face. Default none.
    #[serde(default)]
    pub end_relief: Option<RawEndReliefs>,
    /// Helix slope deviation f_Hβ over the face width, positive when it removes material toward
    /// the second end (it adds to the mesh misalignment). Default 0.
    #[serde(default)]
    pub f_hb_um: Option<f64>,
}

/// End reliefs of one gear's face, by end.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawEndReliefs {
    /// At y = 0. Default none.
    #[serde(default)]
    pub first: Option<RawEndRelief>,
    /// At y = b. Default none.
    #[serde(default)]
    pub second: Option<RawEndRelief>,
}

/// Relief at one end of the face: `magnitude_um` removed at the end, falling to 0 over
/// `length_mm` into the face.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawEndRelief {
    pub length_mm: f64,
    pub magnitude_um: f64,
    /// `linear` (the default) or `parabolic`.
    #[serde(default)]
    pub shape: ReliefShape,
}

/// A named torque on the pinion.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLoad {
    pub name: String,
    pub torque_nm: f64,
    /// This load's misalignment f_ma (µm over the face; shaft deflection grows with torque).
    /// Default: `pair.misalignment_um`.
    #[serde(default)]
    pub misalignment_um: Option<f64>,
}

/// A bound of the relief box: a number (deg) or a landmark of the gear's profile.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum RawRollBound {
    Deg(f64),
    Landmark(RawLandmark),
}

/// Named points of the active profile, as roll angles.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum RawLandmark {
    /// Tip circle.
    Tip,
    /// Operating pitch circle.
    OperatingPitch,
    /// Start of active profile (initial point of contact).
    Sap,
    /// True involute form point (involute/fillet junction).
    Tif,
}

/// `{min, max}` of a roll-angle parameter.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRollRange {
    pub min: RawRollBound,
    pub max: RawRollBound,
}

/// `{min, max}` of a relief magnitude.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMagRange {
    pub min_um: f64,
    pub max_um: f64,
}

/// Relief boxes of both gears.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawReliefBoxes {
    pub pinion: RawReliefBox,
    pub gear: RawReliefBox,
}

/// The four free parameters of one gear (Table 1) and the fixed root-relief end.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawReliefBox {
    pub tip_start_roll_deg: RawRollRange,
    pub tip_magnitude: RawMagRange,
    pub root_start_roll_deg: RawRollRange,
    pub root_magnitude: RawMagRange,
    /// Roll angle where the root relief reaches its magnitude; default: the TIF.
    #[serde(default)]
    pub root_end_roll_deg: Option<RawRollBound>,
    /// Form of the tip ramp of every design in the box (`linear`, the default, or `parabolic`).
    #[serde(default)]
    pub tip_shape: ReliefShape,
    /// Form of the root ramp.
    #[serde(default)]
    pub root_shape: ReliefShape,
    /// The lead crowning's range, for the cases that optimize the lead (`optimize.lead`):
    /// it replaces the gear's `lead_crowning_um` there. Default none: the crowning stays.
    #[serde(default)]
    pub lead_crowning: Option<RawMagRange>,
}

/// Fixed tip and root relief of one gear.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawRelief {
    pub tip_start_roll_deg: f64,
    pub tip_magnitude_um: f64,
    pub root_start_roll_deg: f64,
    pub root_magnitude_um: f64,
    /// Form of the tip ramp; default: the relief box's.
    #[serde(default)]
    pub tip_shape: Option<ReliefShape>,
    /// Form of the root ramp; default: the relief box's.
    #[serde(default)]
    pub root_shape: Option<ReliefShape>,
}

/// Fixed modifications of both gears.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawPairRelief {
    pub pinion: RawRelief,
    pub gear: RawRelief,
}

/// What profile a case uses: `none`, `{fixed: {...}}` or `{from_case: NAME}`.
#[derive(Debug, Clone, PartialEq)]
pub enum RawModifications {
    /// Pure involute (case A).
    None,
    /// Given values, e.g. the paper's Table 4.
    Fixed(RawPairRelief),
    /// The optimum (or the modifications) of another case.
    FromCase(String),
}

/// The map form of [`RawModifications`]; exactly one key.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawModificationsMap {
    #[serde(default)]
    fixed: Option<RawPairRelief>,
    #[serde(default)]
    from_case: Option<String>,
}

// By hand because the YAML crate writes externally tagged enums as `!tag` values, not as the
// one-key maps a study author writes.
impl Serialize for RawModifications {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        match self {
            RawModifications::None => s.serialize_str("none"),
            RawModifications::Fixed(f) => {
                let mut m = s.serialize_map(Some(1))?;
                m.serialize_entry("fixed", f)?;
                m.end()
            }
            RawModifications::FromCase(c) => {
                let mut m = s.serialize_map(Some(1))?;
                m.serialize_entry("from_case", c)?;
                m.end()
            }
        }
    }
}

impl<'de> Deserialize<'de> for RawModifications {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = RawModifications;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("`none`, `{fixed: {pinion: ..., gear: ...}}` or `{from_case: NAME}`")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Self::Value, E> {
                match v {
                    "none" => Ok(RawModifications::None),
                    other => Err(E::invalid_value(serde::de::Unexpected::Str(other), &self)),
                }
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> Result<Self::Value, A::Error> {
                let m = RawModificationsMap::deserialize(
                    serde::de::value::MapAccessDeserializer::new(map),
                )?;
                match (m.fixed, m.from_case) {
                    (Some(f), None) => Ok(RawModifications::Fixed(f)),
                    (None, Some(c)) => Ok(RawModifications::FromCase(c)),
                    _ => Err(serde::de::Error::custom(
                        "give exactly one of `fixed` and `from_case`",
                    )),
                }
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// Mesh density of the FE tooth model.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum RawMeshLevel {
    Coarse,
    #[default]
    Default,
    Fine,
}

/// Static transmission error settings.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSte {
    /// Positions per mesh cycle (the paper: 15). Default 15.
    #[serde(default = "default_positions")]
    pub positions: usize,
    /// Where the flank compliance comes from: `finite_element` (the whole gear body, default)
    /// or `potential_energy` (analytic, teeth uncoupled: the second reference).
    #[serde(default)]
    pub compliance: crate::fe::ComplianceModel,
    /// A second compliance model whose STE is reported beside the main one for every case and
    /// load (the optimizations and sweeps use the main one only). Default none.
    #[serde(default)]
    pub reference_compliance: Option<crate::fe::ComplianceModel>,
    /// FE mesh density: `coarse`, `default` or `fine`. Default `default`.
    #[serde(default)]
    pub mesh: crate::fe::MeshLevel,
    /// Teeth modelled in each gear's FE mesh (odd; the rest of the body is a toothless ring).
    /// Default: enough for the load-extended contact ratio at the largest load,
    /// [`crate::gear::LoadedContact::sector_teeth`]; a smaller value gives a warning.
    #[serde(default)]
    pub sector_teeth: Option<usize>,
    /// Sample points per flank in the compliance table. Default: [`crate::fe::FeSettings::default`].
    #[serde(default = "default_flank_points")]
    pub flank_points: usize,
    /// Slices across the face where a case has lead modifications or misalignment. Default
    /// [`crate::contact::DEFAULT_FACE_SLICES`], from the slices' convergence study.
    #[serde(default = "default_face_slices")]
    pub face_slices: usize,
    /// How the slices hold together: `{law: independent}` (ISO 6336-1 method C, the default),
    /// `{law: pasternak, length_mm: ℓ}` (a Pasternak foundation of coupling length ℓ) or
    /// `{law: influence, length_mm: ℓ}` (the sech influence function fitted to a 3D tooth;
    /// ℓ defaults to [`crate::contact::INFLUENCE_LENGTH_PER_MODULE`] modules).
    #[serde(default)]
    pub face_coupling: RawFaceCoupling,
}

/// The slices' coupling law across the face ([`crate::contact::FaceCoupling`]).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Default)]
#[serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)]
pub enum RawFaceCoupling {
    #[default]
    Independent,
    Pasternak {
        length_mm: f64,
    },
    Influence {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        length_mm: Option<f64>,
    },
}

impl Default for RawSte {
    fn default() -> Self {
        Self {
            positions: default_positions(),
            compliance: crate::fe::ComplianceModel::default(),
            reference_compliance: None,
            mesh: crate::fe::MeshLevel::default(),
            sector_teeth: None,
            flank_points: default_flank_points(),
            face_slices: default_face_slices(),
            face_coupling: RawFaceCoupling::default(),
        }
    }
}

fn default_positions() -> usize {
    15
}
fn default_flank_points() -> usize {
    crate::fe::FeSettings::default().flank_points
}
fn default_face_slices() -> usize {
    crate::contact::DEFAULT_FACE_SLICES
}

/// Dynamic model and sweep.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDynamics {
    /// Damping ratio ζ of eq. (10).
    pub damping_ratio: f64,
    /// Backlash smoothing λ of eq. (5), 1/m.
    pub lambda_per_m: f64,
    /// The speed sweep of every case and load: [`crate::dynamics::SweepSettings`], whose
    /// defaults apply to omitted keys.
    #[serde(default)]
    pub sweep: crate::dynamics::SweepSettings,
    /// The frequency response of the cases with `frf: true`:
    /// [`crate::dynamics::continuation::FrfSettings`], whose defaults apply to omitted keys.
    #[serde(default)]
    pub frf: crate::dynamics::continuation::FrfSettings,
}

/// What an objective measures.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum RawObjectiveKind {
    /// STE peak-to-peak.
    StePeakToPeak,
    /// Mean amplitude of the first `harmonics` STE harmonics.
    SteHarmonicMean,
    /// DTE RMS averaged over the sweep.
    DteRmsMean,
    /// The largest RMS among the stable responses at each speed (the frequency response's
    /// stable orbits and the sweep's attractors), averaged over the sweep's speeds.
    DteRmsWorstStable,
    /// The largest FE root stress (MPa) over the positions and both gears.
    RootStressMax,
    /// The largest Hertzian contact pressure (MPa) over the positions.
    ContactStressMax,
    /// The dynamic factor K_v of the sweep averaged over its speeds.
    DynamicFactorMean,
}

/// A named objective: a measure, averaged over loads.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawObjective {
    pub kind: RawObjectiveKind,
    /// Load names; the objective is the mean over them.
    pub loads: Vec<String>,
    /// Misalignments f_ma (µm over the face) the objective averages over at each of its loads,
    /// in place of the loads' own. Default: each load's own.
    #[serde(default)]
    pub misalignments_um: Option<Vec<f64>>,
    /// Harmonics for `ste_harmonic_mean`. Default 7.
    #[serde(default)]
    pub harmonics: Option<usize>,
    /// For `dte_rms_mean` and `dte_rms_worst_stable`: keys of `dynamics.sweep` to change for
    /// this objective (e.g. fewer speeds for an optimizer); the rest is `dynamics.sweep`.
    #[serde(default)]
    pub sweep: Option<serde_yaml::Mapping>,
    /// For `dte_rms_worst_stable`: keys of `dynamics.frf` to change for this objective (a
    /// coarser frequency response); the rest is `dynamics.frf`.
    #[serde(default)]
    pub frf: Option<serde_yaml::Mapping>,
    /// Description for reports.
    #[serde(default)]
    pub title: Option<String>,
    /// Make the objective robust: its `q`-quantile over tolerance samples of the k-chart
    /// (needs a `tolerance` section). Default none: the nominal profile.
    #[serde(default)]
    pub quantile: Option<RawQuantile>,
}

/// A robust objective's quantile over manufacturing errors ([`crate::tolerance::robust`]).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawQuantile {
    /// The quantile, in (0, 1). Default 0.9.
    #[serde(default = "default_quantile_q")]
    pub q: f64,
    /// Tolerance samples K (the same K draws for every design), ≥ 2. Default 64.
    #[serde(default = "default_quantile_samples")]
    pub samples: usize,
}

fn default_quantile_q() -> f64 {
    0.9
}
fn default_quantile_samples() -> usize {
    64
}

/// Manufacturing tolerances of section 4.4.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTolerance {
    /// Width of the k-chart band on the involute part (Δ_i).
    pub involute_band_um: f64,
    /// Width of the band in the relief zones (Δ_r).
    pub relief_band_um: f64,
    /// The band holds ±`sigmas` standard deviations of a point. Default 3.
    #[serde(default)]
    pub band_sigmas: Option<f64>,
    /// Random points along the active profile of each gear. Default 8.
    #[serde(default)]
    pub profile_points: Option<usize>,
    /// Mesh harmonics of the error kept in e(τ). Default 4.
    #[serde(default)]
    pub harmonics: Option<usize>,
    /// Monte-Carlo samples. Default 200.
    #[serde(default)]
    pub samples: Option<usize>,
    /// Use each perturbed pair's own k(t) instead of the nominal one (the paper keeps the
    /// nominal k(t) and adds only e(t)). Default false.
    #[serde(default)]
    pub own_stiffness: bool,
    /// Helix slope deviation tolerance ±f_Hβ of each gear (µm over the face): each sample
    /// draws a normal f_Hβ per gear with `band_sigmas` σ at it. Default 0 (none drawn).
    #[serde(default)]
    pub f_hb_um: Option<f64>,
    /// Mesh misalignment tolerance ±f_ma of the pair (µm over the face): each sample draws a
    /// normal f_ma with `band_sigmas` σ at it. Default 0 (none drawn).
    #[serde(default)]
    pub f_ma_um: Option<f64>,
}

/// The optimizer benchmark ([`crate::optimize::benchmark`]).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBenchmark {
    /// Optimized cases whose objective and design space are benchmarked.
    pub cases: Vec<String>,
    /// Optimizers (names in `optimizers`); the first is the reference of the median target.
    pub optimizers: Vec<String>,
    /// Runs per optimizer and budget, from seeds `seed`, `seed + 1`, …; ≥ 2. Default 15.
    #[serde(default = "default_benchmark_seeds")]
    pub seeds: usize,
    /// Budgets in requested points; each optimizer's settings are cut to each (the GA keeps its
    /// population and runs fewer generations). Default `[3050, 305]`.
    #[serde(default = "default_benchmark_budgets")]
    pub budgets: Vec<usize>,
}

fn default_benchmark_seeds() -> usize {
    15
}
fn default_benchmark_budgets() -> Vec<usize> {
    vec![3050, 305]
}

/// Report settings.
#[derive(Debug, Clone, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RawReport {
    /// Template folder (relative to the study file or absolute). Default: `templates/`.
    #[serde(default)]
    pub templates: Option<String>,
}

/// Published values of the study's source, for comparison in the report.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPaper {
    /// Citation shown in the report.
    pub citation: String,
    /// Derived geometry: keys are paths of `spurlab geometry --json` (`pair.contact_ratio`,
    /// `pinion.base_radius_mm` ...), values the published numbers.
    #[serde(default)]
    pub geometry: BTreeMap<String, f64>,
    /// Optimized case → the case holding the published optimum of the same objective.
    #[serde(default)]
    pub optima: BTreeMap<String, String>,
}

/// An optimization inside a case.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawOptimize {
    pub objective: String,
    pub optimizer: String,
    /// Optimizers run beside it on the same budget and seed, for comparison.
    #[serde(default)]
    pub compare: Vec<String>,
    /// Optimize the tip relief only: both root magnitudes stay 0 (the paper's closing
    /// suggestion). Default false.
    #[serde(default)]
    pub tip_only: bool,
    /// Optimize the lead crowning too, of each gear whose relief box gives `lead_crowning`.
    /// Default false.
    #[serde(default)]
    pub lead: bool,
    /// Constraints the optimum must satisfy at each of the case's loads. Default none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub constraints: Vec<RawConstraint>,
}

/// A constraint on a case's optimization: `measure` (an objective kind, at each of the case's
/// loads alone; the root stress of each gear on its own) at most a limit. The limit is given
/// by exactly one key: `at_most: case A` (that case's value at the same load and gear),
/// `at_most_mpa` (stresses), `at_most_um` (STE measures) or `at_most` with a number
/// (dimensionless measures: the DTE RMS in units of b, the dynamic factor).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawConstraint {
    pub measure: RawObjectiveKind,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at_most: Option<RawLimit>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at_most_mpa: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at_most_um: Option<f64>,
}

/// `at_most`: a number, or `case NAME`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum RawLimit {
    Value(f64),
    Case(String),
}

/// One case: which profile, which loads, what follows.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawCase {
    #[serde(default)]
    pub title: Option<String>,
    /// Fixed profile; exclusive with `optimize`.
    #[serde(default)]
    pub modifications: Option<RawModifications>,
    /// Optimize the 8 relief parameters.
    #[serde(default)]
    pub optimize: Option<RawOptimize>,
    /// Loads analysed afterwards (STE at each).
    pub loads: Vec<String>,
    /// Misalignments f_ma (µm over the face) at which each of those loads is also analysed
    /// across the face (line load, K_Hβ, STE). Default none.
    #[serde(default)]
    pub misalignments_um: Option<Vec<f64>>,
    /// Run speed sweeps at those loads. Default true.
    #[serde(default = "default_true")]
    pub sweep: bool,
    /// Also sweep up and down by continuation at those loads (shows the jumps). Default false.
    #[serde(default)]
    pub continuation: bool,
    /// The frequency response at those loads: every branch of periodic orbits with its
    /// stability and bifurcations (`dynamics.frf`). Default false.
    #[serde(default)]
    pub frf: bool,
    /// Monte-Carlo of manufacturing errors on this case's profile.
    #[serde(default)]
    pub monte_carlo: bool,
}

fn default_true() -> bool {
    true
}
