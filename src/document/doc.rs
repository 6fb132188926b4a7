//! What every section reads: the run's cases and results ([`Doc`]), each case's style
//! throughout the figures, and the formatting of numbers and lists in running text.

use std::cell::RefCell;
use std::collections::BTreeSet;

use serde::Serialize;

use crate::dynamics::Sweep;
use crate::fe::ComplianceModel;
use crate::report::{Dash, Manifest, Marker, PALETTE, Rgb, format_sig};
use crate::results::{CaseResult, CaseRun, LoadResult, Results, RunData};
use crate::study::{CaseProfile, Load, Study};

/// How one case is drawn in every figure: the same colour, dash and marker throughout.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Style {
    pub(super) color: Rgb,
    pub(super) dash: Dash,
    pub(super) marker: Marker,
}

/// Marker shapes in the order cases take them.
pub(super) const MARKERS: [Marker; 4] = [
    Marker::Circle,
    Marker::Square,
    Marker::Triangle,
    Marker::Cross,
];

/// Case colours in the order cases take them: the report palette with black before sky blue,
/// which is too close to the first case's blue for two cases in one figure.
pub(super) const CASE_COLORS: [Rgb; 7] = [
    PALETTE[0], PALETTE[1], PALETTE[2], PALETTE[3], PALETTE[4], PALETTE[6], PALETTE[5],
];

/// Light grey for secondary lines (mesh edges, drawn samples).
pub(super) const GREY: Rgb = Rgb(150, 150, 150);

/// Everything the sections read, and the per-case styles.
pub(super) struct Doc<'a> {
    pub(super) study: &'a Study,
    pub(super) run: &'a RunData,
    pub(super) results: &'a Results,
    pub(super) manifest: &'a Manifest,
    /// Style per case, in run order.
    pub(super) styles: Vec<(String, Style)>,
    /// Figure and table ids handed out so far (kept unique).
    pub(super) ids: RefCell<BTreeSet<String>>,
}

impl<'a> Doc<'a> {
    pub(super) fn new(
        study: &'a Study,
        run: &'a RunData,
        results: &'a Results,
        manifest: &'a Manifest,
    ) -> Self {
        let mut doc = Doc {
            study,
            run,
            results,
            manifest,
            styles: Vec::new(),
            ids: RefCell::new(BTreeSet::new()),
        };
        // Cases that hold a published optimum share the colour of the case optimized in its
        // place and are dashed; all others take the palette in run order.
        let mut next = 0;
        let mut styles: Vec<(String, Style)> = Vec::new();
        for c in &run.cases {
            if doc.paper_optimum_of(&c.name).is_some() {
                continue;
            }
            let k = next;
            next += 1;
            styles.push((
                c.name.clone(),
                Style {
                    color: CASE_COLORS[k % CASE_COLORS.len()],
                    dash: if k < CASE_COLORS.len() {
                        Dash::Solid
                    } else {
                        Dash::Dotted
                    },
                    marker: MARKERS[k % MARKERS.len()],
                },
            ));
        }
        for c in &run.cases {
            if let Some(of) = doc.paper_optimum_of(&c.name) {
                let base = styles
                    .iter()
                    .find(|(n, _)| n == of)
                    .map(|(_, s)| *s)
                    .unwrap_or(Style {
                        color: GREY,
                        dash: Dash::Solid,
                        marker: Marker::Cross,
                    });
                styles.push((
                    c.name.clone(),
                    Style {
                        dash: Dash::Dashed,
                        ..base
                    },
                ));
            }
        }
        doc.styles = styles;
        doc
    }

