//! Section 3: the static transmission error. Per load the STE of every case over one mesh cycle,
//! the mesh stiffness k(t) (eq. 6) and its harmonics k_j/k₀ (eq. 8) at the nominal load, the load
//! sharing of the unmodified case, and a table per case and load.

use crate::contact::SteResult;
use crate::report::{Axis, Dash, Figure, LegendPosition, PALETTE, Section, Series, Table};

use super::doc::{Doc, GREY, and_list, mean_rms, opt, sig};
use super::fourier::{TABLE_HARMONICS, fourier_curve, harmonic_mean};
use super::plots::{fills_apart_in_grey, styled_line, styled_markers};

/// The computed positions (deg) against `values`.
fn samples(ste: &SteResult, values: &[f64]) -> Vec<(f64, f64)> {
    ste.pinion_angle_rad
        .iter()
        .zip(values)
        .map(|(a, &v)| (a.to_degrees(), v))
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect()
}

/// The cases drawn in the STE figures at `load`: those with the load, without repeats of an
/// earlier case's profile.
fn cases_at<'a>(doc: &'a Doc, load: &str) -> Vec<(&'a str, &'a SteResult)> {
    doc.cases()
        .filter(|c| doc.same_profile_as(&c.name).is_none())
        .filter_map(|c| doc.load(&c.name, load).map(|l| (c.name.as_str(), &l.ste)))
        .collect()
}

pub(super) fn section(doc: &Doc) -> Option<Section> {
    let z1 = doc.study.pair.gears[0].teeth();
    let cycle = 360.0 / f64::from(z1);
    let n = doc.study.ste.positions;
    let mut s = Section::new("Static transmission error").text(format!(
        "For every case and load the loaded contact problem is solved at n = {n} pinion positions \
         evenly spaced over one mesh cycle ({}° of pinion rotation): the compliance of both \
         gears from {} with the local Hertzian term, the unloaded separations of the candidate tooth \
         pairs and contact forces F_i ≥ 0 summing to \
         F = T₁/r_b1 give the approach δ along the line of action, the static transmission error \
         (STE, eq. 7). The mesh stiffness is k = F/STE (eq. 6); its mean k₀ and harmonics k_j, \
         φ_j (eq. 8) are the DFT of the n samples, N = {} harmonics. The curves of the figures \
         are that Fourier series, the markers the computed positions. A pair's separation is \
         the smallest distance between its two modified flanks placed rigidly at the position, \
         wherever on the outlines it lies: with the steep ramps of an optimum, often the start \
         of a ramp or a tip corner rather than the conjugate point on the line of action, where \
         the relief of section 3 of the paper is larger.",
        sig(cycle, 4),
        super::doc::model_name(doc.study.ste.fe.model),
        n.saturating_sub(1) / 2
    ));
    let mut any = false;
    let mut refs = Vec::new();
    let mut figures = Vec::new();
    for load in &doc.study.loads {
        let cases = cases_at(doc, &load.name);
        if cases.is_empty() {
            continue;
        }
        any = true;
        let id = doc.id(&["ste", &load.name]);
        refs.push(format!("[[fig:{id}]] ({})", load.name));
        let mut f = Figure::new(
            id,
            format!("STE over one mesh cycle, {}", doc.load_label(&load.name)),
            Axis::new("Pinion rotation θ₁", "deg").range(0.0, cycle),
            Axis::new("STE along the line of action", "µm"),
        )
        .caption(format!(
            "Static transmission error of each case at {} over one mesh cycle; θ₁ = 0 when a \
             tooth pair enters the path of contact. Markers: the {n} computed positions; lines: \
             their Fourier series (eq. 8).{}",
            doc.load_label(&load.name),
            repeats_note(doc, &load.name)
        ))
        .legend(LegendPosition::Auto);
        for (name, ste) in &cases {
            let st = doc.style(name);
            let h: Vec<(u32, f64, f64)> = ste
                .ste_harmonics
                .iter()
                .map(|h| (h.order, h.amplitude_um, h.phase_rad))
                .collect();
            f = f
                .with_series(styled_line(
                    name.to_string(),
                    fourier_curve(ste.mean_um, &h, cycle),
                    st,
                ))
                .with_series(styled_markers(samples(ste, &ste.ste_um), st));
        }
        figures.push(f);
    }
    if !any {
        return None;
    }
    s = s.text(format!(
        "{} show the STE of the cases at each load. {}",
        and_list(&refs),
        ste_findings(doc)
    ));
    for f in figures {
        s = s.figure(f);
    }
    if let Some(nominal) = doc.nominal() {
        let cases = cases_at(doc, &nominal.name);
        if !cases.is_empty() {
            let k_id = doc.id(&["stiffness", &nominal.name]);
            let h_id = doc.id(&["harmonics", &nominal.name]);
            s = s
                .text(format!(
                    "[[fig:{k_id}]] shows the mesh stiffness k(t) = F/STE(t) at the nominal load, \
                     [[fig:{h_id}]] its harmonics relative to the mean, k_j/k₀, which are the \
                     k̄_j of the dimensionless model (eq. 11) and so the parametric excitation \
                     of the dynamics. {}",
                    stiffness_findings(&cases)
                ))
                .figure(stiffness_figure(doc, &k_id, &nominal.name, &cases, cycle))
                .figure(harmonics_figure(doc, &h_id, &nominal.name, &cases));
        }
        if let Some(section) = share_figure(doc, &nominal.name, cycle) {
            s = s.text(section.0).figure(section.1);
        }
    }
    Some(s.table(table(doc)))
}

