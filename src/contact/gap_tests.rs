//! The gap search against independent computations of the same quantity: a brute-force minimum
//! distance between densely sampled modified outlines, the rigid rotation that closes a gap, and
//! the involutes' closed-form parting κ s²/2 at a ramp's start.

use super::test_models::{paper_pair, table_4_case_d, table_4_case_e};
use super::*;
use crate::gear::{GearData, Pair, ProfileDeviation, ReliefShape};

const POSITIONS: usize = 15;

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn norm(a: [f64; 2]) -> f64 {
    a[0].hypot(a[1])
}

/// Distance of point p from segment [a, b].
fn segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let s = sub(b, a);
    let v = sub(p, a);
    let t = ((v[0] * s[0] + v[1] * s[1]) / (s[0] * s[0] + s[1] * s[1])).clamp(0.0, 1.0);
    norm([v[0] - t * s[0], v[1] - t * s[1]])
}

/// The placed, modified outline of one tooth: the tip land's half (from the tooth's center to
/// the relieved corner, at the corner's radius), the involute from the tip down to the TIF with
/// the removed material taken off along its normal, and the fillet. Involute points every `roll_step` rad between `rolls`
/// (clamped to the involute); the tip land and fillet in fixed steps.
fn outline(
    geometry: &MeshGeometry,
    theta: f64,
    gear: usize,
    pair: i32,
    profile: &FlankProfile,
    rolls: (f64, f64),
    roll_step: f64,
) -> Vec<[f64; 2]> {
    let p = geometry.pair();
    let g = &p.gears[gear];
    let (tif, tip) = (p.tif_roll(gear), p.tip_roll(gear));
    let tooth = if gear == 0 { pair } else { -pair };
    let local = |q: [f64; 2]| {
        if gear == 0 {
            geometry.pinion_local_point(theta, tooth, q)
        } else {
            geometry.gear_local_point(theta, tooth, q)
        }
    };
    let flank = |e: f64| {
        if gear == 0 {
            geometry.pinion_flank_point(theta, tooth, e)
        } else {
            geometry.gear_flank_point(theta, tooth, e)
        }
    };
    // Outward: away from the tooth's center line, the side of the mate.
    let toward = if gear == 0 {
        geometry.line_direction()
    } else {
        let u = geometry.line_direction();
        [-u[0], -u[1]]
    };
    let modified = |e: f64| {
        let h = 1e-8;
        let t = sub(flank(e + h), flank(e - h));
        let mut n = [-t[1] / norm(t), t[0] / norm(t)];
        if n[0] * toward[0] + n[1] * toward[1] < 0.0 {
            n = [-n[0], -n[1]];
        }
        let q = flank(e);
        let m = profile.removed_at(e);
        [q[0] - m * n[0], q[1] - m * n[1]]
    };
    let mut out = Vec::new();
    // The relieved flank ends at the nominal tip roll; the tip land meets it there.
    let corner = modified(tip);
    let (ra, _) = if gear == 0 {
        geometry.pinion_polar(corner)
    } else {
        geometry.gear_polar(corner)
    };
    let to_local_angle = |q: [f64; 2]| {
        // The corner's angle from the tooth's center line: compare with the center line point.
        let center = local([0.0, ra]);
        let chord = norm(sub(q, center));
        2.0 * (0.5 * chord / ra).asin()
    };
    let psi = to_local_angle(corner);
    for k in 0..20 {
        let a = psi * k as f64 / 20.0;
        out.push(local([ra * a.sin(), ra * a.cos()]));
    }
    let (lo, hi) = (rolls.0.max(tif), rolls.1.min(tip));
    out.push(corner);
    if hi > lo {
        let n = ((hi - lo) / roll_step).ceil() as usize;
        for k in 0..=n {
            out.push(modified(hi - (hi - lo) * k as f64 / n as f64));
        }
    }
    out.push(modified(tif));
    let (f0, f1) = g.fillet_range();
    for k in 0..=400 {
        out.push(local(g.fillet_point(f0 + (f1 - f0) * k as f64 / 400.0)));
    }
    out
}

/// Smallest distance between two polylines, with the vertex of `a` where it is attained.
fn polyline_distance(a: &[[f64; 2]], b: &[[f64; 2]]) -> (f64, [f64; 2]) {
    let mut best = (f64::INFINITY, a[0]);
    for &p in a {
        for w in b.windows(2) {
            let d = segment_distance(p, w[0], w[1]);
            if d < best.0 {
                best = (d, p);
            }
        }
    }
    for &p in b {
        for w in a.windows(2) {
            let d = segment_distance(p, w[0], w[1]);
            if d < best.0 {
                best = (d, w[0]);
            }
        }
    }
    best
}