    /// The style of case `name`.
    pub(super) fn style(&self, name: &str) -> Style {
        self.styles
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, s)| *s)
            .unwrap_or(Style {
                color: GREY,
                dash: Dash::Solid,
                marker: Marker::Circle,
            })
    }

    /// The finished cases in run order.
    pub(super) fn cases(&self) -> impl Iterator<Item = &'a CaseRun> + 'a {
        self.run.cases.iter()
    }

    pub(super) fn case(&self, name: &str) -> Option<&'a CaseRun> {
        self.run.case(name)
    }

    pub(super) fn result(&self, name: &str) -> Option<&'a CaseResult> {
        self.case(name).map(|c| &c.result)
    }

    /// Case `name`'s results at the load named `load`.
    pub(super) fn load(&self, name: &str, load: &str) -> Option<&'a LoadResult> {
        self.result(name)?.loads.iter().find(|l| l.name == load)
    }

    /// Case `name`'s perturbed-start sweep at `load`.
    pub(super) fn sweep(&self, name: &str, load: &str) -> Option<&'a Sweep> {
        self.load(name, load)?.sweep.as_ref()
    }

    /// The case that holds the published optimum of optimized case `name` (`study.paper.optima`),
    /// if it ran.
    pub(super) fn paper_optimum(&self, name: &str) -> Option<&'a str> {
        let paper = self.study.paper.as_ref()?;
        paper
            .optima
            .iter()
            .find(|(of, _)| of == name)
            .map(|(_, holder)| holder.as_str())
            .filter(|holder| self.case(holder).is_some())
    }

    /// The optimized case whose published optimum case `name` holds.
    pub(super) fn paper_optimum_of(&self, name: &str) -> Option<&'a str> {
        let paper = self.study.paper.as_ref()?;
        paper
            .optima
            .iter()
            .find(|(_, holder)| holder == name)
            .map(|(of, _)| of.as_str())
    }

    /// The first unmodified (pure involute) case that ran: the reference of every comparison.
    pub(super) fn unmodified(&self) -> Option<&'a CaseRun> {
        self.cases().find(|c| {
            self.study
                .case(&c.name)
                .is_some_and(|s| s.profile == CaseProfile::Unmodified)
        })
    }

    /// An earlier case with the same modifications (its STE and sweeps are the same): case F
    /// takes case D's.
    pub(super) fn same_profile_as(&self, name: &str) -> Option<&'a str> {
        let me = self.case(name)?;
        self.cases()
            .take_while(|c| c.name != name)
            .find(|c| c.relief == me.relief)
            .map(|c| c.name.as_str())
    }

    /// The study's load named `name`.
    pub(super) fn study_load(&self, name: &str) -> Option<&'a Load> {
        self.study.loads.iter().find(|l| l.name == name)
    }

    /// The nominal load: the study's first.
    pub(super) fn nominal(&self) -> Option<&'a Load> {
        self.study.loads.first()
    }

    /// "nominal, 470 N m".
    pub(super) fn load_label(&self, name: &str) -> String {
        match self.study_load(name) {
            Some(l) => format!("{}, {} N m", l.name, sig(l.torque, 4)),
            None => name.to_string(),
        }
    }

    /// Whether the paper's case letters and figure numbers apply: published values are given
    /// and the study has a case of that name.
    pub(super) fn paper_has(&self, name: &str) -> bool {
        self.study.paper.is_some() && self.case(name).is_some()
    }

    /// A unique id made of `parts`: lowercase, `[a-z0-9_-]` only.
    pub(super) fn id(&self, parts: &[&str]) -> String {
        let base = id_base(parts);
        let mut ids = self.ids.borrow_mut();
        let mut id = base.clone();
        let mut k = 2;
        while ids.contains(&id) {
            id = format!("{base}-{k}");
            k += 1;
        }
        ids.insert(id.clone());
        id
    }

    /// The id that [`Doc::id`] handed out first for `parts`, if it did.
    pub(super) fn given_id(&self, parts: &[&str]) -> Option<String> {
        let base = id_base(parts);
        self.ids.borrow().contains(&base).then_some(base)
    }
}

/// `parts` joined by '-', lowercase, other characters than `[a-z0-9_-]` as '-'.
fn id_base(parts: &[&str]) -> String {
    let base: String = parts
        .join("-")
        .chars()
        .map(|c| {
            let c = c.to_ascii_lowercase();
            if c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_' || c == '-' {
                c
            } else {
                '-'
            }
        })
        .collect();
    if base.is_empty() { "x".into() } else { base }
}

/// (x, y) pairs of the finite values, so that no NaN or failed point reaches a figure.
pub(super) fn finite_points(x: &[f64], y: &[Option<f64>]) -> Vec<(f64, f64)> {
    x.iter()
        .zip(y)
        .filter_map(|(&x, y)| y.map(|y| (x, y)))
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect()
}

/// The mean of the finite values, `None` if there are none.
pub(super) fn mean(values: impl IntoIterator<Item = f64>) -> Option<f64> {
    let (mut sum, mut n) = (0.0, 0usize);
    for v in values.into_iter().filter(|v| v.is_finite()) {
        sum += v;
        n += 1;
    }
    (n > 0).then(|| sum / n as f64)
}

/// The speed-averaged RMS of x̄ of a sweep (perturbed start, or the up sweep of a
/// continuation): `None` if a speed failed, as in the optimizer's objective.
pub(super) fn mean_rms(sweep: &Sweep) -> Option<f64> {
    sweep.mean_rms().ok().filter(|v| v.is_finite())
}

/// The highest RMS of x̄ of a sweep and its speed.
pub(super) fn peak_rms(sweep: &Sweep) -> Option<(f64, f64)> {
    finite_points(&sweep.rpm, &sweep.response.rms)
        .into_iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(n, r)| (r, n))
}

/// The pinion speed (rpm) at which the mesh frequency equals the natural frequency ω_n of
/// eq. (10): Ω = ω_m/ω_n = 1 with ω_m = z₁ · 2π n/60.
pub(super) fn resonance_rpm(sweep: &Sweep) -> f64 {
    60.0 * sweep.model.omega_n / (std::f64::consts::TAU * f64::from(sweep.model.pinion_teeth))
}

