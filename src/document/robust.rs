//! Part of section 6: each robust design (optimized for a quantile over tolerance samples, the
//! study's case G) against the nominal optimum of the same measure (case D, whose Monte-Carlo is
//! case F), both on their own independent Monte-Carlo: the bands of both, the P10/P50/P90 of the
//! speed-averaged RMS and of the static measure, the relief, and whether the robust design's P90
//! is lower, with the reason when it is not.

use crate::gear::Relief;
use crate::report::{Axis, Band, Figure, Section, Table};
use crate::results::CaseRun;
use crate::study::CaseProfile;
use crate::tolerance::MonteCarloResult;

use super::doc::design_of;
use super::doc::{Doc, finite_points, sig};
use super::plots::{curve, speed_axis};

/// Appends the comparison of every robust design that has a nominal counterpart.
pub(super) fn part(doc: &Doc, mut s: Section, runs: &[(&CaseRun, &MonteCarloResult)]) -> Section {
    for pair in robust_pairs(doc, runs) {
        s = robust_against_nominal(doc, s, &pair);
    }
    s
}

/// Whether the Monte-Carlo case `case` is of a design optimized for a robust objective (a
/// quantile over tolerance samples).
pub(super) fn is_robust(doc: &Doc, case: &CaseRun) -> bool {
    match doc.study.case(design_of(doc, case)).map(|c| &c.profile) {
        Some(CaseProfile::Optimize { objective, .. }) => doc
            .study
            .objectives
            .get(objective)
            .is_some_and(|o| o.quantile.is_some()),
        _ => false,
    }
}

/// A robust design's Monte-Carlo beside the nominal optimum's of the same measure.
struct RobustPair<'a> {
    /// The robust objective (its quantile over tolerance samples).
    objective: &'a crate::study::Objective,
    /// (Monte-Carlo case, design case, its Monte-Carlo) of the robust design.
    robust: (&'a CaseRun, &'a str, &'a MonteCarloResult),
    /// The same for the nominal optimum.
    nominal: (&'a CaseRun, &'a str, &'a MonteCarloResult),
}

/// Pairs every Monte-Carlo of a design optimized for a robust objective with the first
/// Monte-Carlo, at the same load, of a design optimized for that objective's nominal measure
/// (same kind, loads and harmonics, no quantile).
fn robust_pairs<'a>(
    doc: &'a Doc,
    runs: &[(&'a CaseRun, &'a MonteCarloResult)],
) -> Vec<RobustPair<'a>> {
    let optimized_for = |design: &str| match doc.study.case(design).map(|c| &c.profile) {
        Some(CaseProfile::Optimize { objective, .. }) => doc.study.objectives.get(objective),
        _ => None,
    };
    let mut out = Vec::new();
    for &(case, mc) in runs {
        let design = design_of(doc, case);
        let Some(objective) = optimized_for(design).filter(|o| o.quantile.is_some()) else {
            continue;
        };
        let nominal = runs.iter().find(|&&(other, other_mc)| {
            let d = design_of(doc, other);
            other_mc.load == mc.load
                && optimized_for(d).is_some_and(|o| {
                    o.quantile.is_none()
                        && o.kind == objective.kind
                        && o.loads == objective.loads
                        && o.harmonics == objective.harmonics
                })
        });
        if let Some(&(other, other_mc)) = nominal {
            out.push(RobustPair {
                objective,
                robust: (case, design, mc),
                nominal: (other, design_of(doc, other), other_mc),
            });
        }
    }
    out
}

/// The finite values of `v`, sorted.
fn sorted_finite(v: &[Option<f64>]) -> Vec<f64> {
    let mut out: Vec<f64> = v
        .iter()
        .flatten()
        .copied()
        .filter(|x| x.is_finite())
        .collect();
    out.sort_by(f64::total_cmp);
    out
}

/// The 95 % distribution-free interval of the q-quantile of `sorted`, as text.
fn interval(sorted: &[f64], q: f64) -> Option<(f64, f64)> {
    crate::stats::quantile_interval(sorted.len(), q, 0.95).map(|(l, u)| (sorted[l], sorted[u]))
}

