//! Bad input that only the contact geometry shows: a fixed modification that leaves a mesh
//! position without any pair within the contact search distance. Found before anything runs, and
//! reported as bad input (exit status 2) with the case and the position, never as a NaN later.

use crate::contact::MeshPositions;
use crate::error::{Error, Result};
use crate::study::{Case, CaseProfile, Study};

use super::engine::{contact_options, profiles};

/// The fixed relief of `case`, followed through `from_case` to a fixed or unmodified case;
/// None where it comes from an optimization.
fn fixed_relief(study: &Study, case: &Case) -> Option<[crate::gear::Relief; 2]> {
    let mut case = case;
    loop {
        match &case.profile {
            CaseProfile::Unmodified => return Some(study.relief_box.unmodified()),
            CaseProfile::Fixed(r) => return Some(*r),
            CaseProfile::FromCase(other) => case = study.case(other)?,
            CaseProfile::Optimize { .. } => return None,
        }
    }
}

/// Checks the fixed modifications of the named cases (all when `cases` is None).
pub fn check_contact(study: &Study, cases: Option<&[String]>) -> Result<()> {
    let mesh = MeshPositions::new(&study.pair, &contact_options(study))
        .map_err(|e| Error::Usage(format!("contact analysis: {e}")))?;
    for case in &study.cases {
        if cases.is_some_and(|names| !names.contains(&case.name)) {
            continue;
        }
        let Some(relief) = fixed_relief(study, case) else {
            continue;
        };
        let [p, g] = profiles(&relief);
        mesh.check([&p, &g])
            .map_err(|e| Error::Usage(format!("cases.{}.modifications: {e}", case.name)))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_study_leaves_contact_at_every_position() {
        let study = crate::study::load(
            concat!(env!("CARGO_MANIFEST_DIR"), "/studies/paper-quick.yaml").as_ref(),
        )
        .unwrap();
        check_contact(&study, None).unwrap();
    }
}
