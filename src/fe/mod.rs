//! Finite-element model of the gear teeth: mesh, elements, assembly, sparse solve and the flank
//! compliance tables the contact analysis reads.
//!
//! In: a [`crate::gear::Gear`] (or a [`crate::gear::Pair`]) and [`FeSettings`]. Out: one
//! [`GearCompliance`] per gear — the global (FE) flank compliance table plus the data of the
//! local contact term [`GearCompliance::local_deflection`] — via [`pair_compliance`], or cached by
//! content hash via [`ComplianceCache`].
//!
//! # Model
//! * **Domain**: the whole gear body, bore fixed (u = 0 on r = r_bore, the hub). The loaded tooth
//!   and `sector_teeth − 1` neighbours are modelled with their exact outline (involute, trochoid
//!   fillet, tip and root circles); the other pitches are a toothless ring down to the bore.
//!   Why not a cut sector: with its sides clamped, a 3-tooth sector is 30–50 % stiffer than the
//!   whole gear (the disc's torsion between bore and rim is missing), with free sides 5–50 times
//!   softer; neither converges quickly with the sector size. With the ring, 3 and 5 modelled
//!   teeth differ by 0.3–0.4 % and 3 teeth are within 1 % of the whole toothed gear (tests).
//! * **How many teeth**: the table of the loaded tooth holds the response of its neighbours up
//!   to ±(teeth − 1)/2, so every pair of simultaneously loaded teeth is coupled only when the
//!   model has 2⌈ε_L⌉ − 1 teeth, ε_L the load-extended contact ratio
//!   ([`crate::gear::LoadedContact::sector_teeth`]): 3 for the paper's pair (ε_L = 1.63), 5 for
//!   ε_L up to 3. A study takes that by default; with 3 teeth a pair of ε = 2.3 comes out 20 %
//!   too high in STE peak-to-peak, with 5 and 7 the STE agrees to 0.1 % for ε from 1.29 to 2.52
//!   (`tests/any_pair.rs`).
//! * **Face widths and materials**: each gear is modelled with its own E and ν, loaded over the
//!   pair's common face width ([`crate::gear::Pair::loaded_gear`]); the local contact term uses
//!   both materials (E*).
//! * **Elements**: 9-node Lagrange quadrilaterals (the mapped mesh of `sector.rs`, graded toward the
//!   flank), plane strain (`material.rs` says why), thickness = face width so loads are total
//!   forces in N; 3 × 3 Gauss. K u = f assembled as lower-triangle triplets, Dirichlet conditions
//!   by condensation, one sparse Cholesky (faer, AMD ordering) per gear, all flank loads solved
//!   as one block.
//! * **Compliance**: a unit force along the flank normal (the line of action) at each of
//!   `flank_points` points from the TIF to the tip of the loaded flank; response along the flank
//!   normals of the same flank (at depth, see [`GearCompliance`] for the global/local split) and
//!   of the neighbours' flanks. The local Hertzian approach is added by the contact analysis at
//!   the actual load: [`GearCompliance::local_deflection`] with [`hertz_half_width`].
//!
//! Measured (tests and `benches/fe.rs`): Default → Fine changes the table by < 0.05 %; the
//! paper's pinion has about 1.2e-9 m/N and the gear 1.5e-9 m/N at the operating pitch point,
//! giving with both local terms a single-pair stiffness of 14.5 N/(mm µm) at 470 N m
//! (ISO 6336-1: c' ≈ 14.3, c_th' ≈ 20.5).
//!
//! # References
//! [1] O. C. Zienkiewicz, R. L. Taylor, *The Finite Element Method*, vol. 1, 6th ed., 2005.
//! [2] C. Weber, K. Banaschek, *Formänderung und Profilrücknahme bei gerad- und schrägverzahnten
//! Rädern*, Vieweg 1955 (tooth deflection split; contact flattening to the tooth center line).
//! [3] K. L. Johnson, *Contact Mechanics*, Cambridge 1985, §4.2 (line contact).
//! [4] ISO 6336-1:2019, §9 (tooth stiffness, method B), for the plausibility check.

mod assembly;
mod cache;
mod compliance;
mod element;
mod hertz;
mod material;
mod mesh;
mod model;
mod potential_energy;
mod root_stress;
mod sector;
mod solve;
#[cfg(test)]
mod test_models;

pub use cache::{
    CacheSource, CacheUsage, ComplianceCache, SCHEMA_VERSION, cache_key, default_cache_dir,
};
pub use compliance::GearCompliance;
pub use hertz::{contact_modulus, hertz_half_width, weber_approach};
pub use mesh::Mesh;
pub use model::{
    ComplianceModel, FeSettings, FeStats, flank_compliance, flank_sample, flank_tables,
    gear_compliance, gear_tables, pair_compliance,
};
pub use potential_energy::potential_energy_compliance;
pub use root_stress::{FilletPeak, PeakScratch, RootStressTable, max_principal};
pub use sector::{MeshLevel, SectorMesh, sector_mesh};

/// Where the FE stage failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FeError {
    #[error("{which}: {source}")]
    InGear {
        which: &'static str,
        #[source]
        source: Box<FeError>,
    },
    #[error("FE settings: {0}")]
    Settings(String),
    #[error("mesh: {0}")]
    Mesh(String),
    #[error("element {element} has a non-positive Jacobian (inverted or degenerate)")]
    InvertedElement { element: usize },
    #[error("the system has no free degree of freedom")]
    NoFreeDofs,
    #[error(
        "sparse Cholesky: non-positive pivot at (permuted) index {index}: the stiffness matrix is not positive definite (a rigid-body mode is not suppressed)"
    )]
    NonPositivePivot { index: usize },
    #[error("sparse matrix: {0}")]
    Sparse(String),
    #[error("the solution of load case {load} is not finite (dof {dof})")]
    NonFiniteSolution { load: usize, dof: usize },
}