fn robust_against_nominal(doc: &Doc, mut s: Section, p: &RobustPair) -> Section {
    let (rc, rd, rmc) = p.robust;
    let (nc, nd, nmc) = p.nominal;
    // Its own RMS axis: the unmodified case, which sets the shared one, is not drawn here.
    let top = [rmc, nmc]
        .iter()
        .flat_map(|mc| finite_points(&mc.rpm, &mc.rms_p95))
        .map(|p| p.1)
        .fold(0.0, f64::max);
    let axis = Axis::new("RMS of x̄ = DTE/b", "").range(0.0, super::doc::nice_ceil(top));
    let q = p.objective.quantile.expect("a robust objective");
    let name = &p.objective.name;
    let unit = super::optimization::objective_unit(doc, name);
    let u = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    let label = |design: &str, mc_case: &CaseRun| {
        if design == mc_case.name {
            design.to_string()
        } else {
            format!("{design} (case {})", mc_case.name)
        }
    };
    let (rl, nl) = (label(rd, rc), label(nd, nc));
    // The figure: both bands and medians.
    let id = doc.id(&["robust", rd, "against", nd]);
    let mut f = Figure::new(
        id.clone(),
        format!(
            "DTE RMS under manufacturing errors: robust design {rd} against {nd}, {}",
            doc.load_label(&rmc.load)
        ),
        speed_axis(),
        axis,
    );
    for (design, case, mc) in [(nd, nc, nmc), (rd, rc, rmc)] {
        let st = doc.style(design);
        let band: Vec<(f64, f64, f64)> = mc
            .rpm
            .iter()
            .zip(mc.rms_p05.iter().zip(&mc.rms_p95))
            .filter_map(|(&n, (lo, hi))| match (lo, hi) {
                (Some(l), Some(h)) if l.is_finite() && h.is_finite() => Some((n, *l, h.max(*l))),
                _ => None,
            })
            .collect();
        let ok = mc.samples - mc.failures.len();
        f = f
            .with_band(Band::new(format!("{design}: 5–95 % of {ok} samples"), band).color(st.color))
            .with_series(curve(
                format!("{design}: median (Monte-Carlo {})", case.name),
                &mc.rpm,
                &mc.rms_median,
                st,
            ));
    }
    f = f.caption(format!(
        "RMS of x̄ against pinion speed under random profile errors inside the k-chart: the \
         median and the 5–95 % range over each design's own Monte-Carlo samples (fresh draws, \
         independent of the {} draws that {rd}'s optimization used). {rd} minimizes the {} of \
         {}; {nd} minimizes it without errors.",
        q.samples,
        q.label(),
        lower_first_measure(p.objective)
    ));
    // Quantiles of the speed-averaged RMS and of the static measure, per design.
    let quantiles = [0.1, 0.5, 0.9];
    let measure = |mc: &MonteCarloResult| {
        sorted_finite(mc.sample_measures.get(name).map_or(&[][..], |v| &v[..]))
    };
    let rms = |mc: &MonteCarloResult| sorted_finite(&mc.rms_mean);
    let (r_static, n_static) = (measure(rmc), measure(nmc));
    let (r_rms, n_rms) = (rms(rmc), rms(nmc));
    let qs = |v: &[f64]| -> Vec<String> {
        quantiles
            .iter()
            .map(|&q| {
                if v.is_empty() {
                    "–".into()
                } else {
                    sig(crate::stats::sorted_quantile(v, q), 4)
                }
            })
            .collect()
    };
    let mut header = vec!["Quantity".to_string()];
    for d in [&nl, &rl] {
        for pct in ["P10", "P50", "P90"] {
            header.push(format!("{d}: {pct}"));
        }
    }
    let mut t = Table::new(
        doc.id(&["robust", rd, "quantiles"]),
        format!(
            "Robust design {rd} against {nd} on their independent Monte-Carlo samples: quantiles \
             over the samples."
        ),
        header,
    );
    t = t.row(
        [
            vec![format!(
                "Speed-averaged RMS of x̄, {}",
                doc.load_label(&rmc.load)
            )],
            qs(&n_rms),
            qs(&r_rms),
        ]
        .concat(),
    );
    t = t.row(
        [
            vec![format!(
                "{}{}, of each sample",
                lower_first_measure(p.objective),
                if unit.is_empty() {
                    String::new()
                } else {
                    format!(" ({unit})")
                }
            )],
            qs(&n_static),
            qs(&r_static),
        ]
        .concat(),
    );
    let training = |design: &str| {
        doc.result(design)
            .and_then(|r| r.objectives.get(name))
            .copied()
    };
    let nominal_value = |design: &str| {
        let base = doc.study.objectives.values().find(|o| {
            o.quantile.is_none()
                && o.kind == p.objective.kind
                && o.loads == p.objective.loads
                && o.harmonics == p.objective.harmonics
        })?;
        doc.result(design)?.objectives.get(&base.name).copied()
    };
    let na = |v: Option<f64>| super::doc::opt(v, 4);
    t = t.row(vec![
        format!("{name} on the optimization's {} draws", q.samples),
        "".into(),
        "".into(),
        na(training(nd)),
        "".into(),
        "".into(),
        na(training(rd)),
    ]);
    t = t.row(vec![
        "the same measure without errors".into(),
        "".into(),
        na(nominal_value(nd)),
        "".into(),
        "".into(),
        na(nominal_value(rd)),
        "".into(),
    ]);
    t = t.note(format!(
        "Quantiles of type 7 over the samples that did not fail ({} for {nd}, {} for {rd}). The \
         last two rows: {name} of each design as the objectives table gives it, the {} of the \
         draws the optimization used (in the P{} column), and the measure without errors (in \
         the P50 column).",
        n_rms.len(),
        r_rms.len(),
        q.label(),
        sig(100.0 * q.q, 3)
    ));
    // The verdict on the measure the robust design optimized, at its quantile q.
    let mut text = format!(
        "[[fig:{id}]] and [[tab:{}]] set the robust design {rd} (optimized for {name}, the {} \
         of {}) beside {nd} (the same measure without errors), each on its own Monte-Carlo of \
         {} fresh samples at {}.",
        t.id,
        q.label(),
        lower_first_measure(p.objective),
        rmc.samples,
        doc.load_label(&rmc.load)
    );
    text += &verdict(
        (&r_static, &n_static),
        q.q,
        (rd, nd),
        (training(rd), training(nd)),
        &u,
        name,
        q.samples,
    );
    if let (Some(r), Some(n)) = (
        (!r_rms.is_empty()).then(|| crate::stats::sorted_quantile(&r_rms, q.q)),
        (!n_rms.is_empty()).then(|| crate::stats::sorted_quantile(&n_rms, q.q)),
    ) {
        text += &format!(
            " On the speed-averaged RMS, which {rd} did not optimize, its P{} is {} against \
             {nd}'s {} ({} %).",
            sig(100.0 * q.q, 3),
            sig(r, 3),
            sig(n, 3),
            signed_percent(r, n)
        );
    }
    s = s.text(text).figure(f).table(t);
    s.table(relief_table(doc, rd, nd))
}

