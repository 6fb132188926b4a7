//! Section 5: the optimizations. The design space (Table 1), the objectives, Table 4 (the optima
//! beside the paper's), every objective on every case, the convergence of the GA and the
//! compared optimizer, and the optimal relief along the roll angle for both gears.

use crate::gear::Relief;
use crate::report::{Axis, Dash, Figure, PALETTE, Section, Series, Table};
use crate::results::{Optimization, ReliefTable4};

use super::appendix::Appendix;
use super::doc::{Doc, GREY, and_list, sig};
use super::plots::styled_line;

/// Points of each relief curve.
const RELIEF_POINTS: usize = 200;

/// The unit of an objective's value.
pub(super) fn objective_unit(doc: &Doc, objective: &str) -> &'static str {
    doc.study
        .objectives
        .get(objective)
        .map_or("", |o| o.kind.unit())
}

/// "3.39 µm" or "0.0207".
fn with_unit(v: f64, unit: &str) -> String {
    if unit.is_empty() {
        sig(v, 3)
    } else {
        format!("{} {unit}", sig(v, 3))
    }
}

/// The optimized cases: those with an optimization.
fn optimized<'a>(doc: &'a Doc) -> Vec<(&'a str, &'a Optimization)> {
    doc.cases()
        .filter_map(|c| c.result.optimization.as_ref().map(|o| (c.name.as_str(), o)))
        .collect()
}

pub(super) fn section(doc: &Doc) -> Option<Section> {
    let cases = optimized(doc);
    if cases.is_empty() {
        return None;
    }
    let b = &doc.study.relief_box.gears;
    let geo = &doc.results.geometry;
    let objectives: Vec<String> = doc
        .study
        .objectives
        .values()
        .map(|o| format!("{} ({})", o.name, o.title))
        .collect();
    let mut s = Section::new(if doc.paper_has("D") {
        "Optimal profile modifications (paper Table 4)"
    } else {
        "Optimization"
    })
    .text(format!(
        "A design is the linear tip and root relief of both gears (section 3 of the paper): per \
         gear the roll angle where the tip relief starts and its magnitude at the tip, the roll \
         angle where the root relief starts and its magnitude at the fixed end angle, 8 \
         parameters in the box of paper Table 1 (tip start between the operating pitch point, {}° / \
         {}°, and the tip, {}° / {}°; root start between the SAP, {}° / {}°, and the operating \
         pitch point; magnitudes {}–{} µm; pinion / gear). The objectives are {}. Each \
         optimized case runs its optimizer (the genetic algorithm of section 4 with the \
         parameters of paper Table 3) and, for comparison, the others it names on the same objective, \
         budget and seed; [[tab:settings]] gives their settings.",
        sig(geo.pinion.roll_angle_deg.operating_pitch, 4),
        sig(geo.gear.roll_angle_deg.operating_pitch, 4),
        sig(geo.pinion.roll_angle_deg.tip, 4),
        sig(geo.gear.roll_angle_deg.tip, 4),
        sig(geo.pinion.roll_angle_deg.sap, 4),
        sig(geo.gear.roll_angle_deg.sap, 4),
        sig(b[0].tip_magnitude.lo * 1e6, 3),
        sig(b[0].tip_magnitude.hi * 1e6, 3),
        and_list(&objectives),
    ));
    let (t4, t4_text) = table4(doc, &cases);
    s = s.text(t4_text).table(t4).table(objectives_table(doc));
    let wins = winners(doc, &cases);
    if !wins.is_empty() {
        s = s.text(wins);
    }
    for (gear, which) in [(0usize, "pinion"), (1, "gear")] {
        let id = doc.id(&["relief", which]);
        s = s.figure(relief_figure(doc, &id, gear, which, &cases));
    }
    Some(convergence_detail(doc, &cases, s))
}

