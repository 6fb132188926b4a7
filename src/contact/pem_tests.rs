//! The paper's pair with the potential-energy (PEM) compliance instead of the FE's: the same
//! contact analysis and Weber local term (at the FE's depths), on independent teeth (no rim
//! coupling between neighbours). Does the paper's Table 4 case D relief work there?

use super::test_models::{
    mean_harmonic, paper_evaluator, paper_pair, paper_tables, table_4_case_d,
};
use super::*;
use crate::fe::ComplianceModel;

/// PEM tables of the paper's pair at the FE's default flank sampling (60 rolls), through the
/// same entry point as the study's `ste.compliance: potential_energy`.
fn pem_tables() -> &'static [crate::fe::GearCompliance; 2] {
    paper_tables(ComplianceModel::PotentialEnergy)
}

fn evaluator(pair: &crate::gear::Pair) -> SteEvaluator<FeLocalContact<'static>> {
    paper_evaluator(pair, ComplianceModel::PotentialEnergy)
}

fn near(x: f64, y: f64, tolerance: f64) -> bool {
    (x / y - 1.0).abs() < tolerance
}

/// PEM against the FE table (default settings) on the o = 0 diagonal, m/N:
///
/// | roll | pinion PEM / FE | gear PEM / FE |
/// |---|---|---|
/// | TIF | 6.83e-10 / 6.18e-10 (1.106) | 1.002e-9 / 9.51e-10 (1.054) |
/// | operating pitch point | 1.283e-9 / 1.174e-9 (1.093) | 1.593e-9 / 1.522e-9 (1.047) |
/// | tip | 2.91e-9 / 2.68e-9 (1.087) | 3.18e-9 / 2.98e-9 (1.068) |
///
/// Two models of the same plane-strain body: the beam misses the 2D stress field of a stubby
/// tooth and Sainsot's fitted ring formula (68 % and 76 % of the PEM pitch-point value) stands in
/// for the FE's disc, whose torsion between bore and rim it approximates. The foundation's modulus
/// convention alone is worth 7–9 % of the total (see `fe::potential_energy`), so the models are
/// held to 15 % of each other at every roll, and the measured ratios to ±0.02 so that a change of
/// either model shows (leaving out the foundation, plane stress in the beam or a shear factor
/// of 1 each fail this test).
#[test]
fn pem_is_within_15_percent_of_the_fe_along_the_flank() {
    let pair = paper_pair();
    let fe = paper_tables(ComplianceModel::FiniteElement);
    let pem = pem_tables();
    let measured = [[1.106, 1.093, 1.087], [1.054, 1.047, 1.068]];
    for i in 0..2 {
        let c = &pem[i];
        assert_eq!(c.rolls, fe[i].rolls);
        assert_eq!(c.depths, fe[i].depths);
        let rolls = [c.rolls[0], pair.operating_pitch_roll(i), c.rolls[c.n() - 1]];
        for (&roll, &expected) in rolls.iter().zip(&measured[i]) {
            let (a, b) = (pem[i].at(0, roll, roll), fe[i].at(0, roll, roll));
            let ratio = a / b;
            eprintln!("gear {i} at roll {roll:.4}: PEM {a:.4e} FE {b:.4e} m/N, PEM/FE {ratio:.3}");
            assert!((ratio - 1.0).abs() < 0.15, "gear {i} roll {roll}: {ratio}");
            assert!(
                (ratio - expected).abs() < 0.02,
                "gear {i} roll {roll}: {ratio}"
            );
        }
    }
}

