//! Beyond the paper: what the relief does to the teeth. The dynamic factor K_v over speed of
//! the unmodified case beside the optimum (from the sweeps, the worst stable orbit of the
//! frequency response, and ISO 6336-1 method B), the mesh orders of the dynamic mesh force over
//! speed, the root and contact stress along the path of contact at every load, and the
//! constrained optimum ([`super::constrained`]). The numbers
//! are those of `dynamics::mesh_force`, `gear::iso_dynamic_factor` and `contact::stress`.

use crate::dynamics::Sweep;
use crate::dynamics::continuation::{EndKind, Frf};
use crate::report::{Axis, Dash, Figure, LegendPosition, PALETTE, Section, Series, Table};
use crate::results::{DynamicFactors, LoadResult};

use super::appendix::Appendix;
use super::doc::{Doc, Style, finite_points, sig};
use super::plots::{speed_axis, styled_line};

/// The cases compared: the unmodified one and the optimum D (or the first optimized case).
fn compared<'a>(doc: &Doc<'a>) -> Vec<&'a str> {
    let optimum = doc
        .case("D")
        .or_else(|| doc.cases().find(|c| c.result.optimization.is_some()));
    doc.unmodified()
        .into_iter()
        .chain(optimum)
        .map(|c| c.name.as_str())
        .collect()
}

/// The largest value of `values` and the speed where it is.
fn peak(rpm: &[f64], values: &[Option<f64>]) -> Option<(f64, f64)> {
    finite_points(rpm, values)
        .into_iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

/// The section, when a compared case has a dynamic factor at the nominal load.
pub(super) fn section(doc: &Doc) -> Option<Section> {
    let nominal = doc.nominal()?;
    let cases: Vec<(&str, &LoadResult)> = compared(doc)
        .into_iter()
        .filter_map(|n| Some((n, doc.load(n, &nominal.name)?)))
        .collect();
    let with_kv: Vec<KvCase> = cases
        .iter()
        .filter_map(|(n, l)| {
            Some(KvCase {
                name: n,
                factors: l.dynamic_factor.as_ref()?,
                sweep: l.sweep.as_ref()?,
                frf: l.frf.as_ref(),
            })
        })
        .collect();
    let mut s = Section::new("What the relief does to the teeth");
    if !with_kv.is_empty() {
        s = dynamic_factor_part(doc, s, &nominal.name, &with_kv);
        s = spectrum_part(doc, s, &nominal.name, &with_kv);
    }
    s = stress_part(doc, s, &cases.iter().map(|c| c.0).collect::<Vec<_>>());
    s = super::constrained::part(doc, s);
    (!s.is_empty()).then_some(s)
}

/// A compared case at the nominal load: its dynamic factors, perturbed-start sweep and
/// frequency response.
struct KvCase<'a> {
    name: &'a str,
    factors: &'a DynamicFactors,
    sweep: &'a Sweep,
    frf: Option<&'a Frf>,
}

/// Where the worst stable K_v at `rpm` (of value `kv`) lies on a branch that leaves the model's
/// range (its amplitude passed `max_amplitude`): the branch's period and the speed where it left.
/// Past that speed the branch is not computed, so the value is the largest the model resolves,
/// not a bound.
fn at_range_edge(frf: &Frf, rpm: f64, kv: f64) -> Option<(u32, f64)> {
    let (v, branch) = frf.worst_stable_dynamic_factor_branch(rpm)?;
    let end = branch.ends.iter().find(|e| e.kind == EndKind::Amplitude)?;
    ((v - kv).abs() <= 1e-9 * kv.abs()).then_some((branch.period, end.rpm))
}