/// How the best objective of each optimizer improves with the evaluations, one figure per
/// optimized case (the first captioned in full, the others by reference to it), handed to the
/// appendix of the optimizers.
fn convergence_detail(doc: &Doc, cases: &[(&str, &Optimization)], mut s: Section) -> Section {
    let mut better = Vec::new();
    let mut refs = Vec::new();
    let mut figures = Vec::new();
    let mut first: Option<String> = None;
    for (name, o) in cases {
        let id = doc.id(&["convergence", name]);
        refs.push(format!("[[fig:{id}]]"));
        let (text, fig) = convergence(doc, &id, name, o, first.as_deref());
        first.get_or_insert(id);
        better.extend(text);
        figures.push(fig);
    }
    s = s.text_in(
        Appendix::Optimizers,
        format!(
            "{} show how the best objective found improves with the evaluations. {}",
            and_list(&refs),
            better.join(" ")
        ),
    );
    for f in figures {
        s = s.figure_in(Appendix::Optimizers, f);
    }
    s
}

/// The optimizer benchmark: one seed per case says little; many seeds and a test do.
pub(super) fn benchmark_section(doc: &Doc) -> Option<Section> {
    if doc.run.benchmark.is_empty() {
        return None;
    }
    let mut s = Section::new("Optimizers over many seeds");
    let b = super::benchmark::document(doc.study, &doc.run.benchmark);
    for id in b
        .tables
        .iter()
        .map(|t| t.id.as_str())
        .chain(b.figures.iter().map(|f| f.id.as_str()))
    {
        doc.ids.borrow_mut().insert(id.to_string());
    }
    let figures: Vec<String> = b
        .figures
        .iter()
        .map(|f| format!("[[fig:{}]]", f.id))
        .collect();
    let mut paragraphs = b.paragraphs.into_iter();
    if let Some(intro) = paragraphs.next() {
        s = s.text(format!(
            "One seed per case says little about which optimizer is better. {intro} \
             [[tab:benchmark-finals]] gives the final objectives, [[tab:benchmark-targets]] the \
             targets reached, {} the distributions of the evaluations to them and \
             [[tab:benchmark-tests]] the tests.",
            and_list(&figures)
        ));
    }
    for p in paragraphs {
        s = s.text(p);
    }
    // The finals, the tests and the first case's distributions in the main text; the targets
    // reached and the other cases' distributions (captioned alike) in the appendix.
    for t in b.tables {
        s = if t.id == "benchmark-targets" {
            s.table_in(Appendix::Optimizers, t)
        } else {
            s.table(t)
        };
    }
    for (i, f) in b.figures.into_iter().enumerate() {
        s = if i == 0 {
            s.figure(f)
        } else {
            s.figure_in(Appendix::Optimizers, f)
        };
    }
    Some(s)
}

