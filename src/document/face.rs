//! Across the face width (beyond the paper): the cases analysed at misalignments
//! (`cases.*.misalignments_um`) by the slice model ([`crate::contact::FaceEvaluator`]). The
//! contact pattern (the mesh line load over the pinion angle and the face) of one case and load
//! in the main text, the others in an appendix; K_Hβ per load and misalignment beside ISO
//! 6336-1's method C value for a straight face; the lead modification of the optimized cases;
//! and what a lead crowning buys under tilt and costs aligned, read from the results.

use crate::contact::{FaceResult, iso_face_load_factor};
use crate::report::{Axis, Figure, LegendPosition, Rgb, Section, Series, Table};
use crate::results::{CaseRun, LeadTable};

use super::appendix::Appendix;
use super::doc::{Doc, and_list, nice_ceil, sig};
use super::fourier::{TABLE_HARMONICS, harmonic_mean};

/// Viridis at 8 evenly spaced points: its lightness rises monotonically, so the levels stay in
/// order in grayscale too.
const LEVELS: [Rgb; 8] = [
    Rgb(68, 1, 84),
    Rgb(70, 50, 126),
    Rgb(54, 92, 141),
    Rgb(39, 127, 142),
    Rgb(31, 161, 135),
    Rgb(74, 193, 109),
    Rgb(160, 218, 57),
    Rgb(253, 231, 37),
];

/// The cases with results across the face, in run order.
fn analysed<'a>(doc: &Doc<'a>) -> Vec<&'a CaseRun> {
    doc.cases()
        .filter(|c| c.result.loads.iter().any(|l| !l.misaligned.is_empty()))
        .collect()
}

/// The case's face result at `load` and the misalignment `tilt_um` (µm).
fn at<'a>(case: &'a CaseRun, load: &str, tilt_um: f64) -> Option<&'a FaceResult> {
    let shift = lead_tilt_um(case);
    case.result
        .loads
        .iter()
        .find(|l| l.name == load)?
        .misaligned
        .iter()
        .find(|f| (f.tilt_um - shift - tilt_um).abs() < 1e-6)
}

/// The gears' helix slope deviations (µm), which the tilt of a face result includes.
fn lead_tilt_um(case: &CaseRun) -> f64 {
    case.result
        .lead
        .as_ref()
        .map_or(0.0, |t| t.pinion.f_hb_um + t.gear.f_hb_um)
}

/// The misalignments (µm) the case was analysed at, in the study's order.
fn misalignments_um(case: &CaseRun) -> Vec<f64> {
    let shift = lead_tilt_um(case);
    case.result
        .loads
        .first()
        .map(|l| l.misaligned.iter().map(|f| f.tilt_um - shift).collect())
        .unwrap_or_default()
}