/// The brute-force gap of pair `pair` at θ: both outlines at 10 µm of roll × radius, then again
/// at 0.05 µm around the best point found, within ±15 µm of it on each flank.
fn brute_force_gap(
    geometry: &MeshGeometry,
    theta: f64,
    pair: i32,
    profiles: [&FlankProfile; 2],
) -> f64 {
    let p = geometry.pair();
    let whole = |gear: usize, step: f64| {
        outline(
            geometry,
            theta,
            gear,
            pair,
            profiles[gear],
            (p.tif_roll(gear), p.tip_roll(gear)),
            step,
        )
    };
    let coarse = [10e-6 / 40e-3, 10e-6 / 60e-3];
    let (a, b) = (whole(0, coarse[0]), whole(1, coarse[1]));
    let (d0, near) = polyline_distance(&a, &b);
    // The rolls of the nearest point on each flank, from its radii about each center.
    let roll_of = |gear: usize, q: [f64; 2]| {
        let r = if gear == 0 {
            geometry.pinion_polar(q).0
        } else {
            geometry.gear_polar(q).0
        };
        p.gears[gear].roll_angle_at(r)
    };
    let window = |gear: usize| {
        let e = roll_of(gear, near);
        let rho = p.gears[gear].base_radius * e.max(0.05);
        let half = 15e-6 / rho;
        outline(
            geometry,
            theta,
            gear,
            pair,
            profiles[gear],
            (e - half, e + half),
            0.05e-6 / rho,
        )
    };
    let fine = polyline_distance(&window(0), &window(1)).0;
    d0.min(fine)
}

fn parabolic(mut profiles: [FlankProfile; 2]) -> [FlankProfile; 2] {
    for p in &mut profiles {
        p.relief.tip_shape = ReliefShape::Parabolic;
        p.relief.root_shape = ReliefShape::Parabolic;
    }
    profiles
}

#[test]
fn separations_match_the_brute_force_distance_of_the_modified_outlines() {
    let pair = paper_pair();
    let geometry = MeshGeometry::new(&pair);
    let options = ContactOptions::default();
    let cycle = pair.gears[0].angular_pitch();
    let mut kinked = table_4_case_d(&pair);
    // A k-chart-like deviation on the pinion: 8 µm waves (material removed only, so that the
    // outlines never overlap: the brute force measures a distance, not a penetration).
    kinked[0].deviation = Some(ProfileDeviation::new(
        (0..8).map(|k| 0.25 + 0.05 * k as f64).collect(),
        vec![6e-6, 1e-6, 8e-6, 5e-6, 0.0, 7e-6, 3e-6, 6e-6],
    ));
    let cases = [
        ("D_paper", table_4_case_d(&pair)),
        ("E_paper", table_4_case_e(&pair)),
        ("D_paper, parabolic", parabolic(table_4_case_d(&pair))),
        ("D_paper with a profile error", kinked),
    ];
    let mut worst = 0.0f64;
    let mut off_path = 0;
    for (name, profiles) in &cases {
        let profiles = [&profiles[0], &profiles[1]];
        for i in 0..POSITIONS {
            let theta = cycle * i as f64 / POSITIONS as f64;
            let candidates =
                geometry.candidates(theta, true, options.max_separation, options.gap_samples);
            for c in &candidates {
                let ours = c.gap.minimum(profiles);
                let brute = brute_force_gap(&geometry, theta, c.pair, profiles);
                let error = (ours.gap - brute).abs();
                worst = worst.max(error);
                if ours.location != ContactLocation::Flank {
                    off_path += 1;
                }
                assert!(
                    error < 0.05e-6,
                    "{name}, position {i}, pair {}: gap {:.4} µm ({:?}), brute force {:.4} µm",
                    c.pair,
                    ours.gap * 1e6,
                    ours.location,
                    brute * 1e6
                );
            }
        }
    }
    eprintln!(
        "gap search against brute force: worst {:.2e} µm, {off_path} corner contacts",
        worst * 1e6
    );
    assert!(off_path > 0, "the cases hold tip-corner contacts");
}