/// Which cases are not drawn because they repeat another case's profile.
fn repeats_note(doc: &Doc, load: &str) -> String {
    let repeats: Vec<String> = doc
        .cases()
        .filter(|c| doc.load(&c.name, load).is_some())
        .filter_map(|c| {
            doc.same_profile_as(&c.name)
                .map(|of| format!("{} (the profile of {of})", c.name))
        })
        .collect();
    if repeats.is_empty() {
        String::new()
    } else {
        format!(" Not drawn: {}, identical.", and_list(&repeats))
    }
}

/// Computed statements on the STE peak-to-peak.
fn ste_findings(doc: &Doc) -> String {
    let mut out = Vec::new();
    let reference = doc.unmodified();
    if let (Some(nominal), Some(a)) = (doc.nominal(), reference) {
        let others: Vec<(&str, f64)> = cases_at(doc, &nominal.name)
            .into_iter()
            .filter(|(n, _)| *n != a.name)
            .map(|(n, s)| (n, s.peak_to_peak_um))
            .collect();
        if let Some(ref_load) = doc.load(&a.name, &nominal.name) {
            let mut text = format!(
                "At the nominal load the unmodified case {} has an STE peak-to-peak of {} µm",
                a.name,
                sig(ref_load.ste.peak_to_peak_um, 3)
            );
            let lo = others.iter().min_by(|x, y| x.1.total_cmp(&y.1));
            let hi = others.iter().max_by(|x, y| x.1.total_cmp(&y.1));
            if let (Some(lo), Some(hi)) = (lo, hi) {
                let below = others
                    .iter()
                    .filter(|o| o.1 < ref_load.ste.peak_to_peak_um)
                    .count();
                text += &format!(
                    "; the modified profiles range from {} µm ({}) to {} µm ({}), {} of {} \
                     below {}",
                    sig(lo.1, 3),
                    lo.0,
                    sig(hi.1, 3),
                    hi.0,
                    below,
                    others.len(),
                    a.name
                );
            }
            out.push(text + ".");
        }
        // How the reference's STE varies with the load.
        let by_load: Vec<(f64, f64)> = a
            .result
            .loads
            .iter()
            .map(|l| (l.torque_nm, l.ste.peak_to_peak_um))
            .collect();
        if by_load.len() >= 2 {
            let mut sorted = by_load.clone();
            sorted.sort_by(|x, y| x.0.total_cmp(&y.0));
            let rising = sorted.windows(2).all(|w| w[1].1 > w[0].1);
            let list: Vec<String> = sorted
                .iter()
                .map(|(t, pp)| format!("{} µm at {} N m", sig(*pp, 3), sig(*t, 4)))
                .collect();
            out.push(format!(
                "Without modifications the peak-to-peak {} with the torque: {}.",
                if rising {
                    "grows"
                } else {
                    "does not grow monotonically"
                },
                and_list(&list)
            ));
        }
    }
    out.join(" ")
}

