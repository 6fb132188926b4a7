//! Study files: schema, validation, conversion to SI.
//!
//! A study is a YAML file (see `studies/paper.yaml` and the README's "Study format"). It is
//! read in two steps, as two types:
//! * [`raw::RawStudy`] mirrors the file: paper units named in the keys (`_mm`, `_um`, `_deg`,
//!   `_nm`), unknown keys rejected, every default in one place;
//! * [`Study`] is validated and in SI: the gear pair is built (so impossible geometry is
//!   rejected here, with the field that causes it), the relief boxes are resolved from their
//!   landmarks (tip, operating pitch, SAP, TIF), names of loads, objectives, optimizers and cases
//!   are resolved, and fixed modifications are checked against their box.
//!
//! Nothing downstream sees paper units. Every error names the field (`pair.pinion.module_mm`),
//! with line and column where the YAML parser gives them.

mod extends;
mod file;
mod nesting;
pub mod ranges;
pub mod raw;
mod resolved;
mod starter;
mod validate;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::gear::{LeadModification, Pair, Relief, ReliefShape};

pub use file::{MAX_ARCHIVE_MEMBER_BYTES, MAX_STUDY_BYTES, read_regular};
pub use nesting::{MAX_NESTING, too_deep};
pub use starter::{StarterPair, starter_study};
pub use validate::{
    DEFAULT_OBJECTIVE_HARMONICS, MAX_NAME_LEN, MAX_POSITIONS, MAX_SPEEDS, from_raw,
};

/// A study that failed to load. Exit status 2 at the command line.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    #[error("cannot read the study file {path}: {source}")]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}: {message}")]
    Parse { path: String, message: String },
    #[error("{field}: {message}")]
    Invalid { field: String, message: String },
}

impl StudyError {
    pub(crate) fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::Invalid {
            field: field.into(),
            message: message.into(),
        }
    }
}

/// A validated study, SI units.
#[derive(Debug, Clone, Serialize)]
pub struct Study {
    pub name: String,
    pub title: String,
    pub seed: u64,
    /// The gear pair, built and checked.
    pub pair: Pair,
    /// The gears' lead modifications and helix slope deviations (pinion, gear), as drawn: every
    /// case has them, but where an optimization frees a crowning.
    pub leads: [LeadModification; 2],
    pub loads: Vec<Load>,
    /// Parameter box of the 8 relief parameters.
    pub relief_box: ReliefBox,
    pub ste: SteSettings,
    pub dynamics: DynamicsSettings,
    pub objectives: BTreeMap<String, Objective>,
    pub optimizers: BTreeMap<String, Optimizer>,
    pub tolerance: Option<ToleranceSettings>,
    /// The optimizer benchmark, if the study asks for one.
    pub benchmark: Option<Benchmark>,
    /// Template folder for reports, if the study names one.
    pub templates: Option<PathBuf>,
    /// Published values to compare with.
    pub paper: Option<Paper>,
    /// Cases in execution order: a case that takes another's modifications runs after it.
    pub cases: Vec<Case>,
    /// BLAKE3 of the study file's bytes.
    pub source_hash: String,
    /// The contact under load that sized the FE model (at the largest load).
    pub loaded_contact: crate::gear::LoadedContact,
    /// Per gear (pinion, gear): how its mass and inertia were obtained when the study left them
    /// out; `None` when both were given.
    pub mass_estimates: [Option<MassEstimate>; 2],
    /// What the study accepts but a user should know, in the order found.
    pub warnings: Vec<Warning>,
}

/// Mass or inertia computed as the solid disc of [`crate::gear::solid_disc`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MassEstimate {
    pub mass: bool,
    pub inertia: bool,
    /// kg/m³.
    pub density: f64,
}

/// A finding that does not stop the study: the field it is about and what it means.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Warning {
    pub field: String,
    pub message: String,
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}

/// A named pinion torque.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Load {
    pub name: String,
    /// N m.
    pub torque: f64,
    /// Mesh misalignment f_ma over the face width (m) at this load.
    pub misalignment: f64,
}