/// K_v over speed: the sweeps, the worst stable orbit and ISO 6336-1 method B.
fn dynamic_factor_part(doc: &Doc, s: Section, load: &str, cases: &[KvCase]) -> Section {
    let id = doc.id(&["dynamic-factor", load]);
    let mut f = Figure::new(
        id.clone(),
        format!("Dynamic factor over speed, {}", doc.load_label(load)),
        speed_axis(),
        Axis::new("K_v = max F_dyn / F_static", ""),
    )
    .legend(LegendPosition::Auto);
    let mut said = Vec::new();
    for c in cases {
        let (name, d, sw) = (c.name, c.factors, c.sweep);
        let st = doc.style(name);
        f = f.with_series(styled_line(
            format!("{name}: sweep"),
            finite_points(&d.rpm, &d.sweeps),
            Style {
                dash: Dash::Solid,
                ..st
            },
        ));
        if let Some(w) = &d.worst_stable {
            f = f.with_series(styled_line(
                format!("{name}: worst stable orbit"),
                finite_points(&d.rpm, w),
                Style {
                    dash: Dash::Dashed,
                    ..st
                },
            ));
        }
        let iso = &d.iso_6336;
        f = f.with_series(
            Series::line(
                format!("{name}: ISO 6336-1 method B"),
                d.rpm
                    .iter()
                    .copied()
                    .zip(iso.dynamic_factor.iter().copied())
                    .collect::<Vec<_>>(),
            )
            .color(st.color)
            .dash(Dash::Dotted),
        );
        let Some((rpm, kv)) = peak(&d.rpm, &d.sweeps) else {
            continue;
        };
        let worst = d.worst_stable.as_ref().and_then(|w| peak(&d.rpm, w));
        let iso_main = iso
            .dynamic_factor
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        let mut sentence = format!(
            "{name}'s sweeps (perturbed start, up and down) peak at K_v = {} at {} rpm, where \
             ISO 6336-1 method B gives at most {} (C_a = {} µm of relief at the path ends, \
             B_k = {}); the model's own resonance (Ω = 1) is at {} rpm.",
            sig(kv, 3),
            sig(rpm, 3),
            sig(iso_main, 3),
            sig(iso.relief_um, 3),
            sig(iso.b_k, 2),
            sig(super::doc::resonance_rpm(sw), 3),
        );
        if let Some((r, k)) = worst {
            sentence += &format!(
                " Its worst stable orbit reaches {} at {} rpm",
                sig(k, 3),
                sig(r, 3)
            );
            if let Some((frf, (period, end))) =
                c.frf.and_then(|frf| Some((frf, at_range_edge(frf, r, k)?)))
            {
                sentence += &format!(
                    ", on the period-{period} branch that leaves the model's range (orbit \
                     amplitude above {} b) at {} rpm: the largest stable K_v the model resolves \
                     there, not a bound",
                    sig(frf.settings.max_amplitude, 2),
                    sig(end, 3)
                );
            }
            sentence.push('.');
        }
        said.push(sentence);
    }
    let iso_rpm = cases[0].factors.iso_6336.resonance_rpm;
    f = f.caption(format!(
        "The dynamic factor K_v, the largest dynamic mesh force F_dyn = k(t)·f(x − e) + c·ẋ over \
         the steady response divided by the static force, at {}. Solid: the sweeps (the largest \
         over the perturbed-start, up and down responses); dashed: the largest over the stable periodic \
         orbits of the frequency response and the sweeps' attractors; dotted: ISO 6336-1:2019 \
         method B for the same pair, torque and relief (error-free gears: B_p = B_f = 0), with \
         its main resonance at n_E1 = {} rpm. Look at the peaks against the dotted lines.",
        doc.load_label(load),
        sig(iso_rpm, 3),
    ));
    s.text(format!(
        "The mesh force of the dynamic model (eq. 1) divided by the static force gives the \
         dynamic factor of the rating standards ([[fig:{id}]]). At {}: {} ISO's figure is a \
         comparison, not a target: it is an empirical envelope for gears in contact, while the \
         model's K_v includes contact loss and back-flank impacts.",
        doc.load_label(load),
        said.join(" ")
    ))
    .figure(f)
}

/// The amplitudes of mesh orders 1–5 and the largest subharmonic of F_dyn over speed.
fn spectrum_figure(doc: &Doc, name: &str, load: &str, sw: &Sweep, first: Option<&str>) -> Figure {
    let id = doc.id(&["force-orders", name, load]);
    let mut f = Figure::new(
        id,
        format!(
            "Mesh orders of the dynamic mesh force, {name}, {}",
            doc.load_label(load)
        ),
        speed_axis(),
        Axis::new("Amplitude / F_static", ""),
    )
    .legend(LegendPosition::Auto);
    const DASHES: [Dash; 5] = [
        Dash::Solid,
        Dash::Dashed,
        Dash::Dotted,
        Dash::Solid,
        Dash::Dashed,
    ];
    for order in 1..=5usize {
        let values: Vec<Option<f64>> = sw
            .response
            .mesh_force
            .iter()
            .map(|m| {
                let m = m.as_ref()?;
                m.force
                    .get(order * m.order_denominator as usize - 1)
                    .copied()
            })
            .collect();
        f = f.with_series(
            Series::line(format!("order {order}"), finite_points(&sw.rpm, &values))
                .color(PALETTE[order - 1])
                .dash(DASHES[order - 1]),
        );
    }
    let sub: Vec<Option<f64>> = sw
        .response
        .mesh_force
        .iter()
        .map(|m| {
            let m = m.as_ref()?;
            let n = m.order_denominator as usize;
            Some(
                m.force
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| (i + 1) % n != 0)
                    .map(|(_, &a)| a)
                    .fold(0.0, f64::max),
            )
        })
        .collect();
    f = f.with_series(
        Series::line(
            "largest subharmonic (order m/n)",
            finite_points(&sw.rpm, &sub),
        )
        .color(PALETTE[6])
        .dash(Dash::Dotted),
    );
    f.caption(match first {
        Some(fig) => format!("Drawn as [[fig:{fig}]]."),
        None => format!(
            "Amplitude of each mesh order of F_dyn over speed (perturbed-start sweep at {}), in units \
             of the static force: order j is j times the mesh frequency; the black dotted line is \
             the largest order between them (a period-n response has orders m/n, zero for a \
             period-1 one). Look at the speeds where the black line rises: there the response \
             has left the mesh period. The numbers, with every subharmonic, are in results.json \
             (each sweep's mesh_force) and in this figure's CSV.",
            doc.load_label(load)
        ),
    })
}