/// Case A (no modification) at 470 N m with the PEM tables, against the FE's (paper_tests.rs):
///
/// | 470 N m, case A | PEM | FE |
/// |---|---|---|
/// | k0 | 3.651e8 N/m | 3.29e8 N/m |
/// | single-contact STE | 43.3–44.2 µm | 41.0–41.9 µm |
/// | double-contact STE | 25.7–26.0 µm | 31.3–31.5 µm |
/// | STE peak-to-peak | 18.49 µm | 10.60 µm |
/// | mean of STE harmonics 1–7 | 2.379 µm | 1.504 µm |
///
/// The PEM pair is about 5 % softer in single contact, but with independent teeth a second pair
/// halves the load on each tooth without loading its neighbour through the rim: single/double
/// = 1.69 against the FE's 1.31 (not 2: the local term's compliance rises as the load per tooth
/// halves). The unmodified STE swings 1.7 times as much as with the FE tables.
#[test]
fn pem_case_a_at_470_nm_has_a_deep_double_contact_dip() {
    let pair = paper_pair();
    let r = evaluator(&pair)
        .evaluate(
            [&FlankProfile::involute(), &FlankProfile::involute()],
            470.0,
        )
        .unwrap();
    let (mut single, mut double) = (Vec::new(), Vec::new());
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
    }
    let range = |v: &[f64]| {
        let lo = v.iter().cloned().fold(f64::INFINITY, f64::min);
        (lo, v.iter().cloned().fold(lo, f64::max))
    };
    let ((s0, s1), (d0, d1)) = (range(&single), range(&double));
    let mh = mean_harmonic(&r);
    eprintln!(
        "PEM case A at 470 N m: k0 {:.4e} N/m, single {s0:.2}–{s1:.2} µm ({} positions), double {d0:.2}–{d1:.2} µm ({}), pp {:.3} µm, mean harmonic {mh:.4} µm",
        r.k0_n_per_m,
        single.len(),
        double.len(),
        r.peak_to_peak_um
    );
    assert_eq!(double.len(), 5);
    assert!(single.len() >= 5);
    // The numbers of the table above, to 3 % (k0 to 1 %).
    assert!(near(r.k0_n_per_m, 3.651e8, 0.01), "k0 {:e}", r.k0_n_per_m);
    assert!(
        near(s0, 43.3, 0.03) && near(s1, 44.2, 0.03),
        "single {single:?}"
    );
    assert!(
        near(d0, 25.7, 0.03) && near(d1, 26.0, 0.03),
        "double {double:?}"
    );
    assert!(near(r.peak_to_peak_um, 18.49, 0.03) && near(mh, 2.379, 0.03));
    // Independent teeth: a much deeper dip than the FE's single/double ratio of 1.31.
    assert!(s0 > 1.6 * d1, "single {single:?} vs double {double:?}");
}

/// Table 4's case D against case A with the PEM tables (FE values from paper_tests.rs):
///
/// | torque | A pp | D pp | A mean harm. 1–7 | D mean harm. 1–7 | FE: Δ pp, Δ harm. |
/// |---|---|---|---|---|---|
/// | 470 N m | 18.49 µm | 13.09 µm (−29 %) | 2.380 µm | 1.583 µm (−34 %) | −36 %, −43 % |
/// | 310.2 N m | 12.43 µm | 7.30 µm (−41 %) | 1.667 µm | 1.008 µm (−40 %) | −52 %, −58 % |
/// | 155.1 N m | 6.65 µm | 2.14 µm (−68 %) | 1.065 µm | 0.250 µm (−77 %) | −23 %, −35 % |
///
/// With the gap taken where the modified flanks are closest, the paper's relief lowers the STE
/// variation at every load on both stiffness models. Uncoupled teeth dip deeper in double
/// contact (25.7 µm against the FE's 31.3 µm at 470 N m, single contact 43.3 µm against 41.0 µm),
/// so at the design load the same relief leaves more of the dip (−29 % against the FE's −36 %)
/// and at a third of the load it fits better (−68 % against −23 %). Taking the relief at the
/// conjugate point as the gap had made this relief look right only on uncoupled teeth (−59 % on
/// PEM, −16 % on FE at 470 N m): that was the gap model, not the coupling.
#[test]
fn pem_case_d_relief_lowers_the_ste_variation_at_every_load() {
    let pair = paper_pair();
    let ev = evaluator(&pair);
    let [pinion, gear] = table_4_case_d(&pair);
    let involute = FlankProfile::involute();
    // (torque, A pp, D pp, A mean harmonic, D mean harmonic) measured, µm.
    let table = [
        (470.0, 18.49, 13.09, 2.380, 1.583),
        (310.2, 12.43, 7.30, 1.667, 1.008),
        (155.1, 6.65, 2.14, 1.065, 0.250),
    ];
    for (torque, a_pp, d_pp, a_mh, d_mh) in table {
        let a = ev.evaluate([&involute, &involute], torque).unwrap();
        let d = ev.evaluate([&pinion, &gear], torque).unwrap();
        let (ma, md) = (mean_harmonic(&a), mean_harmonic(&d));
        eprintln!(
            "PEM {torque} N m: case A pp {:.3} µm, mean harmonic {ma:.4} µm; case D pp {:.3} µm, {md:.4} µm; D STE {:?}",
            a.peak_to_peak_um,
            d.peak_to_peak_um,
            d.ste_um
                .iter()
                .map(|x| (x * 100.0).round() / 100.0)
                .collect::<Vec<_>>()
        );
        assert!(near(a.peak_to_peak_um, a_pp, 0.03), "{torque}: A pp");
        assert!(near(d.peak_to_peak_um, d_pp, 0.03), "{torque}: D pp");
        assert!(
            near(ma, a_mh, 0.03) && near(md, d_mh, 0.03),
            "{torque}: harmonics"
        );
        assert!(d.peak_to_peak_um < 0.75 * a.peak_to_peak_um && md < 0.7 * ma);
    }
}