#[test]
fn unmodified_conjugate_flanks_touch_on_the_line_of_action() {
    let pair = paper_pair();
    let geometry = MeshGeometry::new(&pair);
    let plain = FlankProfile::involute();
    let cycle = pair.gears[0].angular_pitch();
    for i in 0..POSITIONS {
        let theta = cycle * i as f64 / POSITIONS as f64;
        for c in geometry.candidates(theta, true, 100e-6, 200) {
            let point = c.gap.minimum([&plain, &plain]);
            if c.kind != CandidateKind::Path {
                assert!(point.gap > 0.0, "a corner off the path is open");
                continue;
            }
            let conjugate = pair.roll_angles_at(c.ell);
            assert!(point.gap.abs() < 1e-10, "gap {:e}", point.gap);
            assert!((point.lever - 1.0).abs() < 1e-6, "lever {}", point.lever);
            for g in 0..2 {
                assert!((point.rolls[g] - conjugate[g]).abs() < 1e-5);
            }
            let (r1, r2) = (c.ell, pair.line_of_action - c.ell);
            assert!((point.effective_radius - r1 * r2 / (r1 + r2)).abs() < 1e-4 * r1);
        }
    }
}

#[test]
fn a_steep_ramp_meets_its_mate_at_its_start_where_the_involutes_part_by_half_kappa_s_squared() {
    // The case: Table 4 D, position 4 of 15, the leaving pair on the pinion's tip ramp.
    let pair = paper_pair();
    let geometry = MeshGeometry::new(&pair);
    let [pinion, gear] = table_4_case_d(&pair);
    let theta = 4.0 * pair.gears[0].angular_pitch() / POSITIONS as f64;
    let c = geometry
        .candidates(theta, true, 100e-6, 200)
        .into_iter()
        .find(|c| c.pair == 1)
        .unwrap();
    let conjugate = pair.roll_angles_at(c.ell);
    let at_conjugate = pinion.removed_at(conjugate[0]) + gear.removed_at(conjugate[1]);
    let point = c.gap.minimum([&pinion, &gear]);
    // The kink of the pinion's tip ramp, s of profile below the conjugate point.
    let kink = pinion.relief.tip_start_roll;
    let rb1 = pair.gears[0].base_radius;
    let s = rb1 * 0.5 * (conjugate[0] * conjugate[0] - kink * kink);
    let (r1, r2) = (c.ell, pair.line_of_action - c.ell);
    let kappa = 1.0 / r1 + 1.0 / r2;
    let parting = 0.5 * kappa * s * s;
    eprintln!(
        "position 4, pair 1: relief at the conjugate point {:.2} µm; gap {:.3} µm at pinion roll {:.4}° (kink {:.4}°); κ s²/2 = {:.3} µm (s = {:.3} mm)",
        at_conjugate * 1e6,
        point.gap * 1e6,
        point.rolls[0].to_degrees(),
        kink.to_degrees(),
        parting * 1e6,
        s * 1e3
    );
    assert!(at_conjugate > 30e-6);
    assert!(
        (point.rolls[0] - kink).abs() < 1e-6,
        "the minimum sits at the kink"
    );
    // κ s²/2 is the parabola of the osculating circles; the involutes' own curvature change
    // over s moves it by a few percent.
    assert!((point.gap / parting - 1.0).abs() < 0.05);
    assert!(point.gap < 0.35 * at_conjugate);
    // Off the line of action the normal turns by about s κ: the lever moves by L γ / r_b1.
    let gamma = s * kappa;
    let moved = (point.lever - 1.0).abs();
    assert!(
        moved > 0.5 * pair.line_of_action * gamma / rb1
            && moved < 1.5 * pair.line_of_action * gamma / rb1
    );
}

#[test]
fn turning_the_pinion_by_the_separation_closes_the_gap() {
    // λ is the closure of the gap per unit δ: turning the pinion on by g/(λ r_b1) must bring
    // the modified flanks into contact, for contacts on and off the line of action.
    let pair = paper_pair();
    let geometry = MeshGeometry::new(&pair);
    let [pinion, gear] = table_4_case_d(&pair);
    let profiles = [&pinion, &gear];
    let rb1 = pair.gears[0].base_radius;
    let cycle = pair.gears[0].angular_pitch();
    let mut checked = [0; 2];
    for i in 0..POSITIONS {
        let theta = cycle * i as f64 / POSITIONS as f64;
        for c in geometry.candidates(theta, true, 100e-6, 200) {
            let point = c.gap.minimum(profiles);
            if point.gap < 2e-6 {
                continue;
            }
            let turn = point.gap / (point.lever * rb1);
            let after = FlankGap::turned(&geometry, theta, turn, c.pair, 200).minimum(profiles);
            assert!(
                after.gap.abs() < 0.01 * point.gap,
                "position {i}, pair {}: {:.3} µm left of {:.3} µm ({:?}, λ {:.4})",
                c.pair,
                after.gap * 1e6,
                point.gap * 1e6,
                point.location,
                point.lever
            );
            checked[usize::from((point.lever - 1.0).abs() > 1e-3)] += 1;
        }
    }
    assert!(checked[0] > 0 && checked[1] > 3, "{checked:?}");
}