/// Table 4: the optimal modifications beside the published ones, with the sentences on them.
fn table4(doc: &Doc, cases: &[(&str, &Optimization)]) -> (Table, String) {
    let mut header = vec!["Parameter".to_string(), "Gear".to_string()];
    // (column title, modifications) per column.
    let mut columns: Vec<(String, &crate::results::Modifications)> = Vec::new();
    let mut sentences = Vec::new();
    for (name, _) in cases {
        let Some(r) = doc.result(name) else { continue };
        columns.push((name.to_string(), &r.modifications));
        if let Some(holder) = doc.paper_optimum(name)
            && let Some(p) = doc.result(holder)
        {
            columns.push((format!("{name} (paper)"), &p.modifications));
        }
    }
    header.extend(columns.iter().map(|(t, _)| t.clone()));
    type Field = fn(&ReliefTable4) -> f64;
    let params: [(&str, Field); 5] = [
        ("α_t,s, tip relief start (deg)", |r| r.tip_start_roll_deg),
        ("mag_t, tip relief (µm)", |r| r.tip_magnitude_mm * 1e3),
        ("α_r,s, root relief start (deg)", |r| r.root_start_roll_deg),
        ("α_r,e, root relief end (deg)", |r| r.root_end_roll_deg),
        ("mag_r, root relief (µm)", |r| r.root_magnitude_mm * 1e3),
    ];
    let mut t = Table::new(
        "table4",
        "Optimal profile modifications (paper Table 4): ours beside the paper's.",
        header,
    );
    for (label, field) in params {
        for (g, gear) in ["pinion", "gear"].iter().enumerate() {
            let mut row = vec![label.to_string(), gear.to_string()];
            for (_, m) in &columns {
                let r = if g == 0 { &m.pinion } else { &m.gear };
                row.push(format!("{:.3}", field(r)));
            }
            t = t.row(row);
        }
    }
    t = t.note(
        "Roll angles in deg, magnitudes in µm (the paper gives mm). \"(paper)\": the published \
         optimum, evaluated with this model as its own case. α_r,e is fixed by the study.",
    );
    for (name, o) in cases {
        let Some(r) = doc.result(name) else { continue };
        let m = &r.modifications;
        let unit = objective_unit(doc, &o.objective);
        let mut text = format!(
            "Case {name} ({}) reaches {} = {} with tip relief {} / {} µm from {}° / {}° and \
             root relief {} / {} µm below {}° / {}° (pinion / gear)",
            optimizer_label(o),
            o.objective,
            with_unit(o.best_objective, unit),
            sig(m.pinion.tip_magnitude_mm * 1e3, 3),
            sig(m.gear.tip_magnitude_mm * 1e3, 3),
            sig(m.pinion.tip_start_roll_deg, 4),
            sig(m.gear.tip_start_roll_deg, 4),
            sig(m.pinion.root_magnitude_mm * 1e3, 3),
            sig(m.gear.root_magnitude_mm * 1e3, 3),
            sig(m.pinion.root_start_roll_deg, 4),
            sig(m.gear.root_start_roll_deg, 4),
        );
        let mut refs = Vec::new();
        if let Some(holder) = doc.paper_optimum(name)
            && let Some(v) = doc
                .result(holder)
                .and_then(|p| p.objectives.get(&o.objective))
        {
            refs.push(format!(
                "the paper's optimum evaluated here {}",
                with_unit(*v, unit)
            ));
        }
        if let Some(a) = doc.unmodified()
            && let Some(v) = a.result.objectives.get(&o.objective)
        {
            refs.push(format!(
                "the unmodified case {} {}",
                a.name,
                with_unit(*v, unit)
            ));
        }
        if !refs.is_empty() {
            text += &format!("; on the same objective {}", and_list(&refs));
        }
        sentences.push(text + ".");
    }
    let intro = format!(
        "[[tab:table4]] lists the optimal modifications{}. {}",
        if columns.iter().any(|(t, _)| t.ends_with("(paper)")) {
            " beside the published ones"
        } else {
            ""
        },
        sentences.join(" ")
    );
    (t, intro)
}

/// Every objective of the study evaluated on every case.
fn objectives_table(doc: &Doc) -> Table {
    let names: Vec<&String> = doc.study.objectives.keys().collect();
    let mut header = vec!["Case".to_string()];
    for n in &names {
        let unit = objective_unit(doc, n);
        header.push(if unit.is_empty() {
            n.to_string()
        } else {
            format!("{n} ({unit})")
        });
    }
    let mut t = Table::new(
        "objectives",
        "Every objective of the study evaluated on every case; the optimized cases minimize the \
         one named in [[tab:cases]].",
        header,
    );
    for c in doc.cases() {
        let mut row = vec![c.name.clone()];
        for n in &names {
            row.push(super::doc::opt(c.result.objectives.get(*n).copied(), 4));
        }
        t = t.row(row);
    }
    let notes: Vec<String> = doc
        .study
        .objectives
        .values()
        .map(|o| format!("{}: {}", o.name, o.title))
        .collect();
    t.note(notes.join("; ") + ".")
}