/// "mean STE harmonic amplitude" etc. of an objective, from its kind.
fn lower_first_measure(o: &crate::study::Objective) -> String {
    let loads = o.loads.len();
    let over = if loads > 1 {
        format!(" over {loads} loads")
    } else {
        String::new()
    };
    match o.kind {
        crate::study::ObjectiveKind::StePeakToPeak => format!("the STE peak-to-peak{over}"),
        crate::study::ObjectiveKind::SteHarmonicMean => format!(
            "the mean amplitude of the first {} STE harmonics{over}",
            o.harmonics
        ),
        crate::study::ObjectiveKind::DteRmsMean => format!("the speed-averaged DTE RMS{over}"),
        crate::study::ObjectiveKind::DteRmsWorstStable => {
            format!("the speed-averaged worst stable DTE RMS{over}")
        }
        crate::study::ObjectiveKind::RootStressMax => {
            format!("the largest root stress of both gears{over}")
        }
        crate::study::ObjectiveKind::ContactStressMax => {
            format!("the largest contact stress{over}")
        }
        crate::study::ObjectiveKind::DynamicFactorMean => {
            format!("the speed-averaged dynamic factor{over}")
        }
    }
}

/// "−12" or "+3.4": the change of `a` against `b` in percent.
fn signed_percent(a: f64, b: f64) -> String {
    let d = 100.0 * (a - b) / b;
    if d >= 0.0 {
        format!("+{}", sig(d, 2))
    } else {
        format!("−{}", sig(-d, 2))
    }
}