/// Bounds of one relief parameter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bounds {
    pub lo: f64,
    pub hi: f64,
}

impl Bounds {
    pub fn contains(&self, v: f64) -> bool {
        v >= self.lo - 1e-12 && v <= self.hi + 1e-12
    }
}

/// The box of one gear's four parameters (rad, m) and its fixed root-relief end.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GearReliefBox {
    pub tip_start_roll: Bounds,
    pub tip_magnitude: Bounds,
    pub root_start_roll: Bounds,
    pub root_magnitude: Bounds,
    pub root_end_roll: f64,
    /// Roll angle of the tip: where the tip relief reaches its magnitude.
    pub tip_roll: f64,
    /// Forms of the tip and root ramps.
    pub tip_shape: ReliefShape,
    pub root_shape: ReliefShape,
    /// Range of the lead crowning C_β (m) for the cases that optimize the lead.
    pub lead_crowning: Option<Bounds>,
}

/// The 8-dimensional design space: per gear (pinion, gear) tip start, tip magnitude, root start,
/// root magnitude, in that order.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReliefBox {
    pub gears: [GearReliefBox; 2],
}

/// Names of the 8 parameters, in [`ReliefBox`] order.
pub const PARAMETER_NAMES: [&str; 8] = [
    "pinion.tip_start_roll",
    "pinion.tip_magnitude",
    "pinion.root_start_roll",
    "pinion.root_magnitude",
    "gear.tip_start_roll",
    "gear.tip_magnitude",
    "gear.root_start_roll",
    "gear.root_magnitude",
];

/// Indices of the root-relief magnitudes in [`PARAMETER_NAMES`] order.
pub const ROOT_MAGNITUDES: [usize; 2] = [3, 7];

impl ReliefBox {
    /// Lower and upper bounds in parameter order.
    pub fn bounds(&self) -> [Bounds; 8] {
        let g = &self.gears;
        [
            g[0].tip_start_roll,
            g[0].tip_magnitude,
            g[0].root_start_roll,
            g[0].root_magnitude,
            g[1].tip_start_roll,
            g[1].tip_magnitude,
            g[1].root_start_roll,
            g[1].root_magnitude,
        ]
    }

    /// The reliefs a parameter vector stands for.
    pub fn relief(&self, p: &[f64; 8]) -> [Relief; 2] {
        let one = |b: &GearReliefBox, q: &[f64]| Relief {
            tip_start_roll: q[0],
            tip_end_roll: b.tip_roll,
            tip_magnitude: q[1],
            root_start_roll: q[2],
            root_end_roll: b.root_end_roll,
            root_magnitude: q[3],
            tip_shape: b.tip_shape,
            root_shape: b.root_shape,
        };
        [one(&self.gears[0], &p[0..4]), one(&self.gears[1], &p[4..8])]
    }

    /// The parameter vector of a pair of reliefs.
    pub fn parameters(relief: &[Relief; 2]) -> [f64; 8] {
        let [p, g] = relief;
        [
            p.tip_start_roll,
            p.tip_magnitude,
            p.root_start_roll,
            p.root_magnitude,
            g.tip_start_roll,
            g.tip_magnitude,
            g.root_start_roll,
            g.root_magnitude,
        ]
    }

    /// No modification, landmarks kept.
    pub fn unmodified(&self) -> [Relief; 2] {
        let none = |b: &GearReliefBox| Relief {
            tip_shape: b.tip_shape,
            root_shape: b.root_shape,
            ..Relief::none(b.tip_roll, b.root_end_roll)
        };
        [none(&self.gears[0]), none(&self.gears[1])]
    }
}

/// STE settings: positions per mesh cycle and the FE model behind them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SteSettings {
    pub positions: usize,
    pub fe: crate::fe::FeSettings,
    /// The second compliance model's settings, when the study asks for its STE beside `fe`'s.
    pub reference: Option<crate::fe::FeSettings>,
    /// Slices and coupling across the face, for the analyses with lead or misalignment.
    pub face: crate::contact::FaceModel,
}

