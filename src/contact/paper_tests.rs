//! The paper's pair with the FE stage's compliance: plausibility of the mesh stiffness and the
//! effect of the paper's Table 4 case D relief (issue 3's acceptance tests of this stage).

use super::test_models::{mean_harmonic, paper_evaluator, paper_pair, table_4_case_d};
use super::*;
use crate::fe::ComplianceModel;

fn evaluator(pair: &crate::gear::Pair) -> SteEvaluator<FeLocalContact<'static>> {
    paper_evaluator(pair, ComplianceModel::FiniteElement)
}

#[test]
fn paper_pair_unmodified_at_470_nm_has_iso_range_stiffness_and_two_contact_zones() {
    let pair = paper_pair();
    let ev = evaluator(&pair);
    let r = ev
        .evaluate(
            [&FlankProfile::involute(), &FlankProfile::involute()],
            470.0,
        )
        .unwrap();
    eprintln!(
        "case A at 470 N m: k0 {:.4e} N/m, STE {:?} µm, pp {:.3} µm",
        r.k0_n_per_m, r.ste_um, r.peak_to_peak_um
    );
    // ISO 6336-1 and the potential-energy method give roughly 3.0–4.0e8 N/m for this pair.
    assert!(
        (3.0e8..4.0e8).contains(&r.k0_n_per_m),
        "k0 {:e}",
        r.k0_n_per_m
    );
    // Two zones: the theoretical double-contact zone (two pairs on the path: positions 0..=4 of
    // 15, ε − 1 = 0.28565 × 15 = 4.3) and the single-contact zone (one pair carries > 99 %).
    let (mut single, mut double, mut beyond) = (Vec::new(), Vec::new(), 0);
    for (i, points) in r.contact_points.iter().enumerate() {
        let on_path = points
            .iter()
            .filter(|p| p.kind == CandidateKind::Path)
            .count();
        let largest = points.iter().map(|p| p.share).fold(0.0, f64::max);
        if on_path == 2 {
            double.push(r.ste_um[i]);
        } else if largest > 0.99 {
            single.push(r.ste_um[i]);
        }
        // Load carried off the path: extended and premature contact.
        if points
            .iter()
            .any(|p| p.kind != CandidateKind::Path && p.share > 0.01)
        {
            beyond += 1;
        }
    }
    assert_eq!(double.len(), 5);
    assert!(
        single.len() >= 5 && beyond >= 2,
        "{} single, {beyond} beyond",
        single.len()
    );
    let lowest_single = single.iter().cloned().fold(f64::INFINITY, f64::min);
    let highest_double = double.iter().cloned().fold(0.0, f64::max);
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    assert!(
        lowest_single > highest_double,
        "single {single:?} vs double {double:?}"
    );
    // Measured: single 41.0–41.9 µm, double 31.3–31.5 µm (k0 3.29e8 N/m); the rim coupling
    // between adjacent pairs (C_01 ≈ 1.2e-9 m/N, a third of a pair's own compliance) keeps the
    // ratio near 1.3 rather than 2.
    assert!(
        mean(&single) > 1.25 * mean(&double),
        "single {single:?} vs double {double:?}"
    );
}

