//! The constraints of a case's optimization as the optimizer sees them, and their values at the
//! optimum for results.json.
//!
//! Each [`Constraint`] of a case expands to one bound per load of the case (and, for the root
//! stress, per gear): `value_j(x) ≤ limit_j`, the limit a number or the limit case's own value
//! at the same load and gear. The optimizer gets the dimensionless `g_j = value_j / limit_j − 1`
//! (feasible where ≤ 0), so that violations of different measures add in Deb's rules
//! ([`crate::optimize::feasibility`]).
//!
//! A bound is *active* at the optimum where its value lies within [`ACTIVE_FRACTION`] of its
//! limit: the optimum leans on it, and relaxing it would likely move the optimum.

use crate::results::ConstraintValue;
use crate::study::{Case, CaseProfile, Constraint, Limit, ObjectiveKind};

use super::design::Design;
use super::engine::Engine;

/// A bound is active where `value ≥ (1 − ACTIVE_FRACTION) limit`.
pub const ACTIVE_FRACTION: f64 = 0.01;

/// One bound `value ≤ limit` of a constraint at one load (and gear).
#[derive(Debug, Clone, PartialEq)]
pub struct Bound {
    pub measure: ObjectiveKind,
    /// Index into the study's loads.
    pub load: usize,
    /// 0 the pinion, 1 the gear, for the root stress; `None` otherwise.
    pub gear: Option<usize>,
    /// In the measure's unit.
    pub limit: f64,
    /// The case the limit is taken from, if any.
    pub from_case: Option<String>,
}

/// The constraints of `case` (none unless it is optimized with some).
pub fn of(case: &Case) -> &[Constraint] {
    match &case.profile {
        CaseProfile::Optimize { constraints, .. } => constraints,
        _ => &[],
    }
}

/// The bounds of `case`'s constraints, in constraint, load, gear order; `design_of(name)` gives
/// the design of a limit case.
pub fn bounds(
    engine: &Engine,
    case: &Case,
    mut design_of: impl FnMut(&str) -> crate::error::Result<Design>,
) -> crate::error::Result<Vec<Bound>> {
    let mut out = Vec::new();
    for constraint in of(case) {
        let reference = match &constraint.limit {
            Limit::Case(name) => Some((name, design_of(name)?)),
            Limit::Value(_) => None,
        };
        for &load in &case.loads {
            let limits = match (&reference, &constraint.limit) {
                (Some((name, design)), _) => engine
                    .measure_at(constraint.measure, design, load)
                    .map_err(|e| crate::error::Error::Stage {
                        stage: "optimize",
                        message: format!(
                            "case {}: constraint limit from case {name}: {e}",
                            case.name
                        ),
                    })?,
                (None, Limit::Value(v)) => vec![*v; gears(constraint.measure)],
                (None, Limit::Case(_)) => unreachable!("a case limit has its design"),
            };
            for (gear, limit) in limits.into_iter().enumerate() {
                out.push(Bound {
                    measure: constraint.measure,
                    load,
                    gear: (constraint.measure == ObjectiveKind::RootStressMax).then_some(gear),
                    limit,
                    from_case: reference.as_ref().map(|(n, _)| n.to_string()),
                });
            }
        }
    }
    Ok(out)
}

/// Values the measure has per load: one per gear for the root stress, else one.
fn gears(measure: ObjectiveKind) -> usize {
    if measure == ObjectiveKind::RootStressMax {
        2
    } else {
        1
    }
}

/// The value of every bound's measure at `design`, in `bounds`' order.
pub fn values(engine: &Engine, bounds: &[Bound], design: &Design) -> Result<Vec<f64>, String> {
    let mut out = Vec::with_capacity(bounds.len());
    let mut last: Option<(ObjectiveKind, usize, Vec<f64>)> = None;
    for b in bounds {
        let reuse = last
            .as_ref()
            .is_some_and(|(m, l, _)| *m == b.measure && *l == b.load);
        if !reuse {
            last = Some((
                b.measure,
                b.load,
                engine.measure_at(b.measure, design, b.load)?,
            ));
        }
        let (_, _, measured) = last.as_ref().expect("measured above");
        out.push(measured[b.gear.unwrap_or(0)]);
    }
    Ok(out)
}

/// `g_j = value_j / limit_j − 1` of every bound (feasible where ≤ 0).
pub fn normalized(bounds: &[Bound], values: &[f64]) -> Vec<f64> {
    bounds
        .iter()
        .zip(values)
        .map(|(b, v)| v / b.limit - 1.0)
        .collect()
}

/// The bounds with their values at the optimum, as results.json records them.
pub fn record(engine: &Engine, bounds: &[Bound], values: &[f64]) -> Vec<ConstraintValue> {
    bounds
        .iter()
        .zip(values)
        .map(|(b, &value)| ConstraintValue {
            measure: b.measure.key().to_string(),
            load: engine.study.loads[b.load].name.clone(),
            gear: b.gear.map(|g| ["pinion", "gear"][g].to_string()),
            limit: b.limit,
            limit_from: b.from_case.clone(),
            value,
            satisfied: value <= b.limit,
            active: value >= (1.0 - ACTIVE_FRACTION) * b.limit,
        })
        .collect()
}