/// Whether the robust design's independent q-quantile is below the nominal design's, by how
/// much and how surely; and if it is not, why, from the optimization's own draws.
fn verdict(
    (robust, nominal): (&[f64], &[f64]),
    q: f64,
    (rd, nd): (&str, &str),
    (train_r, train_n): (Option<f64>, Option<f64>),
    u: &str,
    name: &str,
    k: usize,
) -> String {
    if robust.is_empty() || nominal.is_empty() {
        return " The Monte-Carlo of one of them has no successful sample.".into();
    }
    let p = format!("P{}", sig(100.0 * q, 3));
    let (r, n) = (
        crate::stats::sorted_quantile(robust, q),
        crate::stats::sorted_quantile(nominal, q),
    );
    let (ri, ni) = (interval(robust, q), interval(nominal, q));
    let range = |i: Option<(f64, f64)>| {
        i.map_or("too few samples for an interval".into(), |(a, b)| {
            format!("95 % interval {}–{}", sig(a, 3), sig(b, 3))
        })
    };
    // Some(true): the 95 % intervals are disjoint; None: too few samples for intervals.
    let disjoint = match (ri, ni) {
        (Some(a), Some(b)) => Some(a.1 < b.0 || b.1 < a.0),
        _ => None,
    };
    let mut text = format!(
        " On fresh draws the {p} of the measure is {}{u} for {rd} ({}) against {}{u} for {nd} \
         ({}), {} %.",
        sig(r, 4),
        range(ri),
        sig(n, 4),
        range(ni),
        signed_percent(r, n)
    );
    if let Some(tr) = train_r {
        let change = 100.0 * (r - tr) / tr;
        text += &format!(
            " On the {k} draws it was optimized on, {rd} scored {}{u}; fresh draws give {} % {}.",
            sig(tr, 4),
            sig(change.abs(), 2),
            if change > 0.0 {
                "more, the optimism of a design chosen on a finite sample of errors"
            } else {
                "less"
            }
        );
    }
    if r < n {
        text += &match disjoint {
            Some(true) => {
                format!(" The robust design's {p} is lower, beyond the sampling uncertainty.")
            }
            Some(false) => format!(
                " The robust design's {p} is lower, but the intervals overlap: the difference is \
                 within what {} samples can resolve.",
                robust.len().min(nominal.len())
            ),
            None => format!(
                " The robust design's {p} is lower; {} samples are too few to bound the \
                 uncertainty of a {p}.",
                robust.len().min(nominal.len())
            ),
        };
        return text;
    }
    text += &format!(" So {rd}'s independent {p} is not below {nd}'s.");
    text += &match (train_r, train_n) {
        (Some(tr), Some(tn)) if tr >= tn => format!(
            " Why: on the {k} draws it was optimized on, {rd} scores {name} = {}{u} and {nd} \
             {}{u}, so the optimizer did not even beat {nd} on its own objective (a search \
             failure within the budget, not a limit of the robust objective).",
            sig(tr, 4),
            sig(tn, 4)
        ),
        (Some(tr), Some(tn)) => format!(
            " Why: on the {k} draws it was optimized on, {rd} is better ({name} = {}{u} against \
             {}{u} for {nd}); the advantage does not carry over to fresh draws{}, i.e. the \
             {k}-sample {p} was fitted to its own draws (use more samples).",
            sig(tr, 4),
            sig(tn, 4),
            match disjoint {
                Some(true) => "",
                Some(false) =>
                    " (though within the sampling uncertainty of the check: the intervals overlap)",
                None => " (as far as so few samples can tell)",
            }
        ),
        _ => String::new(),
    };
    text
}

