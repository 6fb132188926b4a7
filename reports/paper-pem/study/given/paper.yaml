# Barbieri, Scagliarini, Bonori, Pellicano, Bertacchi: "Optimization methods for spur gear dynamics".
# Every number below is the paper's (Tables 1-4, sections 2 and 4.4) unless a comment says otherwise.
name: paper
title: "Optimization methods for spur gear dynamics: cases A-F, a robust case G and a case H across the face"
seed: 20081001

pair:                                   # Table 2
  center_distance_mm: 111.0
  pinion:
    teeth: 28
    module_mm: 3.0
    pressure_angle_deg: 20.0
    profile_shift_mm: 1.927
    face_width_mm: 20.0
    hob_tip_radius_mm: 0.9
    outer_diameter_mm: 93.1
    root_diameter_mm: 79.1
    bore_diameter_mm: 40.0
    mass_kg: 0.71681
    inertia_kg_m2: 0.0008076
    youngs_modulus_mpa: 206000
    poisson_ratio: 0.3
  gear:
    teeth: 43
    module_mm: 3.0
    pressure_angle_deg: 20.0
    profile_shift_mm: 2.748
    face_width_mm: 20.0
    hob_tip_radius_mm: 0.9
    outer_diameter_mm: 139.7
    root_diameter_mm: 126.2
    bore_diameter_mm: 40.0
    mass_kg: 1.9823
    inertia_kg_m2: 0.0047762
    youngs_modulus_mpa: 206000
    poisson_ratio: 0.3

loads:                                  # section 4.2: nominal, 66 % and 33 % of it
  - {name: nominal, torque_nm: 470.0}
  - {name: p66, torque_nm: 310.2}
  - {name: p33, torque_nm: 155.1}

relief_box:                             # Table 1; root-relief end from Table 4
  pinion:
    tip_start_roll_deg: {min: operating_pitch, max: tip}
    tip_magnitude: {min_um: 0, max_um: 40}
    root_start_roll_deg: {min: sap, max: operating_pitch}
    root_magnitude: {min_um: 0, max_um: 40}
    root_end_roll_deg: 14.433
    lead_crowning: {min_um: 0, max_um: 40}   # not in the paper: case H's lead crowning (on the pinion only: the gap takes the two gears' crownings as one sum)
  gear:
    tip_start_roll_deg: {min: operating_pitch, max: tip}
    tip_magnitude: {min_um: 0, max_um: 40}
    root_start_roll_deg: {min: sap, max: operating_pitch}
    root_magnitude: {min_um: 0, max_um: 40}
    root_end_roll_deg: 20.576

ste:
  positions: 15                         # section 2: n = 15, N = 7 harmonics
  mesh: default
  reference_compliance: potential_energy   # not in the paper: a second STE on uncoupled teeth, beside the FE's

dynamics:
  damping_ratio: 0.01                   # Table 2
  lambda_per_m: 1.0e8                   # section 2, eq. (5)
  sweep:                                # defaults: src/dynamics/sweep.rs
    rpm_min: 500                        # section 4.3
    rpm_max: 25000
    speeds: 200
    initial: {kind: perturbed, x_bar: 0.0, v_bar: 0.0}   # section 4.1: at rest mid-backlash, released under load
  frf: {}                               # not in the paper: frequency response by shooting and continuation (cases with frf: true); defaults: src/dynamics/continuation/settings.rs