/// Dynamic model constants and the sweep of every case and load.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DynamicsSettings {
    pub damping_ratio: f64,
    /// λ of eq. (5), 1/m.
    pub lambda: f64,
    pub sweep: crate::dynamics::SweepSettings,
    /// The frequency response of the cases that ask for one.
    pub frf: crate::dynamics::continuation::FrfSettings,
}

/// What an objective measures.
pub use raw::RawObjectiveKind as ObjectiveKind;

/// A named objective: a measure averaged over loads (indices into [`Study::loads`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Objective {
    pub name: String,
    pub title: String,
    pub kind: ObjectiveKind,
    pub loads: Vec<usize>,
    /// Misalignments (m) averaged over at each load in place of the load's own; `None`: the
    /// load's own.
    pub misalignments: Option<Vec<f64>>,
    pub harmonics: usize,
    /// The sweep behind `dte_rms_mean` and `dte_rms_worst_stable`: `dynamics.sweep` with the
    /// objective's changes.
    pub sweep: crate::dynamics::SweepSettings,
    /// The frequency response behind `dte_rms_worst_stable`: `dynamics.frf` with the
    /// objective's changes.
    pub frf: crate::dynamics::continuation::FrfSettings,
    /// For a robust objective, its quantile over tolerance samples; `None`: nominal profile.
    pub quantile: Option<Quantile>,
}

/// The q-quantile over K tolerance samples that makes an objective robust.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Quantile {
    /// In (0, 1).
    pub q: f64,
    /// K ≥ 2.
    pub samples: usize,
}

impl Quantile {
    /// "P90 over 64 tolerance samples".
    pub fn label(&self) -> String {
        // Rounded to 1e-6 %, so that 0.9 reads P90, not P90.00000000000001.
        let percent = (1e8 * self.q).round() / 1e6;
        format!("P{percent} over {} tolerance samples", self.samples)
    }
}

/// A named optimizer configuration.
pub use crate::optimize::Method as Optimizer;

/// Tolerance (k-chart) settings, SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ToleranceSettings {
    pub involute_band: f64,
    pub relief_band: f64,
    pub band_sigmas: f64,
    pub profile_points: usize,
    pub harmonics: usize,
    pub samples: usize,
    pub own_stiffness: bool,
    /// Helix slope deviation tolerance ±f_Hβ per gear (m); 0: not drawn.
    pub f_hb: f64,
    /// Mesh misalignment tolerance ±f_ma (m); 0: not drawn.
    pub f_ma: f64,
}

/// The optimizer benchmark (see [`raw::RawBenchmark`]): names already resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Benchmark {
    /// Optimized cases, in the order given.
    pub cases: Vec<String>,
    /// Optimizer names, the reference first.
    pub optimizers: Vec<String>,
    /// Seeds of the runs: `seed`, `seed + 1`, … (as many as asked).
    pub seeds: usize,
    pub budgets: Vec<usize>,
}

/// Published values of the study's source (see [`raw::RawPaper`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Paper {
    pub citation: String,
    /// (path in the geometry summary, published value), in file order of the keys.
    pub geometry: Vec<(String, f64)>,
    /// (optimized case, case with the published optimum).
    pub optima: Vec<(String, String)>,
}

/// Where a case's profile comes from.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CaseProfile {
    /// Pure involute.
    Unmodified,
    /// Given reliefs.
    Fixed([Relief; 2]),
    /// The final profile of another case (by name; that case runs first).
    FromCase(String),
    /// Optimized for `objective` by `optimizer`, with `compare` run beside it.
    Optimize {
        objective: String,
        optimizer: String,
        compare: Vec<String>,
        /// Only the tip relief is free; the root magnitudes stay 0.
        tip_only: bool,
        /// The lead crowning of each gear whose box gives a range is free too.
        lead: bool,
        /// Constraints on the optimum, at each of the case's loads.
        #[serde(skip_serializing_if = "Vec::is_empty")]
        constraints: Vec<Constraint>,
    },
}