fn spectrum_part(doc: &Doc, mut s: Section, load: &str, cases: &[KvCase]) -> Section {
    let mut first: Option<String> = None;
    for &KvCase {
        name, sweep: sw, ..
    } in cases
    {
        let f = spectrum_figure(doc, name, load, sw, first.as_deref());
        if first.is_none() {
            first = Some(f.id.clone());
            let text = order_summary(name, sw);
            s = s
                .text(format!(
                    "[[fig:{}]] splits the mesh force of {name} into its orders. {text}",
                    f.id
                ))
                .figure(f);
        } else {
            s = s.figure_in(Appendix::Stress, f);
        }
    }
    s
}

/// Which order dominates the force at the sweep's largest K_v.
fn order_summary(name: &str, sw: &Sweep) -> String {
    let best = sw
        .response
        .mesh_force
        .iter()
        .zip(&sw.rpm)
        .filter_map(|(m, &r)| Some((m.as_ref()?, r)))
        .max_by(|a, b| a.0.dynamic_factor.total_cmp(&b.0.dynamic_factor));
    let Some((m, rpm)) = best else {
        return String::new();
    };
    let (i, a) = m
        .force
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, &a)| (i, a))
        .unwrap_or((0, 0.0));
    let order = (i + 1) as f64 / m.order_denominator as f64;
    let period = match m.order_denominator {
        1 => "the mesh period".to_string(),
        n => format!("{n} mesh periods"),
    };
    format!(
        "At {} rpm, where the perturbed-start K_v of {name} is largest ({}), the response repeats \
         after {period} and its strongest order is {} (amplitude {} of the static force).",
        sig(rpm, 3),
        sig(m.dynamic_factor, 3),
        sig(order, 3),
        sig(a, 3)
    )
}

/// Root stress along the path per load, and the peak stresses in a table.
fn stress_part(doc: &Doc, mut s: Section, cases: &[&str]) -> Section {
    let loads: Vec<&str> = doc.study.loads.iter().map(|l| l.name.as_str()).collect();
    let cycle = 360.0 / f64::from(doc.study.pair.gears[0].teeth());
    let mut table = Table::new(
        doc.id(&["tooth-stress-peaks"]),
        "Peak root stress (largest σ₁ on the loaded-side fillet, FE) and Hertzian contact pressure over the mesh cycle",
        vec![
            "case".into(),
            "load".into(),
            "root, pinion (MPa)".into(),
            "root, gear (MPa)".into(),
            "contact (MPa)".into(),
        ],
    );
    let mut first: Option<String> = None;
    for load in &loads {
        let drawn: Vec<(&str, &crate::contact::ToothStress)> = cases
            .iter()
            .filter_map(|n| Some((*n, doc.load(n, load)?.stress.as_ref()?)))
            .collect();
        if drawn.is_empty() {
            continue;
        }
        let id = doc.id(&["root-stress", load]);
        let mut f = Figure::new(
            id.clone(),
            format!("Root stress along the path, {}", doc.load_label(load)),
            Axis::new("Pinion rotation θ₁", "deg").range(0.0, cycle),
            Axis::new("Largest root stress σ₁", "MPa"),
        )
        .legend(LegendPosition::Auto);
        for (name, st) in &drawn {
            let style = doc.style(name);
            let n = st.root_stress_mpa.len();
            for (g, gear, dash) in [(0, "pinion", Dash::Solid), (1, "gear", Dash::Dashed)] {
                let points: Vec<(f64, f64)> = st
                    .root_stress_mpa
                    .iter()
                    .enumerate()
                    .map(|(i, v)| (i as f64 * cycle / n as f64, v[g]))
                    .collect();
                f = f.with_series(styled_line(
                    format!("{name}, {gear}"),
                    points,
                    Style { dash, ..style },
                ));
            }
            table = table.row(vec![
                name.to_string(),
                doc.load_label(load),
                sig(st.root_stress_max_mpa[0], 4),
                sig(st.root_stress_max_mpa[1], 4),
                sig(st.contact_stress_max_mpa, 4),
            ]);
        }
        f = f.caption(match &first {
            Some(fig) => format!("Drawn as [[fig:{fig}]]."),
            None => format!(
                "The largest tensile root stress of the pinion (solid) and the gear (dashed) over one \
                 mesh cycle of the static loaded contact at {}, from the FE stress-influence tables \
                 superposed over the pairs in contact. Look at the steps where the load passes \
                 between one and two pairs of teeth.",
                doc.load_label(load)
            ),
        });
        if first.is_none() {
            first = Some(id.clone());
            s = s
                .text(stress_text(&drawn, &id, &doc.load_label(load)))
                .figure(f);
        } else {
            s = s.figure_in(Appendix::Stress, f);
        }
    }
    if first.is_some() {
        s = s.table(table.note(
            "Static values. The dynamic stress at a speed is at most the static one times K_v of that speed (the force scales the contact loads; their share between pairs is the static one).",
        ));
    }
    s
}

