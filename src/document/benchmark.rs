//! The optimizer benchmark as text, tables and figures: quoted in the report's optimization
//! section and written into BENCHMARKS.md by `examples/optimizer_benchmark.rs`, from the same
//! numbers ([`crate::optimize::benchmark`]).

use crate::optimize::MethodName;
use crate::optimize::benchmark::{Comparison, MethodRuns};
use crate::report::{Axis, Dash, Figure, PALETTE, Series, Table};
use crate::results::CaseBenchmark;
use crate::study::Study;

use super::doc::{and_list, sig};

/// The benchmark's paragraphs, tables and figures, in reading order.
pub struct BenchmarkDocument {
    /// What was run, then one paragraph per case.
    pub paragraphs: Vec<String>,
    /// Final objectives; targets; rank-sum tests.
    pub tables: Vec<Table>,
    /// One ECDF per case.
    pub figures: Vec<Figure>,
}

/// How the targets read in text, in [`Comparison::targets`] order; the first is completed by
/// the reference method's name.
fn target_label(c: &Comparison, k: usize) -> String {
    match k {
        0 => format!(
            "{} median",
            c.runs.first().map_or("reference".into(), label)
        ),
        1 => "best + 1 %".into(),
        _ => "best + 5 %".into(),
    }
}

/// Dash of each target's ECDF.
const TARGET_DASH: [Dash; 3] = [Dash::Solid, Dash::Dotted, Dash::Dashed];

fn unit(study: &Study, objective: &str) -> &'static str {
    match study.objectives.get(objective).map(|o| o.kind.unit()) {
        Some("µm") => " µm",
        Some("MPa") => " MPa",
        _ => "",
    }
}

/// "GA", or "fast (GA)" when the study's name differs from the method.
fn label(r: &MethodRuns) -> String {
    if r.optimizer == r.method.key() {
        r.method.label().to_string()
    } else {
        format!("{} ({})", r.optimizer, r.method.label())
    }
}

/// The median of `v` (non-empty).
fn median(v: &[f64]) -> f64 {
    crate::stats::quantile(v.to_vec(), 0.5).expect("non-empty")
}

/// The document of `benchmarks`, figure ids prefixed with `benchmark-ecdf-`.
pub fn document(study: &Study, benchmarks: &[CaseBenchmark]) -> BenchmarkDocument {
    let mut paragraphs = Vec::new();
    let Some(first) = benchmarks.first() else {
        return BenchmarkDocument {
            paragraphs,
            tables: Vec::new(),
            figures: Vec::new(),
        };
    };
    let c = &first.comparison;
    let names: Vec<String> = c
        .runs
        .iter()
        .filter(|r| r.budget == c.budgets[0])
        .map(label)
        .collect();
    let cases: Vec<String> = benchmarks
        .iter()
        .map(|b| format!("{} ({})", b.case, b.objective))
        .collect();
    let budgets: Vec<String> = c.budgets.iter().map(|b| b.to_string()).collect();
    let ga_note = c
        .runs
        .iter()
        .find(|r| r.method == MethodName::Ga)
        .and_then(|r| match &study.optimizers.get(&r.optimizer) {
            Some(crate::optimize::Method::Ga(g)) => Some(format!(
                " The GA keeps its population of {} and runs ⌊budget/{}⌋ − 1 generations.",
                g.n_pop, g.n_pop
            )),
            _ => None,
        })
        .unwrap_or_default();
    paragraphs.push(format!(
        "The optimizer benchmark runs {} from {} seeds each ({} … {}) at budgets of {} \
         requested points, on the objective and design space of {}, with each case's random \
         streams (the run from the study's seed repeats the case's own optimization).{ga_note} \
         Three targets are set per objective: the median final objective of {} at {} requests, \
         and 1 % and 5 % above the best value any run reached; the evaluations a run needs to \
         reach them are counted in distinct objective evaluations, the cost. Each pair of \
         methods is compared by the two-sided Wilcoxon–Mann–Whitney rank-sum test of their \
         final objectives (exact when no values tie, else the normal approximation with tie \
         correction).",
        and_list(&names),
        c.seeds.len(),
        c.seeds[0],
        c.seeds[c.seeds.len() - 1],
        and_list(&budgets),
        and_list(&cases),
        names[0],
        c.budgets[0],
    ));
    for b in benchmarks {
        paragraphs.push(case_text(study, b));
    }
    BenchmarkDocument {
        paragraphs,
        tables: vec![
            finals_table(study, benchmarks),
            targets_table(study, benchmarks),
            tests_table(benchmarks),
        ],
        figures: benchmarks.iter().map(|b| ecdf(study, b)).collect(),
    }
}