/// A constraint on an optimization: `measure` at each of the case's loads alone (the root
/// stress of each gear on its own) at most `limit`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Constraint {
    pub measure: ObjectiveKind,
    pub limit: Limit,
}

/// The bound of a [`Constraint`].
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Limit {
    /// The named case's value at the same load (and gear).
    Case(String),
    /// A number in the measure's unit (MPa, µm, or none).
    Value(f64),
}

impl ObjectiveKind {
    /// The measure's unit in results and reports: `MPa`, `µm`, or empty (dimensionless).
    pub fn unit(self) -> &'static str {
        match self {
            ObjectiveKind::StePeakToPeak | ObjectiveKind::SteHarmonicMean => "µm",
            ObjectiveKind::RootStressMax | ObjectiveKind::ContactStressMax => "MPa",
            ObjectiveKind::DteRmsMean
            | ObjectiveKind::DteRmsWorstStable
            | ObjectiveKind::DynamicFactorMean => "",
        }
    }

    /// The key as written in a study (`root_stress_max`).
    pub fn key(self) -> &'static str {
        match self {
            ObjectiveKind::StePeakToPeak => "ste_peak_to_peak",
            ObjectiveKind::SteHarmonicMean => "ste_harmonic_mean",
            ObjectiveKind::DteRmsMean => "dte_rms_mean",
            ObjectiveKind::DteRmsWorstStable => "dte_rms_worst_stable",
            ObjectiveKind::RootStressMax => "root_stress_max",
            ObjectiveKind::ContactStressMax => "contact_stress_max",
            ObjectiveKind::DynamicFactorMean => "dynamic_factor_mean",
        }
    }
}

impl CaseProfile {
    /// The optimization's restrictions in words (", tip relief only"), empty when there are
    /// none or the profile is not optimized.
    pub fn optimization_qualifiers(&self) -> &'static str {
        match self {
            CaseProfile::Optimize {
                tip_only: true,
                lead: true,
                ..
            } => ", tip relief only, with the lead crowning",
            CaseProfile::Optimize { tip_only: true, .. } => ", tip relief only",
            CaseProfile::Optimize { lead: true, .. } => ", with the lead crowning",
            _ => "",
        }
    }
}

/// One case of the study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Case {
    pub name: String,
    pub title: String,
    pub profile: CaseProfile,
    /// Indices into [`Study::loads`].
    pub loads: Vec<usize>,
    /// Misalignments (m) at which each load is also analysed across the face.
    pub misalignments: Vec<f64>,
    pub sweep: bool,
    pub continuation: bool,
    /// The frequency response at each load.
    pub frf: bool,
    pub monte_carlo: bool,
}

impl Study {
    /// Index of the load named `name`.
    pub fn load_index(&self, name: &str) -> Option<usize> {
        self.loads.iter().position(|l| l.name == name)
    }

    /// The case named `name`.
    pub fn case(&self, name: &str) -> Option<&Case> {
        self.cases.iter().find(|c| c.name == name)
    }
}

/// One file a study was read from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SourceFile {
    /// The path it was opened at.
    pub path: PathBuf,
    /// Its bytes, unchanged.
    pub bytes: Vec<u8>,
}

/// Where a study came from: every file read, and the study they resolve to.
#[derive(Debug, Clone)]
pub struct StudySource {
    /// The study file as given, then each file it extends, in the order of the chain.
    pub files: Vec<SourceFile>,
    /// The study as resolved: `extends` merged and every default filled in, in the file's
    /// units and keys ([`resolved_text`] writes it).
    pub resolved: raw::RawStudy,
}

/// Reads, parses and validates a study file.
pub fn load(path: &Path) -> Result<Study, StudyError> {
    load_with_source(path).map(|(study, _)| study)
}

/// Reads, parses and validates a study file, and returns the files it was read from and the
/// study as resolved, for an archive that must reproduce it.
pub fn load_with_source(path: &Path) -> Result<(Study, StudySource), StudyError> {
    load_within(path, None)
}