fn stress_text(drawn: &[(&str, &crate::contact::ToothStress)], id: &str, load: &str) -> String {
    let parts: Vec<String> = drawn
        .iter()
        .map(|(n, st)| {
            format!(
                "{n} {} MPa on the pinion and {} MPa on the gear, contact pressure {} MPa",
                sig(st.root_stress_max_mpa[0], 3),
                sig(st.root_stress_max_mpa[1], 3),
                sig(st.contact_stress_max_mpa, 3)
            )
        })
        .collect();
    format!(
        "A relief moves load between the pairs, so it changes the stress at the root and on the \
         flank ([[fig:{id}]]). At {load} the peak root stress is: {}.",
        parts.join("; ")
    )
}

#[cfg(test)]
mod tests {
    use super::at_range_edge;
    use crate::dynamics::continuation::{
        BranchEnd, EndKind, Frf, FrfBranch, FrfPoint, FrfSettings, SeedCounts, Source, Stability,
        Start,
    };

    fn point(rpm: f64, kv: f64) -> FrfPoint {
        FrfPoint {
            rpm,
            mesh_frequency_ratio: rpm / 1e4,
            rms: kv,
            max: kv,
            min: -kv,
            mean: 0.0,
            stability: Stability::Stable,
            multipliers: [[0.5, 0.0], [0.1, 0.0]],
            poincare: [0.0, 0.0],
            bifurcation: None,
            dynamic_factor: Some(kv),
        }
    }

    fn branch(period: u32, last_end: EndKind, points: Vec<FrfPoint>) -> FrfBranch {
        let end = |kind, rpm| BranchEnd {
            kind,
            rpm,
            other: None,
        };
        FrfBranch {
            period,
            start: Start {
                source: Source::Linear,
                rpm: points[0].rpm,
                parent: None,
            },
            ends: [
                end(EndKind::Range, points[0].rpm),
                end(last_end, points[points.len() - 1].rpm),
            ],
            points,
        }
    }

    /// The worst stable K_v is put on the branch that gives it, and only a branch that left the
    /// model's range (an `amplitude` end) is called a range edge.
    #[test]
    fn the_worst_stable_k_v_is_a_range_edge_only_on_a_branch_that_left_the_range() {
        let frf = Frf {
            settings: FrfSettings::default(),
            rpm_min: 1000.0,
            rpm_max: 3000.0,
            branches: vec![
                branch(
                    1,
                    EndKind::Range,
                    vec![point(1000.0, 2.0), point(3000.0, 2.0)],
                ),
                branch(
                    2,
                    EndKind::Amplitude,
                    vec![point(1500.0, 3.0), point(2500.0, 9.0)],
                ),
            ],
            bifurcations: Vec::new(),
            liouville_max_rel_error: 0.0,
            seeds: SeedCounts::default(),
            failures: Vec::new(),
            at: Vec::new(),
        };
        let (kv, b) = frf.worst_stable_dynamic_factor_branch(2000.0).unwrap();
        assert_eq!((kv, b.period), (6.0, 2));
        assert_eq!(frf.worst_stable_dynamic_factor(&[2000.0]), vec![Some(6.0)]);
        assert_eq!(at_range_edge(&frf, 2000.0, 6.0), Some((2, 2500.0)));
        // Below the doubled branch the period-1 orbit is the worst: no edge.
        assert_eq!(at_range_edge(&frf, 1200.0, 2.0), None);
        // A value that came from the sweeps' attractors, not from the branch: no edge.
        assert_eq!(at_range_edge(&frf, 2000.0, 7.0), None);
    }
}