#[test]
fn a_tip_corner_beyond_the_path_parts_quadratically_and_closes_by_its_lever() {
    let pair = paper_pair();
    let geometry = MeshGeometry::new(&pair);
    let plain = FlankProfile::involute();
    let rb1 = pair.gears[0].base_radius;
    let len = pair.contact_end - pair.contact_start;
    // Pair 1 past the end by d: the pinion's tip corner; pair 0 before the start: the gear's.
    // (At the path ends themselves corner and flank touch at the same point.)
    let past_end = |d: f64| {
        let theta = (len + d) / rb1 - pair.gears[0].angular_pitch();
        let c = geometry.candidate(theta, 1, true, 1.0, 200).unwrap();
        assert_eq!(c.kind, CandidateKind::PinionTipCorner);
        let p = c.gap.minimum([&plain, &plain]);
        assert!(d < 1e-6 || p.location == ContactLocation::PinionTip);
        p
    };
    let before_start = |d: f64| {
        let c = geometry.candidate(-d / rb1, 0, true, 1.0, 200).unwrap();
        assert_eq!(c.kind, CandidateKind::GearTipCorner);
        let p = c.gap.minimum([&plain, &plain]);
        assert!(d < 1e-6 || p.location == ContactLocation::GearTip);
        p
    };
    for f in [&past_end as &dyn Fn(f64) -> GapPoint, &before_start] {
        let (d1, d2) = (0.1e-3, 0.2e-3);
        let (g1, g2) = (f(d1).gap, f(d2).gap);
        assert!(g1 > 0.0 && g2 > g1);
        let exponent = (g2 / g1).ln() / (d2 / d1).ln();
        assert!((exponent - 2.0).abs() < 0.02, "exponent {exponent}");
        assert!(f(1e-9).gap.abs() < 1e-12);
    }
}

/// A stubby pair of 9 and 11 teeth (m = 5 mm, x = 0.6, 0.5, contact ratio 1.01) from
/// `spurlab init`: far from the contact, the pinion's tip lies out on the concave side of the
/// gear's flank, where the nearest-point Newton wanders.
fn few_teeth_pair() -> Pair {
    let gear = |teeth: u32, shift_mm: f64, tip_mm: f64, root_mm: f64, bore_mm: f64| GearData {
        teeth,
        module: 5e-3,
        pressure_angle: 20f64.to_radians(),
        profile_shift: shift_mm * 1e-3,
        thickness_allowance: 84.0e-6,
        face_width: 30e-3,
        hob_tip_radius: 1.9e-3,
        tip_radius: tip_mm * 0.5e-3,
        root_radius: root_mm * 0.5e-3,
        bore_radius: bore_mm * 0.5e-3,
        mass: 1.0,
        inertia: 1e-3,
        youngs_modulus: 206e9,
        poisson_ratio: 0.3,
    };
    Pair::new(
        gear(9, 3.0, 58.7294, 38.5, 9.625),
        gear(11, 2.5, 67.7294, 47.5, 17.5),
        54.3647e-3,
    )
    .unwrap()
}

#[test]
fn a_far_tip_on_the_concave_side_is_not_taken_for_an_overlap() {
    // Mid single contact the pinion tip's Newton foot on the gear flank did not converge and
    // its projection gave a gap of −477 µm, so an STE of −390 µm. The outlines only touch.
    let pair = few_teeth_pair();
    let geometry = MeshGeometry::new(&pair);
    let inv = FlankProfile::involute();
    let cycle = pair.gears[0].angular_pitch();
    for i in 0..15 {
        let theta = cycle * i as f64 / 15.0;
        let ours = FlankGap::new(&geometry, theta, 0, 150, f64::INFINITY)
            .minimum([&inv, &inv])
            .gap;
        let brute = brute_force_gap(&geometry, theta, 0, [&inv, &inv]);
        assert!(
            (ours - brute).abs() < 0.05e-6,
            "position {i}: {ours:e} against {brute:e}"
        );
    }
}