/// Table 4's case D relief against the unmodified pair (case A), FE tables at the default mesh,
/// beside an independent full-gear contact FE (plane strain, all teeth, the relief built into
/// the flank shape; the figures of issue 12):
///
/// | torque | A pp | D pp | Δ pp (FE ref.) | A mean harm. 1–7 | D | Δ (FE ref.) |
/// |---|---|---|---|---|---|---|
/// | 470 N m | 10.60 µm | 6.81 µm | −35.7 % (−45 %) | 1.503 µm | 0.862 µm | −42.7 % (−44 %) |
/// | 310.2 N m | 7.47 µm | 3.58 µm | −52.1 % (−61 %) | 1.209 µm | 0.506 µm | −58.2 % (−61 %) |
/// | 155.1 N m | 4.02 µm | 3.08 µm | −23.3 % (−17 %) | 0.603 µm | 0.394 µm | −34.7 % (−34 %) |
///
/// Every change is within 10 percentage points of the reference. Near the end of double contact
/// (position 4 of 15 at 470 N m) the leaving pair's conjugate point lies on the pinion's tip ramp
/// with 32 µm of relief, but the flanks are closest at the ramp's start, 8.9 µm apart: the pair
/// keeps 38 % of the load and the STE there is 37.9 µm (reference ≈ 39 µm), no spike. With the
/// relief at the conjugate point taken as the gap (the previous model) the STE there was 50.1 µm,
/// the peak-to-peak fell only 16 % and the lighter loads came out worse than no relief.
#[test]
fn table_4_case_d_relief_changes_the_ste_as_the_full_gear_contact_fe_does() {
    let pair = paper_pair();
    let ev = evaluator(&pair);
    let [pinion, gear] = table_4_case_d(&pair);
    let involute = FlankProfile::involute();
    // (torque, our Δ pp, our Δ harmonics, reference Δ pp, reference Δ harmonics), %.
    let table = [
        (470.0, -35.7, -42.7, -45.0, -44.0),
        (310.2, -52.1, -58.2, -61.0, -61.0),
        (155.1, -23.3, -34.7, -17.0, -34.0),
    ];
    for (torque, pp, harmonics, pp_ref, harmonics_ref) in table {
        let a = ev.evaluate([&involute, &involute], torque).unwrap();
        let d = ev.evaluate([&pinion, &gear], torque).unwrap();
        let (ma, md) = (mean_harmonic(&a), mean_harmonic(&d));
        let change = |x: f64, y: f64| 100.0 * (y / x - 1.0);
        let (dp, dh) = (change(a.peak_to_peak_um, d.peak_to_peak_um), change(ma, md));
        eprintln!(
            "{torque} N m: pp {:.3} → {:.3} µm ({dp:+.1} %), mean of 7 harmonics {ma:.4} → {md:.4} µm ({dh:+.1} %); D STE {:?}",
            a.peak_to_peak_um,
            d.peak_to_peak_um,
            d.ste_um
                .iter()
                .map(|x| (x * 100.0).round() / 100.0)
                .collect::<Vec<_>>()
        );
        assert!((dp - pp_ref).abs() <= 10.0 && (dh - harmonics_ref).abs() <= 10.0);
        // Our numbers, to half a percentage point.
        assert!(
            (dp - pp).abs() < 0.5 && (dh - harmonics).abs() < 0.5,
            "{torque}"
        );
        // The single-contact STE: where one pair carries the load.
        let single = (0..d.positions)
            .filter(|&i| d.contact_points[i].iter().any(|p| p.share > 0.99))
            .map(|i| d.ste_um[i])
            .fold(0.0, f64::max);
        let end_of_double = d.ste_um[3].max(d.ste_um[4]);
        if torque > 300.0 {
            assert!(
                end_of_double <= single,
                "{torque}: {end_of_double} µm at the end of double contact, single {single} µm"
            );
        } else {
            // At a third of the load the relief exceeds the deflection: both pairs stand open
            // at position 4 (4.7 and 8.9 µm) and the STE there is the deflection plus the gap.
            let open: Vec<f64> = d.contact_points[4].iter().map(|p| p.gap_um).collect();
            assert!(open.iter().all(|&g| g > 4.0), "{open:?}");
        }
    }
    // The position: the leaving pair meets its mate at the start of the pinion's ramp.
    let d = ev.evaluate([&pinion, &gear], 470.0).unwrap();
    let leaving = d.contact_points[4].iter().find(|p| p.pair == 1).unwrap();
    assert!((leaving.gap_um - 8.93).abs() < 0.05 && (leaving.share - 0.375).abs() < 0.01);
    assert!((d.ste_um[4] - 37.88).abs() < 0.1);
}

/// Doubling the flank samples of the gap search moves no STE of the Table 4 reliefs (linear and
/// parabolic) by more than 0.1 % at any load: the samples only bracket the minimum, which the
/// Hermite interpolant and Brent's search resolve between them.
#[test]
fn the_ste_converges_in_the_sampling_of_the_gap_search() {
    use super::test_models::{paper_tables, table_4_case_e};
    let pair = paper_pair();
    let [p, g] = paper_tables(ComplianceModel::FiniteElement);
    let at = |samples: usize| {
        let options = ContactOptions {
            gap_samples: samples,
            ..ContactOptions::default()
        };
        SteEvaluator::new(&pair, [p, g], FeLocalContact::new([p, g]), &options).unwrap()
    };
    let (coarse, fine) = (at(DEFAULT_GAP_SAMPLES), at(2 * DEFAULT_GAP_SAMPLES));
    let mut parabolic = table_4_case_d(&pair);
    for f in &mut parabolic {
        f.relief.tip_shape = crate::gear::ReliefShape::Parabolic;
        f.relief.root_shape = crate::gear::ReliefShape::Parabolic;
    }
    let mut worst = 0.0f64;
    for [pinion, gear] in [table_4_case_d(&pair), table_4_case_e(&pair), parabolic] {
        for torque in [470.0, 310.2, 155.1] {
            let (a, b) = (
                coarse.evaluate([&pinion, &gear], torque).unwrap(),
                fine.evaluate([&pinion, &gear], torque).unwrap(),
            );
            for (x, y) in a.ste_um.iter().zip(&b.ste_um) {
                worst = worst.max((x / y - 1.0).abs());
            }
        }
    }
    eprintln!(
        "gap samples {DEFAULT_GAP_SAMPLES} → {}: largest STE change {worst:.2e}",
        2 * DEFAULT_GAP_SAMPLES
    );
    assert!(worst < 1e-3);
}