/// The section; `None` when no case was analysed across the face.
pub(super) fn section(doc: &Doc) -> Option<Section> {
    let cases = analysed(doc);
    let first = *cases.first()?;
    let crowned = cases.iter().copied().find(|c| c.result.lead.is_some());
    let straight = cases.iter().copied().find(|c| c.result.lead.is_none());
    let shown = crowned.unwrap_or(first);
    let loads: Vec<&str> = shown.result.loads.iter().map(|l| l.name.as_str()).collect();
    let main_load = doc
        .nominal()
        .map(|l| l.name.as_str())
        .filter(|n| loads.contains(n))
        .or(loads.first().copied())?;
    let tilts = misalignments_um(shown);
    let largest = tilts.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let face = &doc.study.ste.face;
    let mut s = Section::new("Across the face width: lead crowning against misalignment");
    let coupling = match face.coupling {
        crate::contact::FaceCoupling::Independent => {
            "independent of each other, as ISO 6336-1's method C assumes".to_string()
        }
        crate::contact::FaceCoupling::Pasternak { length } => format!(
            "coupled by a Pasternak foundation of coupling length {} mm",
            sig(length * 1e3, 3)
        ),
        crate::contact::FaceCoupling::Influence { length } => format!(
            "coupled by a sech influence function along the face of length {} mm, fitted to \
             a 3D elastic tooth",
            sig(length * 1e3, 3)
        ),
    };
    // One colour scale for every pattern, so that the figures compare: the line load over its
    // mean, whose largest value is K_Hβ.
    let drawn: Vec<(&CaseRun, &str)> = cases
        .iter()
        .flat_map(|c| c.result.loads.iter().map(move |l| (*c, l.name.as_str())))
        .collect();
    let peak = drawn
        .iter()
        .filter_map(|(c, l)| at(c, l, largest))
        .map(|f| f.k_h_beta_max)
        .fold(0.0, f64::max);
    let step = level_step(peak);
    let main_id = doc.id(&["face", &shown.name, main_load]);
    s = s.text(format!(
        "Not in the paper. The cases {} are also analysed across the face: the loaded face is \
         cut into {} slices, {coupling}; each slice is a plane contact with the FE compliance \
         per unit width, and one complementarity solve loads every slice of every pair. A \
         misalignment f_ma tilts the flanks over the face in the plane of action and closes \
         them at one end. [[fig:{main_id}]] shows where the load goes for {} at {} and \
         f_ma = {} µm. {}",
        and_list(&cases.iter().map(|c| c.name.clone()).collect::<Vec<_>>()),
        face.slices,
        shown.name,
        doc.load_label(main_load),
        sig(largest, 3),
        findings(doc, (crowned, straight), main_load, &tilts)
    ));
    for (case, load) in &drawn {
        let Some(f) = at(case, load, largest) else {
            continue;
        };
        let id = if case.name == shown.name && *load == main_load {
            main_id.clone()
        } else {
            doc.id(&["face", &case.name, load])
        };
        let fig = pattern(doc, (id, case, load), (f, largest), step);
        s = if case.name == shown.name && *load == main_load {
            s.figure(fig)
        } else {
            s.figure_in(Appendix::Face, fig)
        };
    }
    s = s.table(k_table(doc, &cases));
    if let Some(text) = iso_check(&cases) {
        s = s.text(text);
    }
    Some(s)
}

/// The STE of `case` at `load` on the aligned face: its face result at zero misalignment, else
/// the load's own STE where the load is not misaligned.
fn aligned<'a>(case: &'a CaseRun, load: &str) -> Option<&'a crate::contact::SteResult> {
    at(case, load, 0.0).map(|f| &f.ste).or_else(|| {
        let l = case.result.loads.iter().find(|l| l.name == load)?;
        l.face.is_none().then_some(&l.ste)
    })
}

/// ISO 6336-1's K_Hβ (method C) for the net tilt `tilt_um` (µm) of a straight face of width
/// `b` (m) at force `force` (N) on a mesh of stiffness `k` (N/m).
fn iso(tilt_um: f64, k: f64, b: f64, force: f64) -> f64 {
    iso_face_load_factor(tilt_um * 1e-6, k / b, b, force)
}

/// The face width (m) of a face result: twice its first slice centre times the slices.
fn face_width(f: &FaceResult) -> f64 {
    2e-3 * f.face_position_mm.first().copied().unwrap_or(0.0) * f.face_slices as f64
}

