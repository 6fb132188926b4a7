//! The face width in a run: a design's lead and a load's misalignment reach the slice model,
//! an objective over misalignments is the mean of the slice model's separate evaluations, and
//! a straight, aligned design stays on the plane model, bit for bit.

use spurlab::contact::{FaceAlignment, FaceCoupling};
use spurlab::fe::ComplianceCache;
use spurlab::run::{Design, Engine, profiles};
use spurlab::study::{CaseProfile, Load, Study};

fn quick() -> Study {
    spurlab::study::load(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/paper-quick.yaml").as_ref())
        .unwrap()
}

/// The paper's Table 4 case D relief with `crowning` (m) on the pinion.
fn crowned(study: &Study, crowning: f64) -> Design {
    let CaseProfile::Fixed(relief) = study.case("D_paper").unwrap().profile else {
        unreachable!("D_paper is fixed")
    };
    let mut leads = study.leads;
    leads[0].crowning = crowning;
    Design { relief, leads }
}

#[test]
fn an_objective_over_misalignments_is_the_mean_of_its_separate_slice_evaluations() {
    let study = quick();
    let compliance = ComplianceCache::new(None)
        .pair(&study.pair, &study.ste.fe)
        .unwrap();
    let engine = Engine::new(&study, &compliance).unwrap();
    let objective = &study.objectives["ste_h7_tilts"];
    let misalignments = objective.misalignments.clone().unwrap();
    let um: Vec<f64> = misalignments.iter().map(|m| m * 1e6).collect();
    assert!(
        um.iter()
            .zip([0.0, 10.0, 20.0])
            .all(|(a, b)| (a - b).abs() < 1e-9),
        "{um:?}"
    );
    for crowning in [0.0, 12e-6] {
        let design = crowned(&study, crowning);
        let value = engine.objective_of(objective, &design).unwrap();
        let [p, g] = profiles(&design.relief);
        let mut total = 0.0;
        for &l in &objective.loads {
            for &misalignment in &misalignments {
                let alignment = FaceAlignment {
                    leads: design.leads,
                    misalignment,
                };
                let r = engine
                    .face
                    .evaluate([&p, &g], &alignment, study.loads[l].torque)
                    .unwrap();
                let h = &r.ste.ste_harmonics[..objective.harmonics];
                assert_eq!(h[0].order, 1);
                total += h.iter().map(|h| h.amplitude_um).sum::<f64>() / h.len() as f64;
            }
        }
        let by_hand = total / (objective.loads.len() * misalignments.len()) as f64;
        assert!(
            (value - by_hand).abs() <= 1e-9 * by_hand,
            "crowning {crowning}: {value} against {by_hand}"
        );
    }
    // The tilt changes the objective: the misalignments are not ignored.
    let aligned = engine
        .objective_of(&study.objectives["ste_h7_loads"], &crowned(&study, 0.0))
        .unwrap();
    let tilted = engine
        .objective_of(objective, &crowned(&study, 0.0))
        .unwrap();
    assert!(
        (aligned - tilted).abs() > 1e-3 * aligned,
        "{aligned} {tilted}"
    );
}

#[test]
fn a_straight_aligned_design_stays_plane_a_misaligned_load_goes_across_the_face() {
    let study = quick();
    let compliance = ComplianceCache::new(None)
        .pair(&study.pair, &study.ste.fe)
        .unwrap();
    let engine = Engine::new(&study, &compliance).unwrap();
    let design = crowned(&study, 0.0);
    let load = study.loads[0].clone();
    assert_eq!(load.misalignment, 0.0);
    let (ste, face) = engine.design_ste(&design, &load).unwrap();
    assert!(face.is_none());
    assert_eq!(ste, engine.ste(&design.relief, load.torque).unwrap());
    let tilted = Load {
        misalignment: 20e-6,
        ..load
    };
    let (ste, face) = engine.design_ste(&design, &tilted).unwrap();
    let face = face.expect("a misaligned load is analysed across the face");
    assert_eq!(ste, face.ste);
    assert_eq!(face, engine.face_result(&design, &tilted).unwrap());
    assert_eq!(face.face_slices, study.ste.face.slices);
    assert!((face.tilt_um - 20.0).abs() < 1e-9);
    // The tilt closes the first end: the load piles up there.
    assert!(face.k_h_beta_max > 1.1, "{}", face.k_h_beta_max);
    let q = &face.line_load_n_per_mm[0];
    assert!(q[0] > q[q.len() - 1], "{q:?}");
}

/// `ste.face_coupling: {law: influence}` takes the module's default length and writes it into
/// the resolved study; a given length is taken as it stands.
#[test]
fn the_influence_coupling_takes_its_length_from_the_module_or_the_study() {
    let text = crate::util::paper_with(
        "  positions: 15",
        "  positions: 15\n  face_coupling: {law: influence}",
    );
    let path = crate::util::scratch_study("influence_default", &text);
    let (study, source) = spurlab::study::load_with_source(&path).unwrap();
    let module = study.pair.gears[0].data.module;
    assert_eq!(
        study.ste.face.coupling,
        FaceCoupling::Influence {
            length: spurlab::contact::INFLUENCE_LENGTH_PER_MODULE * module
        }
    );
    let resolved = serde_yaml::to_string(&source.resolved.ste.face_coupling).unwrap();
    assert!(resolved.contains("law: influence") && resolved.contains("length_mm: 4.05"));
    let given =
        spurlab::study::parse(&text.replace("{law: influence}", "{law: influence, length_mm: 5}"))
            .unwrap();
    assert_eq!(
        given.ste.face.coupling,
        FaceCoupling::Influence { length: 5e-3 }
    );
}