/// "GA" for the optimizer named after its method, else "fast (GA)".
fn optimizer_label(o: &Optimization) -> String {
    let method = match o.method.as_str() {
        "ga" => "GA".to_string(),
        "cmaes" => "CMA-ES".to_string(),
        "de" => "DE".to_string(),
        m => m.to_string(),
    };
    if o.optimizer == o.method {
        method
    } else {
        format!("{} ({method})", o.optimizer)
    }
}

/// Which optimizer found the better design how often, over the optimized cases.
fn winners(doc: &Doc, cases: &[(&str, &Optimization)]) -> String {
    let mut count: Vec<(String, usize)> = Vec::new();
    let mut compared = 0;
    for (name, main) in cases {
        let Some(r) = doc.result(name) else { continue };
        if r.comparison.is_empty() {
            continue;
        }
        compared += 1;
        let best = std::iter::once(*main)
            .chain(r.comparison.iter())
            .min_by(|a, b| a.best_objective.total_cmp(&b.best_objective))
            .expect("non-empty");
        let label = optimizer_label(best);
        match count.iter_mut().find(|(l, _)| *l == label) {
            Some(c) => c.1 += 1,
            None => count.push((label, 1)),
        }
    }
    if compared == 0 {
        return String::new();
    }
    count.sort_by_key(|c| std::cmp::Reverse(c.1));
    let list: Vec<String> = count.iter().map(|(l, k)| format!("{l} in {k}")).collect();
    format!(
        "For the same budget and seed, the better design came from {} of the {compared} \
         optimized cases.",
        and_list(&list)
    )
}

/// The best-so-far of each optimizer of case `name` against the evaluations, and the sentence
/// saying which found the better design.
/// The caption refers to figure `drawn_as` if given instead of saying what is drawn again.
fn convergence(
    doc: &Doc,
    id: &str,
    name: &str,
    main: &Optimization,
    drawn_as: Option<&str>,
) -> (Option<String>, Figure) {
    let r = doc.result(name).expect("a case that ran");
    let unit = objective_unit(doc, &main.objective);
    let all: Vec<&Optimization> = std::iter::once(main).chain(r.comparison.iter()).collect();
    let mut f = Figure::new(
        id,
        format!("Optimizer convergence, case {name}"),
        Axis::new("Objective evaluations", "").from_zero(),
        Axis::new(format!("Best {} so far", main.objective), unit),
    )
    .caption(match drawn_as {
        Some(first) => format!("As [[fig:{first}]], for {} on case {name}.", main.objective),
        None => format!(
            "Best value of {} found so far against the distinct objective evaluations, per \
             generation, for each optimizer on case {name} (same objective, budget and seed).",
            main.objective
        ),
    });
    for (i, o) in all.iter().enumerate() {
        let mut pts: Vec<(f64, f64)> = Vec::new();
        for g in &o.history {
            if let Some(b) = g.best.filter(|b| b.is_finite()) {
                // A staircase: the best holds until the next generation improves it.
                if let Some(&(_, prev)) = pts.last() {
                    pts.push((g.evaluations as f64, prev));
                }
                pts.push((g.evaluations as f64, b));
            }
        }
        let color = PALETTE[i % PALETTE.len()];
        f = f.with_series(Series::line(optimizer_label(o), pts).color(color));
    }
    if let Some(holder) = doc.paper_optimum(name)
        && let Some(v) = doc
            .result(holder)
            .and_then(|p| p.objectives.get(&main.objective))
        && v.is_finite()
    {
        let last = all.iter().map(|o| o.evaluations as f64).fold(1.0, f64::max);
        f = f.with_series(
            Series::line(
                format!("paper's optimum ({holder})"),
                vec![(0.0, *v), (last, *v)],
            )
            .color(GREY)
            .dash(Dash::Dashed),
        );
    }
    let text = if all.len() >= 2 {
        let best = all
            .iter()
            .min_by(|a, b| a.best_objective.total_cmp(&b.best_objective))
            .expect("non-empty");
        let others: Vec<String> = all
            .iter()
            .filter(|o| !std::ptr::eq(**o, *best))
            .map(|o| {
                format!(
                    "{} {} after {}",
                    optimizer_label(o),
                    with_unit(o.best_objective, unit),
                    o.evaluations
                )
            })
            .collect();
        let worst = all
            .iter()
            .map(|o| o.best_objective)
            .fold(f64::NEG_INFINITY, f64::max);
        Some(format!(
            "On case {name} ({}), {} found the better design: {} after {} evaluations, against \
             {}{}.",
            main.objective,
            optimizer_label(best),
            with_unit(best.best_objective, unit),
            best.evaluations,
            and_list(&others),
            if worst > 0.0 && worst.is_finite() {
                format!(
                    " ({} % lower)",
                    sig(100.0 * (worst - best.best_objective) / worst, 2)
                )
            } else {
                String::new()
            }
        ))
    } else {
        None
    };
    (text, f)
}