/// Where the slice model departs from ISO 6336-1's formula, read from the straight cases: at
/// each tilted position with one pair in contact, K_Hβ against ISO's value at that position's
/// aligned stiffness k(θ) = F/δ(θ); and how many of the worst positions share the load between
/// pairs. `None` without a straight case at a tilt.
fn iso_check(cases: &[&CaseRun]) -> Option<String> {
    let (mut single, mut shared, mut rows) = (0.0_f64, 0, 0);
    let mut any = false;
    for case in cases.iter().filter(|c| c.result.lead.is_none()) {
        for l in &case.result.loads {
            let Some(flat) = aligned(case, &l.name) else {
                continue;
            };
            for f in l.misaligned.iter().filter(|f| f.tilt_um != 0.0) {
                let b = face_width(f);
                let pairs = |p: usize| f.ste.load_share[p].iter().filter(|&&x| x > 0.0).count();
                for (p, (&k, &kh)) in flat.k_n_per_m.iter().zip(&f.k_h_beta).enumerate() {
                    if pairs(p) == 1 {
                        any = true;
                        let reference = iso(f.tilt_um, k, b, f.ste.force_n);
                        single = single.max((kh / reference - 1.0).abs());
                    }
                }
                let worst = f
                    .k_h_beta
                    .iter()
                    .enumerate()
                    .max_by(|a, b| a.1.total_cmp(b.1))
                    .map(|(p, _)| p);
                rows += 1;
                shared += usize::from(worst.is_some_and(|p| pairs(p) > 1));
            }
        }
    }
    any.then(|| {
        format!(
            "Why K_Hβ departs from ISO 6336-1's value: ISO's formula takes one pair of flanks of \
             one linear stiffness. Where one pair carries the load, the slice model's K_Hβ at \
             each position is within {} % of the formula at that position's own stiffness \
             k(θ) = F/δ(θ) of the aligned face. The worst position of {shared} of the {rows} \
             tilted rows of straight faces has two pairs sharing the load, which one stiffness \
             of one pair does not describe.",
            sig(100.0 * single, 2)
        )
    })
}

/// The width of a colour level of the contact patterns (in units of the mean line load): the
/// finest of 1/8, 1/4, 1/2, 1 whose 8 levels reach `peak` (the largest K_Hβ drawn) within 2 %,
/// so that a K_Hβ of 2.003 keeps levels of 1/4; the last level is open upwards.
fn level_step(peak: f64) -> f64 {
    [0.125, 0.25, 0.5, 1.0]
        .into_iter()
        .find(|s| s * LEVELS.len() as f64 >= peak * 0.98)
        .unwrap_or(nice_ceil(peak / LEVELS.len() as f64))
}

/// The contact pattern of `case` at `load` from its face result `f` at misalignment
/// `tilt_um`: one cell per position and slice, coloured by the mesh line load over its mean
/// F/b in 8 levels of width `level`.
fn pattern(
    doc: &Doc,
    (id, case, load): (String, &CaseRun, &str),
    (f, tilt_um): (&FaceResult, f64),
    level: f64,
) -> Figure {
    let n = f.face_slices;
    let width = 1e3 * face_width(f);
    let mean = f.ste.force_n / width;
    let cycle = 360.0 / f64::from(doc.study.pair.gears[0].teeth());
    let step = cycle / f.ste.positions as f64;
    let mut levels: Vec<Vec<[(f64, f64); 2]>> = vec![Vec::new(); LEVELS.len()];
    for (theta, q) in f.ste.pinion_angle_rad.iter().zip(&f.line_load_n_per_mm) {
        let x = theta.to_degrees();
        for (s, &load) in q.iter().enumerate() {
            if load <= 0.0 {
                continue;
            }
            let k = ((load / mean / level) as usize).min(LEVELS.len() - 1);
            let y = s as f64 * width / n as f64;
            levels[k].push([(x - 0.5 * step, y), (x + 0.5 * step, y + width / n as f64)]);
        }
    }
    let mut fig = Figure::new(
        id,
        format!(
            "Contact pattern of {} at {}, f_ma = {} µm",
            case.name,
            doc.load_label(load),
            sig(tilt_um, 3)
        ),
        Axis::new("Pinion rotation θ₁", "deg").range(-0.5 * step, cycle - 0.5 * step),
        Axis::new("Position across the face", "mm").range(0.0, width),
    )
    .caption(format!(
        "Mesh line load (all pairs in contact, along the line of action) over one mesh cycle \
         ({} positions) and across the face ({} slices), in units of its mean F/b = {} N/mm at \
         this load; the legend is the colour scale, the same in every contact pattern of this \
         report; blank: no load. Light cells at one end and dark at the other: the tilt has \
         closed the flanks at the light end. K_Hβ = {}: the largest line load over F/b, at the \
         worst position, the slices extrapolated to the ends of the face.",
        f.ste.positions,
        n,
        sig(mean, 3),
        sig(f.k_h_beta_max, 3)
    ))
    .legend(LegendPosition::Right);
    for (k, cells) in levels.iter().enumerate().rev() {
        let name = if k + 1 == LEVELS.len() {
            format!("≥ {} × F/b", sig(k as f64 * level, 3))
        } else {
            format!(
                "{}–{} × F/b",
                sig(k as f64 * level, 3),
                sig((k + 1) as f64 * level, 3)
            )
        };
        fig = fig.with_series(Series::cells(name, cells).color(LEVELS[k]));
    }
    fig
}

