//! Beyond the paper: the constrained optimum beside the unconstrained one. For every optimized
//! case with constraints, its objective against the same objective's unconstrained optimum and
//! the unmodified case, each bound's value against its limit per load and gear, which bounds are
//! active, and a warning where no design of the first generation was feasible. Every number is
//! read from the case's `optimization` in results.json ([`crate::run`]'s constraints).

use crate::report::{Section, Table};
use crate::results::{InfeasibleDesign, Optimization};

use super::doc::{Doc, sig};
use super::optimization::objective_unit;

/// The constrained cases' text and table, appended to `s`.
pub(super) fn part(doc: &Doc, mut s: Section) -> Section {
    for case in doc.cases() {
        let Some(o) = case
            .result
            .optimization
            .as_ref()
            .filter(|o| !o.constraints.is_empty())
        else {
            continue;
        };
        s = s.text(summary(doc, &case.name, o));
        if let Some(first) = &o.first_generation_infeasible {
            s = s.text(warning(&case.name, first));
        }
        s = s.table(bounds_table(doc, &case.name, o));
    }
    s
}

/// "+3.4 %": the change of `a` against `b`.
fn percent(a: f64, b: f64) -> String {
    format!("{:+.1} %", 100.0 * (a - b) / b)
}

fn summary(doc: &Doc, name: &str, o: &Optimization) -> String {
    let unit = objective_unit(doc, &o.objective);
    let with_unit = |v: f64| format!("{} {unit}", sig(v, 4)).trim_end().to_string();
    let title = doc
        .study
        .objectives
        .get(&o.objective)
        .map_or(o.objective.clone(), |t| t.title.clone());
    let value = o.best_objective;
    // The same objective optimized without constraints over the whole box.
    let free = doc.cases().find(|c| {
        c.result.optimization.as_ref().is_some_and(|p| {
            p.objective == o.objective
                && p.constraints.is_empty()
                && doc
                    .study
                    .case(&c.name)
                    .is_some_and(|k| k.profile.optimization_qualifiers().is_empty())
        })
    });
    let mut against = Vec::new();
    if let Some(f) =
        free.and_then(|f| Some((f.name.as_str(), f.result.objectives.get(&o.objective)?)))
    {
        against.push(format!(
            "{} for {} without constraints ({})",
            with_unit(*f.1),
            f.0,
            percent(value, *f.1)
        ));
    }
    if let Some(a) = doc.unmodified()
        && let Some(v) = a.result.objectives.get(&o.objective)
    {
        against.push(format!(
            "{} for the unmodified {} ({})",
            with_unit(*v),
            a.name,
            percent(value, *v)
        ));
    }
    let active: Vec<String> = o
        .constraints
        .iter()
        .filter(|b| b.active)
        .map(|b| match &b.gear {
            Some(g) => format!("the {g} at {}", doc.load_label(&b.load)),
            None => doc.load_label(&b.load),
        })
        .collect();
    let satisfied = o.constraints.iter().filter(|b| b.satisfied).count();
    format!(
        "Case {name} optimizes the {title} under {n} bounds, one per load (and gear for the root \
         stress), handled by \
         Deb's feasibility rules in every optimizer (a feasible design beats an infeasible one, \
         of two infeasible ones the smaller total violation wins, of two feasible ones the \
         smaller objective). Its optimum reaches {}{}. It satisfies {satisfied} of the {n} \
         bounds; {} of them are active (within 1 % of the limit){}.",
        with_unit(value),
        if against.is_empty() {
            String::new()
        } else {
            format!(", against {}", against.join(" and "))
        },
        active.len(),
        if active.is_empty() {
            String::new()
        } else {
            format!(": {}", active.join("; "))
        },
        n = o.constraints.len(),
    )
}

fn warning(name: &str, first: &InfeasibleDesign) -> String {
    let d = &first.design;
    let um = |mm: f64| sig(1e3 * mm, 3);
    format!(
        "Warning: no design of case {name}'s first generation satisfied its constraints. The \
         least violating (total violation {}) had tip relief {} µm from {}° on the pinion and {} \
         µm from {}° on the gear, root relief {} µm and {} µm, objective {}.",
        sig(first.violation, 3),
        um(d.pinion.tip_magnitude_mm),
        sig(d.pinion.tip_start_roll_deg, 4),
        um(d.gear.tip_magnitude_mm),
        sig(d.gear.tip_start_roll_deg, 4),
        um(d.pinion.root_magnitude_mm),
        um(d.gear.root_magnitude_mm),
        sig(first.objective, 4),
    )
}

fn bounds_table(doc: &Doc, name: &str, o: &Optimization) -> Table {
    let mut t = Table::new(
        doc.id(&["constraints", name]),
        format!("The constraints of case {name} at its optimum"),
        vec![
            "measure".into(),
            "load".into(),
            "gear".into(),
            "limit".into(),
            "value".into(),
            "value / limit".into(),
            "active".into(),
        ],
    );
    for b in &o.constraints {
        let limit = match &b.limit_from {
            Some(case) => format!("{} (case {case})", sig(b.limit, 4)),
            None => sig(b.limit, 4),
        };
        t = t.row(vec![
            b.measure.replace('_', " "),
            doc.load_label(&b.load),
            b.gear.clone().unwrap_or_default(),
            limit,
            sig(b.value, 4),
            format!("{:.4}", b.value / b.limit),
            if b.active { "yes" } else { "no" }.into(),
        ]);
    }
    t.note("Stresses in MPa, STE measures in µm. Active: the value lies within 1 % of the limit or beyond it.")
}