/// Computed statements on k₀ and the first stiffness harmonic.
fn stiffness_findings(cases: &[(&str, &SteResult)]) -> String {
    let first = |s: &SteResult| {
        s.stiffness_harmonics
            .first()
            .map(|h| h.amplitude_n_per_m / s.k0_n_per_m)
    };
    let k0: Vec<(&str, f64)> = cases.iter().map(|(n, s)| (*n, s.k0_n_per_m)).collect();
    let hi = k0.iter().max_by(|a, b| a.1.total_cmp(&b.1));
    let lo = k0.iter().min_by(|a, b| a.1.total_cmp(&b.1));
    let mut text = String::new();
    if let (Some(hi), Some(lo)) = (hi, lo) {
        text += &format!(
            "k₀ ranges from {} N/µm ({}) to {} N/µm ({}).",
            sig(lo.1 * 1e-6, 3),
            lo.0,
            sig(hi.1 * 1e-6, 3),
            hi.0
        );
    }
    let k1: Vec<(&str, f64)> = cases
        .iter()
        .filter_map(|(n, s)| first(s).map(|v| (*n, v)))
        .collect();
    if let (Some(lo), Some(hi)) = (
        k1.iter().min_by(|a, b| a.1.total_cmp(&b.1)),
        k1.iter().max_by(|a, b| a.1.total_cmp(&b.1)),
    ) {
        text += &format!(
            " The first harmonic k₁/k₀ is largest for {} ({}) and smallest for {} ({}).",
            hi.0,
            sig(hi.1, 3),
            lo.0,
            sig(lo.1, 3)
        );
    }
    text
}

fn stiffness_figure(
    doc: &Doc,
    id: &str,
    load: &str,
    cases: &[(&str, &SteResult)],
    cycle: f64,
) -> Figure {
    let mut f = Figure::new(
        id,
        format!(
            "Mesh stiffness over one mesh cycle, {}",
            doc.load_label(load)
        ),
        Axis::new("Pinion rotation θ₁", "deg").range(0.0, cycle),
        Axis::new("Mesh stiffness k = F/STE", "N/µm"),
    )
    .caption(format!(
        "Mesh stiffness along the line of action (eq. 6) of each case at {}. Markers: the \
         computed positions; lines: the series of eq. (8) with the k₀, k_j, φ_j the dynamic \
         model uses.",
        doc.load_label(load)
    ));
    for (name, ste) in cases {
        let st = doc.style(name);
        let h: Vec<(u32, f64, f64)> = ste
            .stiffness_harmonics
            .iter()
            .map(|h| (h.order, h.amplitude_n_per_m * 1e-6, h.phase_rad))
            .collect();
        let k: Vec<f64> = ste.k_n_per_m.iter().map(|k| k * 1e-6).collect();
        f = f
            .with_series(styled_line(
                name.to_string(),
                fourier_curve(ste.k0_n_per_m * 1e-6, &h, cycle),
                st,
            ))
            .with_series(styled_markers(samples(ste, &k), st));
    }
    f
}

