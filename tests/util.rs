//! Helpers: run the binary, write scratch studies.

use std::path::{Path, PathBuf};
use std::process::Output;

/// The paper's study text.
pub fn paper_text() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/paper.yaml")).unwrap()
}

/// Writes `text` to a scratch file named after the test and returns its path.
pub fn scratch_study(name: &str, text: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("studies");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.yaml"));
    std::fs::write(&path, text).unwrap();
    path
}

/// Runs `spurlab` with `args`.
pub fn spurlab(args: &[&str]) -> Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_spurlab"))
        .args(args)
        .output()
        .unwrap()
}

/// The paper's study with `from` replaced by `to` (exactly once).
pub fn paper_with(from: &str, to: &str) -> String {
    let text = paper_text();
    assert_eq!(text.matches(from).count(), 1, "`{from}` must occur once");
    text.replacen(from, to, 1)
}

/// One gear of a test pair in the study's units: `teeth`, module 3 mm, 20°, no shift, addendum
/// `ha` and dedendum `hf` in modules, hob tip radius `rho` modules, 20 mm wide, bore 40 % of the
/// pitch diameter, steel, no mass or inertia (the solid-disc default).
pub fn gear_yaml(teeth: u32, ha: f64, hf: f64, rho: f64) -> String {
    let d = 3.0 * teeth as f64;
    format!(
        "{{teeth: {teeth}, module_mm: 3.0, pressure_angle_deg: 20.0, profile_shift_mm: 0.0, \
         face_width_mm: 20.0, hob_tip_radius_mm: {}, outer_diameter_mm: {}, \
         root_diameter_mm: {}, bore_diameter_mm: {}, youngs_modulus_mpa: 206000, \
         poisson_ratio: 0.3}}",
        rho * 3.0,
        d + 6.0 * ha,
        d - 6.0 * hf,
        0.4 * d
    )
}

/// A whole study around `pair` (the YAML block's lines after `pair:`), with one load of
/// `torque_nm`, case A unmodified and settings small enough to run in seconds.
pub fn pair_study(name: &str, pair: &str, torque_nm: f64) -> String {
    format!(
        "name: {name}\nseed: 1\npair:\n{pair}\nloads: [{{name: nominal, torque_nm: {torque_nm}}}]\n\
         relief_box:\n  pinion: &box\n    tip_start_roll_deg: {{min: operating_pitch, max: tip}}\n    \
         tip_magnitude: {{min_um: 0, max_um: 30}}\n    root_start_roll_deg: {{min: sap, max: operating_pitch}}\n    \
         root_magnitude: {{min_um: 0, max_um: 30}}\n  gear: *box\n\
         dynamics: {{damping_ratio: 0.05, lambda_per_m: 1.0e8, sweep: {{rpm_min: 1000, rpm_max: 20000, speeds: 8}}}}\n\
         objectives: {{pp: {{kind: ste_peak_to_peak, loads: [nominal]}}, dte: {{kind: dte_rms_mean, loads: [nominal]}}}}\n\
         optimizers: {{ga: {{method: ga, n_pop: 6, n_iter: 2}}}}\n\
         cases:\n  A: {{modifications: none, loads: [nominal]}}\n"
    )
}

/// A pair block of two equal gears at center distance `a_mm` with normal backlash `j_um`.
pub fn twin_pair(gear: &str, a_mm: f64, j_um: Option<f64>) -> String {
    let backlash = j_um.map_or(String::new(), |j| format!("  normal_backlash_um: {j}\n"));
    format!("  center_distance_mm: {a_mm}\n{backlash}  pinion: {gear}\n  gear: {gear}")
}

/// A path inside the repository.
pub fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// A scratch folder `group/name` for one test, cleared first.
pub fn scratch_dir(group: &str, name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(group)
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A path as the `&str` a command line takes.
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}