/// The relief of the robust design beside the nominal one's, in the units of Table 4, with
/// what each puts at the ends of the path of contact.
fn relief_table(doc: &Doc, rd: &str, nd: &str) -> Table {
    let mut t = Table::new(
        doc.id(&["robust", rd, "relief"]),
        format!("Relief of the robust design {rd} against {nd}."),
        vec![
            "Parameter".into(),
            "Gear".into(),
            nd.to_string(),
            rd.to_string(),
        ],
    );
    let (Some(r), Some(n)) = (doc.case(rd), doc.case(nd)) else {
        return t;
    };
    type Field = fn(&Relief) -> f64;
    let rows: [(&str, Field); 4] = [
        ("α_t,s, tip relief start (deg)", |r| {
            r.tip_start_roll.to_degrees()
        }),
        ("mag_t, tip relief (µm)", |r| r.tip_magnitude * 1e6),
        ("α_r,s, root relief start (deg)", |r| {
            r.root_start_roll.to_degrees()
        }),
        ("mag_r, root relief (µm)", |r| r.root_magnitude * 1e6),
    ];
    for (label, field) in rows {
        for (g, gear) in ["pinion", "gear"].iter().enumerate() {
            t = t.row(vec![
                label.to_string(),
                gear.to_string(),
                format!("{:.3}", field(&n.relief[g])),
                format!("{:.3}", field(&r.relief[g])),
            ]);
        }
    }
    let ends = |relief: &[Relief; 2]| doc.study.pair.relief_at_path_ends(relief);
    let (ne, nx) = ends(&n.relief);
    let (re, rx) = ends(&r.relief);
    t = t.row(vec![
        "relief at the entry of the path (µm)".into(),
        "pinion root + gear tip".into(),
        format!("{:.3}", ne * 1e6),
        format!("{:.3}", re * 1e6),
    ]);
    t.row(vec![
        "relief at the exit of the path (µm)".into(),
        "pinion tip + gear root".into(),
        format!("{:.3}", nx * 1e6),
        format!("{:.3}", rx * 1e6),
    ])
}

#[cfg(test)]
mod tests {
    use super::verdict;

    /// n values evenly spread over [lo, hi].
    fn spread(n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n)
            .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
            .collect()
    }

    #[test]
    fn the_verdict_says_whether_the_robust_p90_is_lower_and_why_not() {
        let v = |robust: &[f64], nominal: &[f64], train: (f64, f64)| {
            verdict(
                (robust, nominal),
                0.9,
                ("G", "D"),
                (Some(train.0), Some(train.1)),
                " µm",
                "p90",
                64,
            )
        };
        // Clearly lower on 200 fresh samples: intervals apart.
        let text = v(&spread(200, 0.5, 0.8), &spread(200, 0.6, 1.0), (0.75, 0.95));
        assert!(
            text.contains("lower, beyond the sampling uncertainty"),
            "{text}"
        );
        assert!(
            text.contains("P90 of the measure is 0.77 µm for G"),
            "{text}"
        );
        // Not lower although better on its own draws: fitted to them.
        let text = v(&spread(200, 0.6, 1.0), &spread(200, 0.5, 0.8), (0.7, 0.9));
        assert!(text.contains("not below D's. Why:") && text.contains("fitted to its own draws"));
        // Not lower and not even better on its own draws: the search failed.
        let text = v(&spread(200, 0.6, 1.0), &spread(200, 0.5, 0.8), (0.95, 0.9));
        assert!(text.contains("search failure"), "{text}");
        // Lower, but within what the samples resolve.
        let text = v(&spread(200, 0.5, 0.99), &spread(200, 0.5, 1.0), (0.9, 0.95));
        assert!(text.contains("intervals overlap"), "{text}");
    }
}