/// K_Hβ, the STE's harmonics and peak-to-peak of every analysed case at every load and
/// misalignment, with ISO 6336-1's method C value for a straight face beside K_Hβ.
fn k_table(doc: &Doc, cases: &[&CaseRun]) -> Table {
    let mut t = Table::new(
        doc.id(&["face", "k-h-beta"]),
        "The face load factor K_Hβ and the STE at every load and misalignment",
        vec![
            "case".into(),
            "load".into(),
            "f_ma (µm)".into(),
            "K_Hβ".into(),
            "K_Hβ, ISO 6336-1 method C".into(),
            format!("STE harmonics 1–{TABLE_HARMONICS}, mean (µm)"),
            "STE peak-to-peak (µm)".into(),
        ],
    )
    .note(
        "K_Hβ: the largest line load over the mean (F/b), at the worst position of the mesh \
         cycle. ISO 6336-1 method C: x = F_βy c_γβ b/(2F_m), K_Hβ = 1 + x for x ≤ 1 and 2√x \
         beyond, with F_βy the net tilt (no running-in allowance), c_γβ = k₀/b from this \
         analysis' mean mesh stiffness k₀ of the aligned face (F/δ averaged over the mesh \
         cycle) and F_m the force along the line of action; it holds for a straight face \
         only, so it is given for the cases without lead modification.",
    );
    for case in cases {
        let straight = case.result.lead.is_none();
        for l in &case.result.loads {
            for f in &l.misaligned {
                let iso = aligned(case, &l.name)
                    .filter(|_| straight)
                    .map(|a| iso(f.tilt_um, a.k0_n_per_m, face_width(f), f.ste.force_n));
                t = t.row(vec![
                    case.name.clone(),
                    l.name.clone(),
                    sig(f.tilt_um - lead_tilt_um(case), 3),
                    format!("{:.3}", f.k_h_beta_max),
                    iso.map_or("–".into(), |k| format!("{k:.3}")),
                    harmonic_mean(&f.ste, TABLE_HARMONICS)
                        .map_or("–".into(), |h| format!("{h:.4}")),
                    format!("{:.3}", f.ste.peak_to_peak_um),
                ]);
            }
        }
    }
    t
}

/// The lead of `case` in words: the gears' crownings, end reliefs and slope deviations.
fn lead_words(lead: &LeadTable) -> String {
    let gear = |name: &str, g: &crate::results::GearLeadTable| {
        let mut parts = Vec::new();
        if g.crowning_um > 0.0 {
            parts.push(format!("crowning {} µm", sig(g.crowning_um, 3)));
        }
        for (e, end) in g.end_relief.iter().zip(["first", "second"]) {
            if e.magnitude_um > 0.0 && e.length_mm > 0.0 {
                parts.push(format!(
                    "{end}-end relief {} µm over {} mm",
                    sig(e.magnitude_um, 3),
                    sig(e.length_mm, 3)
                ));
            }
        }
        if g.f_hb_um != 0.0 {
            parts.push(format!("f_Hβ {} µm", sig(g.f_hb_um, 3)));
        }
        if parts.is_empty() {
            format!("{name} none")
        } else {
            format!("{name} {}", parts.join(", "))
        }
    };
    format!(
        "{}; {}",
        gear("pinion", &lead.pinion),
        gear("gear", &lead.gear)
    )
}