/// [`load_with_source`], where with `within` every file the study extends must lie inside that
/// folder (an archive's study is untrusted input).
pub fn load_within(path: &Path, within: Option<&Path>) -> Result<(Study, StudySource), StudyError> {
    let bytes = read_regular(path, MAX_STUDY_BYTES).map_err(|source| StudyError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let text = String::from_utf8(bytes.clone()).map_err(|_| StudyError::Parse {
        path: path.display().to_string(),
        message: "the study file is not valid UTF-8".into(),
    })?;
    check_nesting(&text, path)?;
    let mut files = vec![SourceFile {
        path: path.to_path_buf(),
        bytes,
    }];
    let (raw, mut study) = match extends::merged(&text, path, within)? {
        Some((value, bases)) => {
            files.extend(bases.into_iter().map(|(path, text)| SourceFile {
                path,
                bytes: text.into_bytes(),
            }));
            parse_value(value)?
        }
        None => parse_raw(&text)?,
    };
    if let Some(t) = &study.templates
        && t.is_relative()
        && let Some(dir) = path.parent()
    {
        study.templates = Some(dir.join(t));
    }
    let resolved = resolved::with_defaults(&raw, &study);
    Ok((study, StudySource { files, resolved }))
}

/// The resolved study as a YAML document, with a header comment saying what it is.
pub fn resolved_text(resolved: &raw::RawStudy) -> String {
    format!(
        "# The study as resolved by spurlab {}: `extends` merged and every default filled in\n\
         # (null: none). `spurlab run` and `spurlab reproduce` read it like any study file.\n{}",
        env!("CARGO_PKG_VERSION"),
        serde_yaml::to_string(resolved).expect("a raw study serializes")
    )
}

/// Parses and validates study text.
pub fn parse(text: &str) -> Result<Study, StudyError> {
    check_nesting(text, Path::new("(text)"))?;
    parse_raw(text).map(|(_, study)| study)
}

/// Refuses text that nests deeper than [`nesting::MAX_NESTING`], naming `file`, line and
/// column, before the parser spends quadratic time on it.
fn check_nesting(text: &str, file: &Path) -> Result<(), StudyError> {
    match nesting::too_deep(text) {
        Some((line, column)) => Err(StudyError::Parse {
            path: file.display().to_string(),
            message: format!(
                "nested more than {} levels deep at line {line} column {column}",
                nesting::MAX_NESTING
            ),
        }),
        None => Ok(()),
    }
}

fn parse_raw(text: &str) -> Result<(raw::RawStudy, Study), StudyError> {
    let raw = raw_study(serde_yaml::Deserializer::from_str(text))?;
    let mut study = from_raw(&raw)?;
    study.source_hash = blake3::hash(text.as_bytes()).to_hex().to_string();
    Ok((raw, study))
}

/// Validates a study merged from several files (`extends`); its hash is that of the merged
/// document.
fn parse_value(value: serde_yaml::Value) -> Result<(raw::RawStudy, Study), StudyError> {
    let text = serde_yaml::to_string(&value).expect("a YAML value serializes");
    let raw = raw_study(value)?;
    let mut study = from_raw(&raw)?;
    study.source_hash = blake3::hash(text.as_bytes()).to_hex().to_string();
    Ok((raw, study))
}

/// The raw study from a YAML deserializer, errors naming the field.
fn raw_study<'de, D: serde::Deserializer<'de>>(de: D) -> Result<raw::RawStudy, StudyError>
where
    D::Error: std::fmt::Display,
{
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let message = e.into_inner().to_string();
        // The YAML crate already prefixes most messages with (the start of) the path; don't
        // say it twice.
        let message = match message.split_once(": ") {
            Some((prefix, rest)) if path.starts_with(prefix) => rest.to_string(),
            _ => message,
        };
        StudyError::Parse {
            path: if path == "." {
                "(top level)".into()
            } else {
                path
            },
            message,
        }
    })
}
