# A high-contact-ratio version of the NASA gear noise rig pair (studies/nasa-lcr.yaml): the same
# 28-tooth, 8 DP, 20° gears at the same 88.9 mm center distance with the addendum lengthened to
# 1.417 m for a contact ratio of 2.2, the way H. H. Liou, H. H. Lin, F. B. Oswald and
# D. P. Townsend varied it from 1.2 to 2.4 ("Effect of contact ratio on spur gear dynamic load",
# NASA TM-105606, 1992; ASME 6th Int. Power Transmission and Gearing Conf.).
# Published values compared in tests/literature.rs: the contact ratio of the lengthened addendum
# and the ISO 6336-1 (2019) method B mesh stiffness c_gamma_alpha = c' (0.75 eps + 0.25), which the
# standard states for eps >= 1.2. Three pairs share the load over a fifth of the cycle, so the FE
# model needs 5 teeth (chosen by default from the load-extended contact ratio).
# Not in the sources, chosen here: the dedendum (1.667 m, for the usual 0.25 m clearance), the
# cutter tip radius (0.25 m, which the deeper cutter tooth still fits), bore, backlash, relief box.
name: nasa-hcr
title: "NASA gear noise rig pair with lengthened addendum (contact ratio 2.2)"
seed: 1992

pair:
  center_distance_mm: 88.9
  normal_backlash_um: 139               # not in the sources: 2/3 (0.06 + 0.0005 a + 0.03 m) mm
  pinion: &hcr_gear
    teeth: 28
    module_mm: 3.175
    pressure_angle_deg: 20.0
    profile_shift_mm: 0.0
    face_width_mm: 6.35
    hob_tip_radius_mm: 0.794            # not in the sources: 0.25 m
    outer_diameter_mm: 97.9             # addendum 1.417 m: contact ratio 2.2
    root_diameter_mm: 78.31             # not in the sources: dedendum 1.667 m
    bore_diameter_mm: 31.75             # not in the sources: 1.25 in
    youngs_modulus_mpa: 207000          # AISI 9310 steel
    poisson_ratio: 0.3
  gear: *hcr_gear

loads:
  - {name: design, torque_nm: 71.8}     # the rig's 100 % torque, 635 lb in
  - {name: half, torque_nm: 35.9}

relief_box:                             # not in the sources
  pinion: &box
    tip_start_roll_deg: {min: operating_pitch, max: tip}
    tip_magnitude: {min_um: 0, max_um: 20}
    root_start_roll_deg: {min: sap, max: operating_pitch}
    root_magnitude: {min_um: 0, max_um: 20}
  gear: *box

ste:
  positions: 15

dynamics:
  damping_ratio: 0.05
  lambda_per_m: 1.0e8
  sweep: {rpm_min: 500, rpm_max: 10000, speeds: 200}

objectives:
  ste_h7:
    kind: ste_harmonic_mean
    loads: [design, half]
    title: "mean of the first 7 STE harmonics over both torques"

optimizers:
  ga: {method: ga}                      # the paper's GA (Table 3 settings, the defaults)

cases:
  A:
    title: "Unmodified teeth"
    modifications: none
    loads: [design, half]
  B:
    title: "Relief optimized for the first seven STE harmonics"
    optimize: {objective: ste_h7, optimizer: ga}
    loads: [design, half]
