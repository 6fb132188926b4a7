//! Reference problems shared by the contact tests: the paper's pair, its Table 4 case D relief,
//! the paper's pair on the tables of a compliance model, and synthetic compliance tables whose
//! load sharing has a hand solution.

use std::sync::OnceLock;

use super::{ContactOptions, FeLocalContact, FlankProfile, SteEvaluator, SteResult};
use crate::fe::{ComplianceModel, FeSettings, GearCompliance, pair_compliance};
use crate::gear::{Pair, Relief, ReliefShape};

pub use crate::gear::test_data::paper_pair;

/// The tables of the paper's pair from `model` at the default settings, computed once for all
/// tests of the binary (FE 0.4 s).
pub fn paper_tables(model: ComplianceModel) -> &'static [GearCompliance; 2] {
    static FE: OnceLock<[GearCompliance; 2]> = OnceLock::new();
    static PEM: OnceLock<[GearCompliance; 2]> = OnceLock::new();
    let cell = match model {
        ComplianceModel::FiniteElement => &FE,
        ComplianceModel::PotentialEnergy => &PEM,
    };
    cell.get_or_init(|| {
        let settings = FeSettings {
            model,
            ..FeSettings::default()
        };
        pair_compliance(&paper_pair(), &settings).unwrap()
    })
}

/// The contact evaluator of `pair` on `model`'s tables of the paper's pair, with their local
/// term, at the default options.
pub fn paper_evaluator(
    pair: &Pair,
    model: ComplianceModel,
) -> SteEvaluator<FeLocalContact<'static>> {
    let [p, g] = paper_tables(model);
    SteEvaluator::new(
        pair,
        [p, g],
        FeLocalContact::new([p, g]),
        &ContactOptions::default(),
    )
    .unwrap()
}

/// Table 4 for gear `i`: tip relief from `tip.0` (deg) to the tip, of `tip.1` (m);
/// root relief from `root.0` (deg) reaching `root.1` (m) at `root.2` (deg).
fn table_4(pair: &Pair, i: usize, tip: (f64, f64), root: (f64, f64, f64)) -> FlankProfile {
    FlankProfile::relieved(Relief {
        tip_start_roll: tip.0.to_radians(),
        tip_end_roll: pair.tip_roll(i),
        tip_magnitude: tip.1,
        root_start_roll: root.0.to_radians(),
        root_end_roll: root.2.to_radians(),
        root_magnitude: root.1,
        tip_shape: ReliefShape::Linear,
        root_shape: ReliefShape::Linear,
    })
}

/// The paper's Table 4 case D relief of pinion and gear.
pub fn table_4_case_d(pair: &Pair) -> [FlankProfile; 2] {
    [
        table_4(pair, 0, (34.488, 39e-6), (23.455, 10e-6, 14.433)),
        table_4(pair, 1, (30.006, 37e-6), (25.168, 0.0, 20.576)),
    ]
}

/// The paper's Table 4 case E relief of pinion and gear.
pub fn table_4_case_e(pair: &Pair) -> [FlankProfile; 2] {
    [
        table_4(pair, 0, (32.715, 22e-6), (21.947, 6e-6, 14.433)),
        table_4(pair, 1, (30.886, 20e-6), (22.545, 2e-6, 20.576)),
    ]
}

/// Mean amplitude (µm) of all the STE harmonics of `r`.
pub fn mean_harmonic(r: &SteResult) -> f64 {
    r.ste_harmonics.iter().map(|h| h.amplitude_um).sum::<f64>() / r.ste_harmonics.len() as f64
}

/// Roll range of a synthetic table: wide enough to hold every contact of the paper's pair.
const ROLLS: [f64; 2] = [0.0, 1.0];

/// A synthetic table from its offsets and values; the local-term data are the paper pinion's
/// (unused by the tests, which pass their own local term).
fn table(offsets: Vec<i32>, values: Vec<f64>) -> GearCompliance {
    GearCompliance {
        rolls: ROLLS.to_vec(),
        offsets,
        values,
        depths: vec![3e-3; 2],
        base_radius: 39.467e-3,
        face_width: 20e-3,
        youngs_modulus: 206e9,
        poisson_ratio: 0.3,
    }
}

/// A table with the same compliance `c` (m/N) at every point of the loaded tooth and no
/// coupling to the neighbours.
pub fn constant_compliance(c: f64) -> GearCompliance {
    table(vec![0], vec![c; 4])
}

/// C(0, k, l) = c0 + c1 (ε_k + ε_l)/2 (bilinear, hence exact on a 2 × 2 table), and, when
/// `coupling` is given as (a, b), the reciprocal pair C(+1, k, l) = a + b ε_l,
/// C(−1, k, l) = a + b ε_k.
pub fn linear_compliance(c0: f64, c1: f64, coupling: Option<(f64, f64)>) -> GearCompliance {
    let [e0, e1] = ROLLS;
    let own = |k: f64, l: f64| c0 + c1 * 0.5 * (k + l);
    let mut values = Vec::new();
    let mut offsets = vec![0];
    if let Some((a, b)) = coupling {
        offsets = vec![-1, 0, 1];
        for k in [e0, e1] {
            for _l in [e0, e1] {
                values.push(a + b * k);
            }
        }
    }
    for k in [e0, e1] {
        for l in [e0, e1] {
            values.push(own(k, l));
        }
    }
    if let Some((a, b)) = coupling {
        for _k in [e0, e1] {
            for l in [e0, e1] {
                values.push(a + b * l);
            }
        }
    }
    table(offsets, values)
}