/// `x` with `sig` significant digits, "–" for `None`.
pub(super) fn opt(x: Option<f64>, digits: usize) -> String {
    x.map_or_else(|| "–".to_string(), |v| sig(v, digits))
}

/// `x` with `sig` significant digits, trailing zeros of the fraction dropped (470 N m, not
/// 470.0 N m; 1e8, not 1.00e8).
pub(super) fn sig(x: f64, sig: usize) -> String {
    trim_zeros(&format_sig(x, sig))
}

/// "470.0" → "470", "0.0150" → "0.015", "1.00e8" → "1e8"; other text unchanged.
pub(super) fn trim_zeros(s: &str) -> String {
    let (mantissa, exp) = match s.find('e') {
        Some(i) => s.split_at(i),
        None => (s, ""),
    };
    if !mantissa.contains('.') {
        return s.to_string();
    }
    let m = mantissa.trim_end_matches('0').trim_end_matches('.');
    format!("{m}{exp}")
}

/// `s` with its first letter in lower case unless the second is upper case too (an acronym):
/// "No profile modifications" → "no profile modifications", "STE ..." stays.
pub(super) fn lower_first(s: &str) -> String {
    let mut c = s.chars();
    match (c.next(), c.clone().next()) {
        (Some(f), Some(n)) if f.is_uppercase() && !n.is_uppercase() => {
            f.to_lowercase().collect::<String>() + c.as_str()
        }
        _ => s.to_string(),
    }
}

/// "a, b and c".
pub(super) fn and_list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

/// The smallest "nice" number (1, 2, 2.5 or 5 × 10^k) at or above `x` > 0: a shared axis end.
pub(super) fn nice_ceil(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 1.0;
    }
    let p = 10f64.powf(x.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|&v| v >= x * (1.0 - 1e-12))
        .unwrap_or(10.0 * p)
}

/// A serde enum's name as the study file spells it (`radau5`, `coarse`, `sus`).
pub(super) fn serde_name<T: Serialize>(v: &T) -> String {
    match serde_json::to_value(v) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(other) => other.to_string(),
        Err(_) => "?".into(),
    }
}

/// The model's name in running text.
pub(super) fn model_name(model: ComplianceModel) -> &'static str {
    match model {
        ComplianceModel::FiniteElement => "the finite-element model of the whole gear body",
        ComplianceModel::PotentialEnergy => {
            "the potential-energy method (teeth on their own foundations, uncoupled)"
        }
    }
}

/// The design case behind a Monte-Carlo case: the one it takes its modifications from, or
/// itself.
pub(super) fn design_of<'a>(doc: &'a Doc, case: &'a CaseRun) -> &'a str {
    match doc.study.case(&case.name).map(|c| &c.profile) {
        Some(CaseProfile::FromCase(other)) if doc.case(other).is_some() => other,
        _ => &case.name,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_ceil_rounds_up_to_one_two_five_steps() {
        assert_eq!(nice_ceil(0.84), 1.0);
        assert_eq!(nice_ceil(1.32), 2.0);
        assert_eq!(nice_ceil(2.1), 2.5);
        assert_eq!(nice_ceil(0.03), 0.05);
        assert_eq!(nice_ceil(5.0), 5.0);
        assert_eq!(nice_ceil(f64::NAN), 1.0);
    }

    #[test]
    fn finite_points_drop_failed_and_non_finite_values() {
        let p = finite_points(
            &[1.0, 2.0, 3.0, 4.0],
            &[Some(0.5), None, Some(f64::NAN), Some(2.0)],
        );
        assert_eq!(p, [(1.0, 0.5), (4.0, 2.0)]);
        assert_eq!(mean([1.0, f64::NAN, 3.0]), Some(2.0));
        assert_eq!(mean([]), None);
    }

    #[test]
    fn lower_first_keeps_acronyms() {
        assert_eq!(
            lower_first("No profile modifications"),
            "no profile modifications"
        );
        assert_eq!(lower_first("STE peak-to-peak"), "STE peak-to-peak");
        assert_eq!(lower_first(""), "");
    }

    #[test]
    fn trailing_zeros_of_the_fraction_are_dropped() {
        assert_eq!(sig(470.0, 4), "470");
        assert_eq!(sig(0.0150, 3), "0.015");
        assert_eq!(sig(1e8, 3), "1e8");
        assert_eq!(sig(2.5e-5, 3), "2.5e-5");
        assert_eq!(sig(25000.0, 5), "25000");
        assert_eq!(sig(310.2, 4), "310.2");
        assert_eq!(opt(None, 3), "–");
        assert_eq!(trim_zeros("100"), "100");
    }

    #[test]
    fn and_list_joins_with_commas_and_and() {
        let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
        assert_eq!(and_list(&s(&[])), "");
        assert_eq!(and_list(&s(&["A"])), "A");
        assert_eq!(and_list(&s(&["A", "B", "C"])), "A, B and C");
    }
}
