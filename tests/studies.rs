//! Study files written as changes to another (`extends`).

use spurlab::fe::ComplianceModel;

fn load(name: &str) -> spurlab::study::Study {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/studies/");
    spurlab::study::load(format!("{dir}{name}").as_ref()).unwrap()
}

/// Everything of a study but its name, title and source hash, as JSON.
fn content(study: &spurlab::study::Study) -> serde_json::Value {
    let mut v = serde_json::to_value(study).unwrap();
    let m = v.as_object_mut().unwrap();
    for key in ["name", "title", "source_hash"] {
        m.remove(key);
    }
    v
}

#[test]
fn paper_pem_is_the_paper_study_with_uncoupled_teeth() {
    let (paper, mut pem) = (load("paper.yaml"), load("paper-pem.yaml"));
    assert_eq!(paper.ste.fe.model, ComplianceModel::FiniteElement);
    assert_eq!(pem.ste.fe.model, ComplianceModel::PotentialEnergy);
    assert_eq!(pem.name, "paper-pem");
    // Each study's reference is the other's main model.
    assert_eq!(
        paper.ste.reference.map(|r| r.model),
        Some(ComplianceModel::PotentialEnergy)
    );
    assert_eq!(
        pem.ste.reference.map(|r| r.model),
        Some(ComplianceModel::FiniteElement)
    );
    std::mem::swap(&mut pem.ste.fe, pem.ste.reference.as_mut().unwrap());
    // Without case D_stress, whose constraint is on the FE root stress.
    assert!(pem.case("D_stress").is_none());
    let mut paper = paper;
    paper.cases.retain(|c| c.name != "D_stress");
    assert_eq!(content(&pem), content(&paper));
}