objectives:
  ste_pp:
    kind: ste_peak_to_peak
    loads: [nominal]
    title: "STE peak-to-peak at nominal load (case B)"
  ste_h7:
    kind: ste_harmonic_mean
    harmonics: 7
    loads: [nominal]
    title: "mean of the first 7 STE harmonics at nominal load (case C)"
  ste_h7_loads:
    kind: ste_harmonic_mean
    harmonics: 7
    loads: [nominal, p66, p33]
    title: "mean of the first 7 STE harmonics over three loads (case D)"
  dte_rms_loads:
    kind: dte_rms_mean
    loads: [nominal, p66, p33]
    sweep: {speeds: 50, rtol: 1.0e-6, atol: 1.0e-8}   # the objective's sweep: fewer speeds, looser tolerance (same mean RMS to 1e-4 on case A)
    title: "DTE RMS averaged over 500-25000 rpm and three loads (case E)"
  dte_worst_loads:                      # not in the paper: the worst stable response instead of the perturbed start's
    kind: dte_rms_worst_stable
    loads: [nominal, p66, p33]
    sweep: {speeds: 50, rtol: 1.0e-6, atol: 1.0e-8}   # case E's sweep: its attractors seed the FRF and count among the stable responses
    frf: {rtol: 1.0e-6, atol: 1.0e-8, newton_tol: 1.0e-5, step_initial: 0.05, step_max: 0.5, max_turn_deg: 30, liouville_target: 1.0e-5, layer_step: 2.0, max_period: 4, max_switch_period: 2}   # a coarser FRF for the optimizer (BENCHMARKS.md)
    title: "largest DTE RMS among the stable responses, averaged over 500-25000 rpm and three loads (case E_worst)"
  ste_h7_loads_p90:                     # not in the paper: case D's objective made robust
    kind: ste_harmonic_mean
    harmonics: 7
    loads: [nominal, p66, p33]
    quantile: {q: 0.9, samples: 64}     # its P90 over 64 k-chart samples, the same 64 for every design
    title: "P90 over 64 tolerance samples of the mean of the first 7 STE harmonics over three loads (case G)"
  ste_h7_tilts:                         # not in the paper: case D's objective over misalignments too
    kind: ste_harmonic_mean
    harmonics: 7
    loads: [nominal, p66, p33]
    misalignments_um: [0, 10, 20]       # ISO 6336-1: f_ma and f_Hβ are typically 5-25 µm over the face; 0, 10 and 20 µm span aligned to a poor mounting
    title: "mean of the first 7 STE harmonics over three loads and misalignments of 0, 10, 20 µm (case H)"

optimizers:
  ga:                                   # Table 3, with its symbols
    method: ga
    n_pop: 50
    n_iter: 60
    p_c: 1.0
    p_m: 0.4
    c_mult: 1.5
    mutation: per_string                # not in the paper: one bit flips with probability p_m (reading notes, 7)
    bits: 10                            # not in the paper
    coding: gray                        # not in the paper
    selection: sus                      # not in the paper: stochastic universal sampling
    crossover: single_point             # not in the paper: Goldberg's simple GA
    elitism: 1                          # not in the paper
  ga_worst:                             # Table 3 with fewer generations: one design of dte_worst_loads costs an FRF per load (BENCHMARKS.md)
    method: ga
    n_pop: 50
    n_iter: 6
    p_c: 1.0
    p_m: 0.4
    c_mult: 1.5
    mutation: per_string
    bits: 10
    coding: gray
    selection: sus
    crossover: single_point
    elitism: 1
  cmaes:                                # the stronger optimizer, on the GA's budget
    method: cmaes
    max_evaluations: 3050                 # n_pop x (n_iter + 1)
    sigma0: 0.3
    restarts: true
  de:                                   # not in the paper: differential evolution on the GA's budget
    method: de
    max_evaluations: 3050
    population: 20
    strategy: current_to_best1
    f_min: 0.5                          # dither: F ~ U[f_min, f_max] per trial vector
    f_max: 1.0
    cr: 0.9

benchmark:                              # not in the paper: the optimizers on the objectives of B, C, D
  cases: [B, C, D]
  optimizers: [ga, cmaes, de]           # the first is the reference of the median target
  seeds: 15                             # runs from seeds seed, seed + 1, ... for each optimizer and budget
  budgets: [3050, 305]                  # the paper's budget and 10 % of it (the GA keeps n_pop = 50)

tolerance:                              # section 4.4
  involute_band_um: 8
  relief_band_um: 20
  band_sigmas: 3                        # not in the paper: band = ±3σ
  profile_points: 8
  harmonics: 4
  samples: 200

paper:                                  # published values, shown beside ours in the report
  citation: "M. Barbieri, G. Scagliarini, G. Bonori, F. Pellicano, G. Bertacchi, Optimization methods for spur gear dynamics"
  geometry:                             # Table 2's derived rows
    pinion.base_radius_mm: 39.467
    gear.base_radius_mm: 60.610
    pinion.reference_radius_mm: 42.0
    gear.reference_radius_mm: 64.5
    pinion.tooth_thickness_mm: 6.1151
    gear.tooth_thickness_mm: 6.7128
    pair.backlash_mm: 0.3461
    pair.backlash_loa_mm: 0.312
    pair.backside_phase_rad: 1.594232
    pair.transmission_ratio: 0.6511
    pair.contact_ratio: 1.28565
  optima: {D: D_paper, E: E_paper}      # Table 4