fn harmonics_figure(doc: &Doc, id: &str, load: &str, cases: &[(&str, &SteResult)]) -> Figure {
    let mut f = Figure::new(
        id,
        format!("Mesh-stiffness harmonics, {}", doc.load_label(load)),
        Axis::new("Harmonic order j", "").integer_ticks(),
        Axis::new("k_j / k₀", "").from_zero(),
    )
    .caption(format!(
        "Amplitudes of the mesh-stiffness harmonics (eq. 8) relative to the mean k₀, per case at \
         {}; k_j/k₀ is the k̄_j of eq. (11). Cases of about one grey in print have bars of \
         different fills (filled, hatched, hollow).",
        doc.load_label(load)
    ));
    for (name, ste) in cases {
        let st = doc.style(name);
        let points: Vec<(f64, f64)> = ste
            .stiffness_harmonics
            .iter()
            .map(|h| (h.order as f64, h.amplitude_n_per_m / ste.k0_n_per_m))
            .filter(|p| p.1.is_finite())
            .collect();
        // A published optimum's bars are a lighter shade of its case's colour.
        let color = if doc.paper_optimum_of(name).is_some() {
            st.color.lighter()
        } else {
            st.color
        };
        f = f.with_series(
            Series::bars(name.to_string(), points)
                .color(color)
                .dash(st.dash),
        );
    }
    fills_apart_in_grey(&mut f.series);
    f
}

/// The paragraph and figure of the load sharing of the unmodified case (or the first case) at
/// `load`: one tooth pair through the whole mesh, and its neighbours.
fn share_figure(doc: &Doc, load: &str, cycle: f64) -> Option<(String, Figure)> {
    let case = doc
        .unmodified()
        .filter(|c| doc.load(&c.name, load).is_some())
        .or_else(|| doc.cases().find(|c| doc.load(&c.name, load).is_some()))?;
    let ste = &doc.load(&case.name, load)?.ste;
    if ste.pair_index.is_empty() || ste.load_share.is_empty() {
        return None;
    }
    // Pair j at θ is the reference pair at θ + j·cycle (pair 1 entered one pitch earlier).
    let mut one: Vec<(f64, f64)> = Vec::new();
    for (c, &j) in ste.pair_index.iter().enumerate() {
        for (i, a) in ste.pinion_angle_rad.iter().enumerate() {
            if let Some(&share) = ste.load_share.get(i).and_then(|r| r.get(c)) {
                one.push((a.to_degrees() + f64::from(j) * cycle, share));
            }
        }
    }
    one.sort_by(|a, b| a.0.total_cmp(&b.0));
    one.retain(|p| p.0.is_finite() && p.1.is_finite());
    if one.is_empty() {
        return None;
    }
    let shifted =
        |k: f64| -> Vec<(f64, f64)> { one.iter().map(|&(x, y)| (x + k * cycle, y)).collect() };
    let x0 = one.first().map_or(0.0, |p| p.0);
    let x1 = one.last().map_or(cycle, |p| p.0);
    let id = doc.id(&["load-share", &case.name, load]);
    // Without load ⌊ε⌋ pairs carry the force over part of the cycle and ⌊ε⌋ + 1 over the rest;
    // count the positions where ⌊ε⌋ + 1 or more carry at least 1 % of it.
    let eps = doc.results.geometry.pair.contact_ratio;
    let fewer = (eps.floor() as usize).max(1);
    let more = ste
        .load_share
        .iter()
        .filter(|row| row.iter().filter(|&&s| s >= 0.01).count() > fewer)
        .count();
    let n = ste.load_share.len();
    let count = |k: usize| match k {
        1 => "one",
        2 => "two",
        3 => "three",
        4 => "four",
        _ => "several",
    };
    let (with_others, least) = if fewer == 1 {
        ("the pair ahead", "carries it alone".to_string())
    } else {
        (
            "the pairs ahead",
            if fewer == 2 {
                "shares it with one other pair".to_string()
            } else {
                format!("shares it with {} other pairs", count(fewer - 1))
            },
        )
    };
    let zone = match fewer + 1 {
        2 => "double".to_string(),
        3 => "triple".to_string(),
        k => format!("{k}-pair"),
    };
    let text = format!(
        "[[fig:{id}]] follows one tooth pair of case {} through the mesh at {}: its share of the \
         force F as it enters, shares the load with {with_others}, {least} and hands it to the \
         next pair. {} or more pairs carry at least 1 % of F at {more} of the {n} positions ({} % \
         of the cycle); the contact ratio {} gives {} % without load: the deflection under load \
         {} the zone of {zone} contact.",
        case.name,
        doc.load_label(load),
        match fewer + 1 {
            2 => "Two",
            3 => "Three",
            4 => "Four",
            _ => "Several",
        },
        sig(100.0 * more as f64 / n.max(1) as f64, 3),
        sig(eps, 6),
        sig(100.0 * (eps - fewer as f64).clamp(0.0, 1.0), 3),
        if (more as f64 / n.max(1) as f64) > eps - fewer as f64 {
            "widens"
        } else {
            "does not widen"
        }
    );
    let f = Figure::new(
        id,
        format!(
            "Load sharing of case {}, {}",
            case.name,
            doc.load_label(load)
        ),
        Axis::new("Pinion rotation θ₁", "deg").range(x0.min(-cycle), x1.max(2.0 * cycle)),
        Axis::new("Share of the force F", "").range(0.0, 1.05),
    )
    .caption(format!(
        "Share of the total force F = T₁/r_b1 carried by one tooth pair (solid) as the pinion \
         turns, from the positions of the contact analysis; θ₁ = 0 when the pair enters the path \
         of contact, one mesh cycle is {}°. Dashed and dotted: the pairs before and after it{}.",
        sig(cycle, 4),
        if fewer >= 2 {
            " (lighter: two pairs away)"
        } else {
            ""
        }
    ))
    .legend(LegendPosition::UpperRight)
    .with_series(
        Series::line("previous pair", shifted(-1.0))
            .color(GREY)
            .dash(Dash::Dashed),
    )
    .with_series(
        Series::line("next pair", shifted(1.0))
            .color(GREY)
            .dash(Dash::Dotted),
    );
    // Where three pairs share the load, the pairs two before and two after it too.
    let f = if fewer >= 2 {
        let light = crate::report::Rgb(195, 195, 195);
        f.with_series(
            Series::line("two pairs before", shifted(-2.0))
                .color(light)
                .dash(Dash::Dashed),
        )
        .with_series(
            Series::line("two pairs after", shifted(2.0))
                .color(light)
                .dash(Dash::Dotted),
        )
    } else {
        f
    };
    let f = f.with_series(Series::line_markers("tooth pair", one).color(PALETTE[0]));
    Some((text, f))
}

