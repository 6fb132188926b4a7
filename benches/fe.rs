//! FE setup of the paper's pair: mesh, assembly, condensation, one sparse Cholesky per gear and
//! the solve of every flank load (60 points), both gears in parallel; the potential-energy
//! tables that replace it in `ste.compliance: potential_energy`; and the 5- and 7-tooth sectors
//! that high-contact-ratio pairs need (`studies/nasa-hcr.yaml`, whose default is 5).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use spurlab::fe::{ComplianceModel, FeSettings, MeshLevel, gear_compliance, pair_compliance};
use spurlab::gear::Pair;

/// The pair of `studies/<name>`.
fn study_pair(name: &str) -> Pair {
    let path = format!("{}/studies/{name}", env!("CARGO_MANIFEST_DIR"));
    spurlab::study::load(path.as_ref())
        .expect("the study is valid")
        .pair
}

/// The paper's pair, from `studies/paper.yaml`.
fn paper_pair() -> Pair {
    study_pair("paper.yaml")
}

fn fe_setup(c: &mut Criterion) {
    let pair = paper_pair();
    for level in [MeshLevel::Coarse, MeshLevel::Default, MeshLevel::Fine] {
        let settings = FeSettings {
            level,
            ..FeSettings::default()
        };
        for (name, gear) in ["pinion", "gear"].iter().zip(&pair.gears) {
            let (_, stats) = gear_compliance(gear, &settings).expect("FE solves");
            eprintln!("{level:?} {name}: {stats:?}");
        }
    }
    let mut group = c.benchmark_group("fe");
    group.sample_size(10);
    for level in [MeshLevel::Default, MeshLevel::Fine] {
        let settings = FeSettings {
            level,
            ..FeSettings::default()
        };
        group.bench_function(format!("pair_compliance_{level:?}"), |b| {
            b.iter(|| pair_compliance(black_box(&pair), black_box(&settings)).expect("FE solves"))
        });
    }
    let pem = FeSettings {
        model: ComplianceModel::PotentialEnergy,
        ..FeSettings::default()
    };
    group.bench_function("pair_compliance_potential_energy", |b| {
        b.iter(|| pair_compliance(black_box(&pair), black_box(&pem)).expect("PEM tables"))
    });
    // Larger sectors on the paper's pair (28/43 teeth) and on the high-contact-ratio pair
    // (28/28), default mesh.
    let hcr = study_pair("nasa-hcr.yaml");
    for teeth in [5, 7] {
        let settings = FeSettings {
            sector_teeth: teeth,
            ..FeSettings::default()
        };
        for (name, p) in [("paper", &pair), ("nasa_hcr", &hcr)] {
            group.bench_function(format!("pair_compliance_{name}_{teeth}_teeth"), |b| {
                b.iter(|| pair_compliance(black_box(p), black_box(&settings)).expect("FE solves"))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, fe_setup);
criterion_main!(benches);
