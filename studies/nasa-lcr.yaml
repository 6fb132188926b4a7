# The NASA Glenn (formerly Lewis) gear noise rig pair: two identical 28-tooth spur gears,
# diametral pitch 8 (module 3.175 mm), 20° pressure angle, face width 0.25 in (6.35 mm), center
# distance 3.5 in (88.9 mm), standard full-depth teeth, theoretical contact ratio 1.64.
# Sources: F. B. Oswald, D. P. Townsend, B. Rebbechi, H. H. Lin, "Dynamic forces in spur gears -
# measurement, prediction, and code validation", NASA TM-107228 (1996); H. H. Lin, F. B. Oswald,
# D. P. Townsend, "Dynamic loading of spur gears with linear or parabolic tooth profile
# modifications", Mech. Mach. Theory 29 (1994) 1115-1129; R. G. Parker, S. M. Vijayakar, T. Imajo,
# J. Sound Vib. 237 (2000) 435-455 (the rigid-body STE definition of src/contact/).
# Published values compared in tests/literature.rs: the contact ratio 1.64 and the ISO 6336-1
# (2019) method B stiffness of this pair, c' and c_gamma_alpha, from the standard's formulas.
# Not in the sources, chosen here (marked below): the root and the cutter (ISO 53 profile A), the
# bore, the backlash and the relief box.
name: nasa-lcr
title: "NASA gear noise rig pair (28/28, 8 DP): unmodified and optimized profiles"
seed: 1996

pair:
  center_distance_mm: 88.9
  normal_backlash_um: 139               # not in the sources: 2/3 (0.06 + 0.0005 a + 0.03 m) mm
  pinion: &nasa_gear
    teeth: 28
    module_mm: 3.175                    # 8 teeth per inch of pitch diameter
    pressure_angle_deg: 20.0
    profile_shift_mm: 0.0
    face_width_mm: 6.35
    hob_tip_radius_mm: 1.2065           # not in the sources: 0.38 m (ISO 53 profile A)
    outer_diameter_mm: 95.25            # 3.75 in: addendum 1/P
    root_diameter_mm: 80.9625           # not in the sources: dedendum 1.25/P
    bore_diameter_mm: 31.75             # not in the sources: 1.25 in
    youngs_modulus_mpa: 207000          # AISI 9310 steel
    poisson_ratio: 0.3
  gear: *nasa_gear

loads:
  - {name: design, torque_nm: 71.8}     # the rig's 100 % torque, 635 lb in
  - {name: half, torque_nm: 35.9}

relief_box:                             # not in the sources
  pinion: &box
    tip_start_roll_deg: {min: operating_pitch, max: tip}
    tip_magnitude: {min_um: 0, max_um: 30}
    root_start_roll_deg: {min: sap, max: operating_pitch}
    root_magnitude: {min_um: 0, max_um: 30}
  gear: *box

ste:
  positions: 15

dynamics:
  damping_ratio: 0.05
  lambda_per_m: 1.0e8
  sweep: {rpm_min: 500, rpm_max: 10000, speeds: 200}   # the rig ran up to 6000 rpm

objectives:
  ste_h7:
    kind: ste_harmonic_mean
    loads: [design, half]
    title: "mean of the first 7 STE harmonics over both torques"

optimizers:
  ga: {method: ga}                      # the paper's GA (Table 3 settings, the defaults)

paper:                                  # published values, shown beside ours in the report
  citation: "F. B. Oswald, D. P. Townsend, B. Rebbechi, H. H. Lin, Dynamic forces in spur gears - measurement, prediction, and code validation, NASA TM-107228 (1996)"
  geometry:
    pair.contact_ratio: 1.64
    pinion.reference_radius_mm: 44.45   # 3.5 in pitch diameter
    pinion.tip_radius_mm: 47.625

cases:
  A:
    title: "Unmodified teeth"
    modifications: none
    loads: [design, half]
  B:
    title: "Relief optimized for the first seven STE harmonics"
    optimize: {objective: ste_h7, optimizer: ga}
    loads: [design, half]