/// Medians, the reference median reached by the others and at what share of its cost, and
/// the small budget.
fn case_text(study: &Study, b: &CaseBenchmark) -> String {
    let c = &b.comparison;
    let u = unit(study, &b.objective);
    let full = c.budgets[0];
    let at = |budget: usize| -> Vec<&MethodRuns> {
        c.runs.iter().filter(|r| r.budget == budget).collect()
    };
    let medians = |budget: usize| -> Vec<String> {
        at(budget)
            .iter()
            .map(|r| format!("{} {}", label(r), sig(r.quartiles[1], 4)))
            .collect()
    };
    let runs = at(full);
    let reference = runs[0];
    let reference_cost = median(
        &reference
            .evaluations
            .iter()
            .map(|&e| e as f64)
            .collect::<Vec<_>>(),
    );
    let lowest = runs
        .iter()
        .map(|r| r.quartiles[1])
        .fold(f64::INFINITY, f64::min);
    let best: Vec<String> = runs
        .iter()
        .filter(|r| r.quartiles[1] == lowest)
        .map(|r| label(r))
        .collect();
    let mut text = format!(
        "Case {}'s objective ({}): at {full} requests the median final objectives are {}{u}; \
         {}.",
        b.case,
        b.objective,
        and_list(&medians(full)),
        if best.len() == 1 {
            format!("the lowest median is {}'s", best[0])
        } else {
            format!("{} share the lowest median", and_list(&best))
        }
    );
    let reach: Vec<String> = runs[1..]
        .iter()
        .map(|r| match r.median_hit(0) {
            Some(e) => format!(
                "{} after a median of {} evaluations ({} % of the {}'s {})",
                label(r),
                sig(e, 3),
                sig(100.0 * e / reference_cost, 2),
                label(reference),
                sig(reference_cost, 4)
            ),
            None => format!(
                "{} in fewer than half its runs ({} of {})",
                label(r),
                r.hits[0].iter().flatten().count(),
                r.hits[0].len()
            ),
        })
        .collect();
    if !reach.is_empty() {
        let fastest = runs[1..]
            .iter()
            .filter_map(|r| r.median_hit(0).map(|e| (r, e)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        text += &format!(
            " {}'s median final objective, {}{u}, is reached by {}.",
            label(reference),
            sig(c.targets[0].value, 4),
            and_list(&reach)
        );
        text += &match fastest {
            Some((r, e)) if e <= 0.1 * reference_cost => format!(
                " So {} needs at most 10 % of the {}'s evaluations for the {}'s result.",
                label(r),
                label(reference),
                label(reference)
            ),
            Some((r, e)) => format!(
                " The fastest, {}, needs {} % of the {}'s evaluations for it, not the 10 % \
                 aimed at.",
                label(r),
                sig(100.0 * e / reference_cost, 2),
                label(reference)
            ),
            None => " No other method reaches it in most runs.".to_string(),
        };
    }
    for &small in &c.budgets[1..] {
        let reached: Vec<String> = at(small)
            .iter()
            .map(|r| format!("{} {}", label(r), r.hits[0].iter().flatten().count()))
            .collect();
        text += &format!(
            " At {small} requests the medians are {}{u}; runs reaching the {}'s median of the \
             full budget: {} of {}.",
            and_list(&medians(small)),
            label(reference),
            and_list(&reached),
            c.seeds.len()
        );
    }
    text
}

/// Quartiles of the final objective per case, method and budget.
fn finals_table(study: &Study, benchmarks: &[CaseBenchmark]) -> Table {
    let mut t = Table::new(
        "benchmark-finals",
        "Optimizer benchmark: final objective over the seeds, per case, method and budget.",
        vec![
            "Case (objective)".into(),
            "Method".into(),
            "Budget".into(),
            "Q1".into(),
            "Median".into(),
            "Q3".into(),
            "Best".into(),
            "Evaluations (median)".into(),
        ],
    );
    for b in benchmarks {
        for r in &b.comparison.runs {
            let best = r.finals.iter().copied().fold(f64::INFINITY, f64::min);
            let evaluations: Vec<f64> = r.evaluations.iter().map(|&e| e as f64).collect();
            t = t.row(vec![
                format!("{} ({}{})", b.case, b.objective, unit(study, &b.objective)),
                label(r),
                r.budget.to_string(),
                sig(r.quartiles[0], 4),
                sig(r.quartiles[1], 4),
                sig(r.quartiles[2], 4),
                sig(best, 4),
                sig(median(&evaluations), 4),
            ]);
        }
    }
    t.note(
        "Budget: points an optimizer may request (repeats, served from memory, included). \
         Evaluations: distinct objective evaluations, the cost. Quartiles of type 7.",
    )
}

/// Per case and target: for each method at the full budget, the runs that reached it and the
/// median evaluations they needed.
fn targets_table(study: &Study, benchmarks: &[CaseBenchmark]) -> Table {
    let first = &benchmarks[0].comparison;
    let full = first.budgets[0];
    let methods: Vec<&MethodRuns> = first.runs.iter().filter(|r| r.budget == full).collect();
    let mut header = vec!["Case".into(), "Target".into()];
    header.extend(methods.iter().map(|r| label(r)));
    let mut t = Table::new(
        "benchmark-targets",
        format!(
            "Optimizer benchmark at {full} requests: runs that reached each target, and the \
             median over the seeds of the evaluations to it."
        ),
        header,
    );
    for b in benchmarks {
        let c = &b.comparison;
        for (k, target) in c.targets.iter().enumerate() {
            let mut row = vec![
                b.case.clone(),
                format!(
                    "{} = {}{}",
                    target_label(c, k),
                    sig(target.value, 4),
                    unit(study, &b.objective)
                ),
            ];
            for m in &methods {
                let Some(r) = c.runs_of(&m.optimizer, full) else {
                    row.push("–".into());
                    continue;
                };
                let hit = r.hits[k].iter().flatten().count();
                row.push(format!(
                    "{hit}/{}, {}",
                    r.hits[k].len(),
                    r.median_hit(k)
                        .map_or_else(|| "–".to_string(), |e| sig(e, 3))
                ));
            }
            t = t.row(row);
        }
    }
    t.note(
        "Cells: runs that reached the target / runs, median evaluations to reach it (misses \
         count as infinite; – when more than half the runs missed). \"Best\": the lowest final \
         objective of any run of the case, any method and budget.",
    )
}

/// The rank-sum tests, the lower median named.
fn tests_table(benchmarks: &[CaseBenchmark]) -> Table {
    let first = &benchmarks[0].comparison;
    let pairs: Vec<(String, String)> = first
        .tests
        .iter()
        .filter(|t| t.budget == first.budgets[0])
        .map(|t| (t.a.clone(), t.b.clone()))
        .collect();
    let name = |c: &Comparison, o: &str| {
        c.runs
            .iter()
            .find(|r| r.optimizer == o)
            .map_or(o.to_string(), label)
    };
    let mut header = vec!["Case".into(), "Budget".into()];
    header.extend(
        pairs
            .iter()
            .map(|(a, b)| format!("{} – {}", name(first, a), name(first, b))),
    );
    let mut t = Table::new(
        "benchmark-tests",
        "Optimizer benchmark: two-sided rank-sum tests of the final objectives, per pair of \
         methods; each cell names the method with the lower median and gives p.",
        header,
    );
    for b in benchmarks {
        let c = &b.comparison;
        for &budget in &c.budgets {
            let mut row = vec![b.case.clone(), budget.to_string()];
            for (a, bb) in &pairs {
                let cell = c
                    .tests
                    .iter()
                    .find(|t| t.budget == budget && &t.a == a && &t.b == bb)
                    .and_then(|t| {
                        let ma = c.runs_of(a, budget)?.quartiles[1];
                        let mb = c.runs_of(bb, budget)?.quartiles[1];
                        let lower = if ma < mb {
                            name(c, a)
                        } else if mb < ma {
                            name(c, bb)
                        } else {
                            "equal medians".to_string()
                        };
                        Some(format!(
                            "{lower}, p = {}{}",
                            sig(t.test.p, 2),
                            if t.test.exact { "" } else { " (normal)" }
                        ))
                    })
                    .unwrap_or_else(|| "–".into());
                row.push(cell);
            }
            t = t.row(row);
        }
    }
    t.note(
        "p below 0.05: the two methods' final objectives differ beyond what the seeds' spread \
         explains. \"(normal)\": values tie, normal approximation.",
    )
}

/// The ECDF of the evaluations to each target at the full budget, one line per method and
/// target (colour: method, dash: target).
fn ecdf(study: &Study, b: &CaseBenchmark) -> Figure {
    let c = &b.comparison;
    let full = c.budgets[0];
    let u = unit(study, &b.objective);
    let mut f = Figure::new(
        format!("benchmark-ecdf-{}", b.case.to_ascii_lowercase()),
        format!(
            "Evaluations to reach the targets, case {}'s objective ({})",
            b.case, b.objective
        ),
        Axis::new("Distinct objective evaluations", "")
            .log()
            .range(10.0, full as f64),
        Axis::new("Share of runs at or below the target", "").range(0.0, 1.0),
    );
    let mut missing = Vec::new();
    let runs: Vec<&MethodRuns> = c.runs.iter().filter(|r| r.budget == full).collect();
    for (i, r) in runs.iter().enumerate() {
        for (k, &dash) in TARGET_DASH.iter().enumerate().take(c.targets.len()) {
            let steps = r.ecdf(k);
            let name = format!("{}, {}", label(r), target_label(c, k));
            if steps.is_empty() {
                missing.push(name);
                continue;
            }
            let mut pts = vec![(10f64.min(steps[0].0), 0.0)];
            for &(e, share) in &steps {
                let last = pts.last().expect("started").1;
                pts.push((e, last));
                pts.push((e, share));
            }
            let top = pts.last().expect("a step").1;
            pts.push((full as f64, top));
            f = f.with_series(
                Series::line(name, pts)
                    .color(PALETTE[i % PALETTE.len()])
                    .dash(dash),
            );
        }
    }
    let dash = ["solid", "dotted", "dashed"];
    let targets: Vec<String> = c
        .targets
        .iter()
        .enumerate()
        .map(|(k, t)| {
            format!(
                "{}: {} = {}{u}",
                dash[k],
                target_label(c, k),
                sig(t.value, 4)
            )
        })
        .collect();
    f.caption(format!(
        "Share of the {} runs of each method at {full} requests whose best objective so far \
         has reached a target, against the distinct evaluations spent (log scale). Colour: \
         the method; line: the target ({}). The further left and the higher a line, the \
         cheaper and surer the target.{}",
        c.seeds.len(),
        and_list(&targets),
        if missing.is_empty() {
            String::new()
        } else {
            format!(" Never reached, so not drawn: {}.", and_list(&missing))
        }
    ))
}

/// The benchmark as BENCHMARKS.md quotes it (`examples/optimizer_benchmark.rs`): its text and
/// tables in Markdown, figures linked as `{figure_dir}/<id>.svg`, and (file name, SVG) of each
/// figure.
pub fn markdown(
    study: &Study,
    benchmarks: &[CaseBenchmark],
    figure_dir: &str,
) -> Result<(String, Vec<(String, String)>), crate::report::FigureError> {
    let doc = document(study, benchmarks);
    let mut markdown = String::new();
    for p in &doc.paragraphs {
        markdown += &format!("{p}\n\n");
    }
    for t in &doc.tables {
        markdown += &format!("**{}**\n\n", t.caption);
        markdown += &format!("| {} |\n", t.header.join(" | "));
        markdown += &format!("|{}\n", "---|".repeat(t.header.len()));
        for row in &t.rows {
            markdown += &format!("| {} |\n", row.join(" | "));
        }
        markdown += &format!("\n*{}*\n\n", t.note);
    }
    let mut figures = Vec::new();
    for f in &doc.figures {
        let svg = f.to_svg()?;
        let file = format!("{}.svg", f.id);
        markdown += &format!("![{}]({figure_dir}/{file})\n\n*{}*\n\n", f.title, f.caption);
        figures.push((file, svg));
    }
    Ok((markdown, figures))
}
