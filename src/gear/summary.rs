//! The pair's derived geometry in the paper's units (mm, deg): what `spurlab geometry` prints
//! and what the report's Table 2 shows beside the paper's values.

use serde::Serialize;

use super::pair::Pair;

/// Roll angles (deg) of the landmarks of one flank.
#[derive(Debug, Clone, Serialize)]
pub struct RollAngles {
    pub tip: f64,
    pub operating_pitch: f64,
    pub sap: f64,
    pub tif: f64,
}

/// One gear's derived values.
#[derive(Debug, Clone, Serialize)]
pub struct GearSummary {
    pub teeth: u32,
    pub reference_radius_mm: f64,
    pub base_radius_mm: f64,
    pub operating_pitch_radius_mm: f64,
    pub tip_radius_mm: f64,
    pub root_radius_mm: f64,
    pub tif_radius_mm: f64,
    pub sap_radius_mm: f64,
    pub profile_shift_coefficient: f64,
    pub cutter_addendum_mm: f64,
    pub cutter_addendum_modules: f64,
    /// Arc thickness on the reference ("theoretical pitch") circle, as in Table 2.
    pub tooth_thickness_mm: f64,
    pub operating_thickness_mm: f64,
    pub tip_thickness_mm: f64,
    /// Clearance between this gear's tip circle and the mate's root circle.
    pub tip_clearance_mm: f64,
    pub roll_angle_deg: RollAngles,
}

/// The pair's derived values.
#[derive(Debug, Clone, Serialize)]
pub struct PairValues {
    pub center_distance_mm: f64,
    pub zero_backlash_center_distance_mm: f64,
    pub operating_pressure_angle_deg: f64,
    pub transmission_ratio: f64,
    pub contact_ratio: f64,
    pub base_pitch_mm: f64,
    pub line_of_action_mm: f64,
    pub path_of_contact_mm: f64,
    pub backlash_mm: f64,
    pub backlash_loa_mm: f64,
    pub backside_phase_rad: f64,
    pub equivalent_mass_kg: f64,
}

/// Everything `spurlab geometry --json` prints.
#[derive(Debug, Clone, Serialize)]
pub struct PairSummary {
    pub pair: PairValues,
    pub pinion: GearSummary,
    pub gear: GearSummary,
}

impl PairSummary {
    pub fn new(p: &Pair) -> Self {
        let mm = 1e3;
        let gear = |i: usize| {
            let g = &p.gears[i];
            GearSummary {
                teeth: g.teeth(),
                reference_radius_mm: g.reference_radius * mm,
                base_radius_mm: g.base_radius * mm,
                operating_pitch_radius_mm: p.operating_pitch_radius[i] * mm,
                tip_radius_mm: g.tip_radius() * mm,
                root_radius_mm: g.root_radius() * mm,
                tif_radius_mm: g.tif_radius * mm,
                sap_radius_mm: p.sap_radius[i] * mm,
                profile_shift_coefficient: g.shift_coefficient,
                cutter_addendum_mm: g.cutter_addendum * mm,
                cutter_addendum_modules: g.cutter_addendum / g.data.module,
                tooth_thickness_mm: g.thickness_at(g.reference_radius) * mm,
                operating_thickness_mm: p.operating_thickness[i] * mm,
                tip_thickness_mm: g.thickness_at(g.tip_radius()) * mm,
                tip_clearance_mm: p.tip_clearance[i] * mm,
                roll_angle_deg: RollAngles {
                    tip: p.tip_roll(i).to_degrees(),
                    operating_pitch: p.operating_pitch_roll(i).to_degrees(),
                    sap: p.sap_roll(i).to_degrees(),
                    tif: p.tif_roll(i).to_degrees(),
                },
            }
        };
        Self {
            pair: PairValues {
                center_distance_mm: p.center_distance * mm,
                zero_backlash_center_distance_mm: p.zero_backlash_center_distance * mm,
                operating_pressure_angle_deg: p.operating_pressure_angle.to_degrees(),
                transmission_ratio: p.transmission_ratio,
                contact_ratio: p.contact_ratio,
                base_pitch_mm: p.base_pitch * mm,
                line_of_action_mm: p.line_of_action * mm,
                path_of_contact_mm: (p.contact_end - p.contact_start) * mm,
                backlash_mm: p.backlash * mm,
                backlash_loa_mm: p.backlash_loa * mm,
                backside_phase_rad: p.backside_phase,
                equivalent_mass_kg: p.equivalent_mass,
            },
            pinion: gear(0),
            gear: gear(1),
        }
    }
}
