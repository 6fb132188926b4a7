//! Manufacturing tolerances (the paper's section 4.4): the k-chart, random profiles inside it,
//! the Monte-Carlo of a design under them (case F), and robust objectives, the quantile of an
//! objective over tolerance samples (case G).

mod kchart;
mod montecarlo;
pub mod robust;

pub use kchart::{DrawnTilt, GearBand, KChart, StandardDraw, Zone};
pub use montecarlo::{
    BandZone, DrawnProfile, MonteCarlo, MonteCarloResult, Sample, SampleFailure, SampleMeasures,
    SampleOutcome, perturbed_mesh,
};