cases:
  A:
    title: "No profile modifications"
    modifications: none
    loads: [nominal, p66, p33]
    continuation: true                  # up and down sweeps beside the perturbed start (reading notes, 5)
    frf: true                           # not in the paper: every branch of periodic orbits, stability, bifurcations
  B:
    title: "Optimum of STE peak-to-peak at nominal load"
    optimize: {objective: ste_pp, optimizer: ga, compare: [cmaes]}
    loads: [nominal]
  C:
    title: "Optimum of the first seven STE harmonics at nominal load"
    optimize: {objective: ste_h7, optimizer: ga, compare: [cmaes]}
    loads: [nominal]
  D:
    title: "Static optimization over three loads"
    optimize: {objective: ste_h7_loads, optimizer: ga, compare: [cmaes]}
    loads: [nominal, p66, p33]
    misalignments_um: [0, 10, 20]       # not in the paper: D's profile-only optimum across the face, beside case H
    frf: true
  E:
    title: "Dynamic optimization over three loads"
    optimize: {objective: dte_rms_loads, optimizer: ga}   # add compare: [cmaes] for the CMA-ES run beside it (about 3 more minutes)
    loads: [nominal, p66, p33]
    frf: true
  E_worst:
    title: "Dynamic optimization over three loads against the worst stable response"
    optimize: {objective: dte_worst_loads, optimizer: ga_worst}
    loads: [nominal, p66, p33]
    frf: true
  D_stress:
    title: "Static optimization over three loads with the root stress of both gears held at case A's"
    optimize:                           # not in the paper: D's objective and budget under a root-stress constraint
      objective: ste_h7_loads
      optimizer: ga
      constraints: [{measure: root_stress_max, at_most: case A}]   # at each load and for each gear, Deb's feasibility rules
    loads: [nominal, p66, p33]
    sweep: false                        # a static case, like D's optimization
  D_tip:
    title: "Static optimization over three loads, tip relief only (the paper's closing suggestion)"
    optimize: {objective: ste_h7_loads, optimizer: ga, compare: [cmaes], tip_only: true}
    loads: [nominal, p66, p33]
  F:
    title: "Case D with random manufacturing errors"
    modifications: {from_case: D}
    loads: [nominal]
    monte_carlo: true
  G:
    title: "Robust static optimization over three loads: the P90 under manufacturing errors"
    optimize: {objective: ste_h7_loads_p90, optimizer: ga, compare: [cmaes]}   # CMA-ES or DE: on D's objective the benchmark finds them equal (rank-sum p = 0.93, BENCHMARKS.md)
    loads: [nominal, p66, p33]
    monte_carlo: true                   # the independent check: fresh draws, as many as case F's
  H:
    title: "Profile and lead optimized together over three loads and misalignments of 0, 10, 20 µm"
    optimize: {objective: ste_h7_tilts, optimizer: ga, lead: true}   # not in the paper: the 8 relief parameters and the pinion's lead crowning
    loads: [nominal, p66, p33]
    misalignments_um: [0, 10, 20]       # the objective's, so that its line loads and K_Hβ stand beside D's
    sweep: false                        # a static case: its objective is the STE's
  D_paper:
    title: "The paper's Table 4 case D optimum, evaluated here"
    modifications:
      fixed:
        pinion: {tip_start_roll_deg: 34.488, tip_magnitude_um: 39, root_start_roll_deg: 23.455, root_magnitude_um: 10}
        gear: {tip_start_roll_deg: 30.006, tip_magnitude_um: 37, root_start_roll_deg: 25.168, root_magnitude_um: 0}
    loads: [nominal, p66, p33]
  E_paper:
    title: "The paper's Table 4 case E optimum, evaluated here"
    modifications:
      fixed:
        pinion: {tip_start_roll_deg: 32.715, tip_magnitude_um: 22, root_start_roll_deg: 21.947, root_magnitude_um: 6}
        gear: {tip_start_roll_deg: 30.886, tip_magnitude_um: 20, root_start_roll_deg: 22.545, root_magnitude_um: 2}
    loads: [nominal, p66, p33]