/// The relief of gear `gear` (0 pinion, 1 gear) of each optimized case and its published
/// counterpart along the roll angle, from the TIF to the tip.
fn relief_figure(
    doc: &Doc,
    id: &str,
    gear: usize,
    which: &str,
    cases: &[(&str, &Optimization)],
) -> Figure {
    let roll = if gear == 0 {
        &doc.results.geometry.pinion.roll_angle_deg
    } else {
        &doc.results.geometry.gear.roll_angle_deg
    };
    let (lo, hi) = (roll.tif, roll.tip);
    let curve = |r: &Relief| -> Vec<(f64, f64)> {
        (0..=RELIEF_POINTS)
            .map(|i| {
                let deg = lo + (hi - lo) * i as f64 / RELIEF_POINTS as f64;
                (deg, r.at(deg.to_radians()) * 1e6)
            })
            .filter(|p| p.1.is_finite())
            .collect()
    };
    let mut f = Figure::new(
        id,
        format!("Optimal relief along the roll angle, {which}"),
        Axis::new(format!("Roll angle of the {which}"), "deg"),
        Axis::new("Material removed", "µm").from_zero(),
    );
    let mut names = Vec::new();
    let mut top: f64 = 1.0;
    for (name, _) in cases {
        let mut draw = vec![name.to_string()];
        if let Some(holder) = doc.paper_optimum(name) {
            draw.push(holder.to_string());
        }
        for n in draw {
            let Some(c) = doc.case(&n) else { continue };
            let pts = curve(&c.relief[gear]);
            top = pts.iter().map(|p| p.1).fold(top, f64::max);
            let label = match doc.paper_optimum_of(&n) {
                Some(of) => format!("{of} (paper)"),
                None => n.clone(),
            };
            names.push(label.clone());
            f = f.with_series(styled_line(label, pts, doc.style(&n)));
        }
    }
    // Landmarks of the design box: the SAP and the operating pitch point.
    for (x, _) in [(roll.sap, "SAP"), (roll.operating_pitch, "pitch")] {
        f = f.with_series(
            Series::line("", vec![(x, 0.0), (x, top)])
                .color(GREY)
                .dash(Dash::Dotted)
                .width(1),
        );
    }
    f.caption(format!(
        "Material removed from the {which} flank by the linear tip and root relief of each \
         optimized case{}, from the true involute form point ({}°) to the tip ({}°). Dotted: the \
         SAP ({}°) and the operating pitch point ({}°), the limits of the relief starts \
         (paper Table 1).",
        if names.iter().any(|n| n.ends_with("(paper)")) {
            " and of the paper's optimum (dashed)"
        } else {
            ""
        },
        sig(lo, 4),
        sig(hi, 4),
        sig(roll.sap, 4),
        sig(roll.operating_pitch, 4)
    ))
}
