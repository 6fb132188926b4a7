//! The flank of one gear as the contact analysis sees it: material removed normal to the flank
//! as a function of the roll angle, the same on every tooth.
//!
//! removed(ε) = relief(ε) + deviation(ε), with the linear tip/root [`Relief`] of the paper's
//! section 3 and an optional [`ProfileDeviation`] (a manufacturing error, the same on every tooth;
//! the tolerance stage draws them). Removed material is a separation along the line of action at
//! the contact.

use serde::{Deserialize, Serialize};

use crate::gear::{ProfileDeviation, Relief};

/// Modifications and errors of one gear's loaded flank.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlankProfile {
    pub relief: Relief,
    pub deviation: Option<ProfileDeviation>,
}

impl FlankProfile {
    /// A relieved flank without deviation.
    pub fn relieved(relief: Relief) -> Self {
        Self {
            relief,
            deviation: None,
        }
    }

    /// A pure involute (no relief, no deviation).
    pub fn involute() -> Self {
        Self::relieved(Relief::none(0.0, 0.0))
    }

    /// Material removed (m) at `roll`.
    pub fn removed_at(&self, roll: f64) -> f64 {
        self.relief.at(roll) + self.deviation.as_ref().map_or(0.0, |d| d.at(roll))
    }

    /// A lower bound (m, ≤ 0) of the material removed anywhere: relief is never negative and a
    /// PCHIP deviation never leaves the range of its nodes.
    pub fn least_removed(&self) -> f64 {
        self.deviation
            .as_ref()
            .map_or(0.0, |d| d.values.iter().cloned().fold(0.0, f64::min))
    }

    /// d(removed)/d(roll) (m/rad) at `roll` by a central difference of step 1e-7 rad: at a kink
    /// of the relief, the mean of the two one-sided slopes.
    pub fn removed_slope_at(&self, roll: f64) -> f64 {
        const H: f64 = 1e-7;
        (self.removed_at(roll + H) - self.removed_at(roll - H)) / (2.0 * H)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gear::ReliefShape;

    #[test]
    fn profile_adds_relief_and_deviation() {
        let relief = Relief {
            tip_start_roll: 0.5,
            tip_end_roll: 0.6,
            tip_magnitude: 20e-6,
            root_start_roll: 0.3,
            root_end_roll: 0.2,
            root_magnitude: 0.0,
            tip_shape: ReliefShape::Linear,
            root_shape: ReliefShape::Linear,
        };
        let p = FlankProfile {
            relief,
            deviation: Some(ProfileDeviation::new(vec![0.0, 1.0], vec![1e-6, 1e-6])),
        };
        assert!((p.removed_at(0.55) - 11e-6).abs() < 1e-18);
        assert_eq!(FlankProfile::involute().removed_at(0.55), 0.0);
    }
}