/// What the crowned case's lead buys under the largest tilt and costs aligned, against the
/// straight case, at `load`; empty without both.
fn findings(
    doc: &Doc,
    (crowned, straight): (Option<&CaseRun>, Option<&CaseRun>),
    load: &str,
    tilts: &[f64],
) -> String {
    let (Some(c), Some(d)) = (crowned, straight) else {
        return String::new();
    };
    let Some(lead) = &c.result.lead else {
        return String::new();
    };
    let (Some(&aligned), Some(&tilted)) = (
        tilts.iter().min_by(|a, b| a.abs().total_cmp(&b.abs())),
        tilts.iter().max_by(|a, b| a.abs().total_cmp(&b.abs())),
    ) else {
        return String::new();
    };
    // Mean of the harmonics over the loads at one misalignment.
    let harmonics = |case: &CaseRun, tilt: f64| {
        super::doc::mean(
            case.result
                .loads
                .iter()
                .filter_map(|l| at(case, &l.name, tilt))
                .filter_map(|f| harmonic_mean(&f.ste, TABLE_HARMONICS)),
        )
    };
    let k = |case: &CaseRun, tilt: f64| at(case, load, tilt).map(|f| f.k_h_beta_max);
    let (Some(kc0), Some(kd0), Some(kct), Some(kdt)) =
        (k(c, aligned), k(d, aligned), k(c, tilted), k(d, tilted))
    else {
        return String::new();
    };
    let (Some(hc0), Some(hd0), Some(hct), Some(hdt)) = (
        harmonics(c, aligned),
        harmonics(d, aligned),
        harmonics(c, tilted),
        harmonics(d, tilted),
    ) else {
        return String::new();
    };
    let than = |a: f64, b: f64| if a < b { "below" } else { "above" };
    let mut text = format!(
        "{} optimizes the profile and the lead together (lead: {}). At f_ma = {} µm and {} its \
         K_Hβ is {:.2} against {:.2} for {}, and the mean of STE harmonics 1–{TABLE_HARMONICS} \
         over the loads is {} µm, {} {}'s {} µm. Aligned (f_ma = {} µm) the crowning costs load \
         concentration: K_Hβ {:.2} against {:.2}, while the harmonics are {} µm, {} {}'s {} µm.",
        c.name,
        lead_words(lead),
        sig(tilted, 3),
        doc.load_label(load),
        kct,
        kdt,
        d.name,
        sig(hct, 3),
        than(hct, hdt),
        d.name,
        sig(hdt, 3),
        sig(aligned, 3),
        kc0,
        kd0,
        sig(hc0, 3),
        than(hc0, hd0),
        d.name,
        sig(hd0, 3),
    );
    text += &format!(
        " From f_ma = {} to {} µm {}'s K_Hβ goes from {:.2} to {:.2}, {}'s from {:.2} to {:.2}{}",
        sig(aligned, 3),
        sig(tilted, 3),
        c.name,
        kc0,
        kct,
        d.name,
        kd0,
        kdt,
        if kct > kdt {
            ": up to this tilt the crowning concentrates the load more than the tilt does on \
             the straight face, and what it buys is a smoother STE."
        } else {
            ": at this tilt the crowning also lowers the load concentration."
        }
    );
    // The objective weighs the STE only: say so where the crowning runs to its bound.
    if let Some(range) = doc
        .study
        .relief_box
        .gears
        .iter()
        .zip([lead.pinion.crowning_um, lead.gear.crowning_um])
        .find_map(|(g, c)| g.lead_crowning.map(|r| (r, c)))
        .filter(|(r, c)| *c > 0.9 * r.hi * 1e6)
        .map(|(r, _)| r)
    {
        text += &format!(
            " Its objective is the STE's alone and weighs no load concentration, so the \
             crowning goes near the top of its box ({}–{} µm); a bound on K_Hβ would hold it \
             back.",
            sig(range.lo * 1e6, 3),
            sig(range.hi * 1e6, 3)
        );
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colour_levels_are_the_finest_whose_eight_reach_the_peak() {
        assert_eq!(level_step(1.0), 0.125);
        assert_eq!(level_step(1.5), 0.25);
        assert_eq!(level_step(2.003), 0.25);
        assert_eq!(level_step(2.8), 0.5);
        assert_eq!(level_step(20.0), 2.5);
    }
}