fn table(doc: &Doc) -> Table {
    let mut t = Table::new(
        "ste-summary",
        "STE and dynamic response per case and load.",
        vec![
            "Case".into(),
            "Load".into(),
            "T₁ (N m)".into(),
            "STE p-p (µm)".into(),
            format!("Mean of STE harmonics 1–{TABLE_HARMONICS} (µm)"),
            "k₀ (N/µm)".into(),
            "Mean RMS of x̄".into(),
        ],
    );
    let mut failed = Vec::new();
    for c in doc.cases() {
        for l in &c.result.loads {
            let rms = l.sweep.as_ref().and_then(mean_rms);
            if let Some(sw) = &l.sweep
                && !sw.response.failures.is_empty()
            {
                failed.push(format!(
                    "{} at {} ({} of {} speeds)",
                    c.name,
                    l.name,
                    sw.response.failures.len(),
                    sw.rpm.len()
                ));
            }
            t = t.row(vec![
                c.name.clone(),
                l.name.clone(),
                sig(l.torque_nm, 4),
                sig(l.ste.peak_to_peak_um, 4),
                opt(harmonic_mean(&l.ste, TABLE_HARMONICS), 4),
                sig(l.ste.k0_n_per_m * 1e-6, 4),
                if l.sweep.is_some() {
                    opt(rms, 3)
                } else {
                    String::new()
                },
            ]);
        }
    }
    let sw = &doc.study.dynamics.sweep;
    let mut note = format!(
        "Mean RMS of x̄: the RMS of x̄ = x/b (DTE over half the backlash, eq. 10) averaged over the \
         {} speeds from {} to {} rpm of the perturbed-start sweep (section 4); empty where the \
         case has no sweep.",
        sw.speeds,
        sig(sw.rpm_min, 4),
        sig(sw.rpm_max, 5)
    );
    if !failed.is_empty() {
        note += &format!(
            " Not averaged (\"–\"), speeds failed: {}.",
            and_list(&failed)
        );
    }
    t.note(note)
}
