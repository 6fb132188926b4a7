# The study as resolved by spurlab 0.1.0: `extends` merged and every default filled in
# (null: none). `spurlab run` and `spurlab reproduce` read it like any study file.
name: paper-pem
title: 'Optimization methods for spur gear dynamics: cases A-F, teeth uncoupled (potential-energy method)'
seed: 20081001
pair:
  center_distance_mm: 111.0
  normal_backlash_um: null
  misalignment_um: 0.0
  pinion:
    teeth: 28
    module_mm: 3.0
    pressure_angle_deg: 20.0
    profile_shift_mm: 1.927
    thickness_allowance_um: 0.0
    face_width_mm: 20.0
    hob_tip_radius_mm: 0.9
    outer_diameter_mm: 93.1
    root_diameter_mm: 79.1
    bore_diameter_mm: 40.0
    mass_kg: 0.71681
    inertia_kg_m2: 0.0008076
    density_kg_m3: null
    youngs_modulus_mpa: 206000.0
    poisson_ratio: 0.3
    lead_crowning_um: 0.0
    end_relief: null
    f_hb_um: 0.0
  gear:
    teeth: 43
    module_mm: 3.0
    pressure_angle_deg: 20.0
    profile_shift_mm: 2.748
    thickness_allowance_um: 0.0
    face_width_mm: 20.0
    hob_tip_radius_mm: 0.9
    outer_diameter_mm: 139.7
    root_diameter_mm: 126.2
    bore_diameter_mm: 40.0
    mass_kg: 1.9823
    inertia_kg_m2: 0.0047762
    density_kg_m3: null
    youngs_modulus_mpa: 206000.0
    poisson_ratio: 0.3
    lead_crowning_um: 0.0
    end_relief: null
    f_hb_um: 0.0
loads:
- name: nominal
  torque_nm: 470.0
  misalignment_um: 0.0
- name: p66
  torque_nm: 310.2
  misalignment_um: 0.0
- name: p33
  torque_nm: 155.1
  misalignment_um: 0.0
relief_box:
  pinion:
    tip_start_roll_deg:
      min: operating_pitch
      max: tip
    tip_magnitude:
      min_um: 0.0
      max_um: 40.0
    root_start_roll_deg:
      min: sap
      max: operating_pitch
    root_magnitude:
      min_um: 0.0
      max_um: 40.0
    root_end_roll_deg: 14.433
    tip_shape: linear
    root_shape: linear
    lead_crowning:
      min_um: 0.0
      max_um: 40.0
  gear:
    tip_start_roll_deg:
      min: operating_pitch
      max: tip
    tip_magnitude:
      min_um: 0.0
      max_um: 40.0
    root_start_roll_deg:
      min: sap
      max: operating_pitch
    root_magnitude:
      min_um: 0.0
      max_um: 40.0
    root_end_roll_deg: 20.576
    tip_shape: linear
    root_shape: linear
    lead_crowning: null
ste:
  positions: 15
  compliance: potential_energy
  reference_compliance: finite_element
  mesh: default
  sector_teeth: 3
  flank_points: 60
  face_slices: 10
  face_coupling:
    law: independent
dynamics:
  damping_ratio: 0.01
  lambda_per_m: 100000000.0
  sweep:
    rpm_min: 500.0
    rpm_max: 25000.0
    speeds: 200
    initial:
      kind: perturbed
      x_bar: 0.0
      v_bar: 0.0
    method: radau5
    rtol: 1e-8
    atol: 1e-10
    steady_tol: 1e-6
    max_periods: 3000
    max_decay: 30.0
    max_subharmonic: 8
    record_periods: 32
    extrapolate: true
    max_steps: 5000000
  frf:
    rtol: 1e-9
    atol: 1e-11
    max_steps: 1000000
    liouville_target: 3e-9
    layer_step: 0.5
    newton_tol: 1e-7
    newton_iterations: 8
    step_initial: 0.02
    step_min: 1e-7
    step_max: 0.2
    max_turn_deg: 20.0
    max_multiplier_change: 0.4
    max_period: 8
    max_switch_period: 4
    max_points: 5000
    switch_offset: 0.01
    max_amplitude: 5.0
objectives:
  dte_rms_loads:
    kind: dte_rms_mean
    loads:
    - nominal
    - p66
    - p33
    misalignments_um: null
    harmonics: null
    sweep:
      rpm_min: 500.0
      rpm_max: 25000.0
      speeds: 50
      initial:
        kind: perturbed
        x_bar: 0.0
        v_bar: 0.0
      method: radau5
      rtol: 1e-6
      atol: 1e-8
      steady_tol: 1e-6
      max_periods: 3000
      max_decay: 30.0
      max_subharmonic: 8
      record_periods: 32
      extrapolate: true
      max_steps: 5000000
    frf: null
    title: DTE RMS averaged over 500-25000 rpm and three loads (case E)
    quantile: null
  dte_worst_loads:
    kind: dte_rms_worst_stable
    loads:
    - nominal
    - p66
    - p33
    misalignments_um: null
    harmonics: null
    sweep:
      rpm_min: 500.0
      rpm_max: 25000.0
      speeds: 50
      initial:
        kind: perturbed
        x_bar: 0.0
        v_bar: 0.0
      method: radau5
      rtol: 1e-6
      atol: 1e-8
      steady_tol: 1e-6
      max_periods: 3000
      max_decay: 30.0
      max_subharmonic: 8
      record_periods: 32
      extrapolate: true
      max_steps: 5000000
    frf:
      rtol: 1e-6
      atol: 1e-8
      max_steps: 1000000
      liouville_target: 0.00001
      layer_step: 2.0
      newton_tol: 0.00001
      newton_iterations: 8
      step_initial: 0.05
      step_min: 1e-7
      step_max: 0.5
      max_turn_deg: 30.0
      max_multiplier_change: 0.4
      max_period: 4
      max_switch_period: 2
      max_points: 5000
      switch_offset: 0.01
      max_amplitude: 5.0
    title: largest DTE RMS among the stable responses, averaged over 500-25000 rpm and three loads (case E_worst)
    quantile: null
  ste_h7:
    kind: ste_harmonic_mean
    loads:
    - nominal
    misalignments_um: null
    harmonics: 7
    sweep: null
    frf: null
    title: mean of the first 7 STE harmonics at nominal load (case C)
    quantile: null
  ste_h7_loads:
    kind: ste_harmonic_mean
    loads:
    - nominal
    - p66
    - p33
    misalignments_um: null
    harmonics: 7
    sweep: null
    frf: null
    title: mean of the first 7 STE harmonics over three loads (case D)
    quantile: null
  ste_h7_loads_p90:
    kind: ste_harmonic_mean
    loads:
    - nominal
    - p66
    - p33
    misalignments_um: null
    harmonics: 7
    sweep: null
    frf: null
    title: P90 over 64 tolerance samples of the mean of the first 7 STE harmonics over three loads (case G)
    quantile:
      q: 0.9
      samples: 64
  ste_h7_tilts:
    kind: ste_harmonic_mean
    loads:
    - nominal
    - p66
    - p33
    misalignments_um:
    - 0.0
    - 10.0
    - 20.0
    harmonics: 7
    sweep: null
    frf: null
    title: mean of the first 7 STE harmonics over three loads and misalignments of 0, 10, 20 µm (case H)
    quantile: null
  ste_pp:
    kind: ste_peak_to_peak
    loads:
    - nominal
    misalignments_um: null
    harmonics: null
    sweep: null
    frf: null
    title: STE peak-to-peak at nominal load (case B)
    quantile: null
optimizers:
  cmaes:
    method: cmaes
    max_evaluations: 3050
    sigma0: 0.3
    lambda: null
    restarts: true
    ipop_factor: 2.0
    tol_fun: 1e-12
    tol_x: 1e-12
  de:
    method: de
    max_evaluations: 3050
    population: 20
    strategy: current_to_best1
    f_min: 0.5
    f_max: 1.0
    cr: 0.9
    tol_fun: 1e-12
  ga:
    method: ga
    n_pop: 50
    n_iter: 60
    p_c: 1.0
    p_m: 0.4
    c_mult: 1.5
    bits: 10
    coding: gray
    selection: sus
    crossover: single_point
    mutation: per_string
    elitism: 1
  ga_worst:
    method: ga
    n_pop: 50
    n_iter: 6
    p_c: 1.0
    p_m: 0.4
    c_mult: 1.5
    bits: 10
    coding: gray
    selection: sus
    crossover: single_point
    mutation: per_string
    elitism: 1
tolerance:
  involute_band_um: 8.0
  relief_band_um: 20.0
  band_sigmas: 3.0
  profile_points: 8
  harmonics: 4
  samples: 200
  own_stiffness: false
  f_hb_um: 0.0
  f_ma_um: 0.0
benchmark:
  cases:
  - B
  - C
  - D
  optimizers:
  - ga
  - cmaes
  - de
  seeds: 15
  budgets:
  - 3050
  - 305
report:
  templates: null
paper:
  citation: M. Barbieri, G. Scagliarini, G. Bonori, F. Pellicano, G. Bertacchi, Optimization methods for spur gear dynamics
  geometry:
    gear.base_radius_mm: 60.61
    gear.reference_radius_mm: 64.5
    gear.tooth_thickness_mm: 6.7128
    pair.backlash_loa_mm: 0.312
    pair.backlash_mm: 0.3461
    pair.backside_phase_rad: 1.594232
    pair.contact_ratio: 1.28565
    pair.transmission_ratio: 0.6511
    pinion.base_radius_mm: 39.467
    pinion.reference_radius_mm: 42.0
    pinion.tooth_thickness_mm: 6.1151
  optima:
    D: D_paper
    E: E_paper
cases:
  A:
    title: No profile modifications
    modifications: none
    optimize: null
    loads:
    - nominal
    - p66
    - p33
    misalignments_um: null
    sweep: true
    continuation: true
    frf: true
    monte_carlo: false
  B:
    title: Optimum of STE peak-to-peak at nominal load
    modifications: null
    optimize:
      objective: ste_pp
      optimizer: ga
      compare:
      - cmaes
      tip_only: false
      lead: false
    loads:
    - nominal
    misalignments_um: null
    sweep: true
    continuation: false
    frf: false
    monte_carlo: false
  C:
    title: Optimum of the first seven STE harmonics at nominal load
    modifications: null
    optimize:
      objective: ste_h7
      optimizer: ga
      compare:
      - cmaes
      tip_only: false
      lead: false
    loads:
    - nominal
    misalignments_um: null
    sweep: true
    continuation: false
    frf: false
    monte_carlo: false
  D:
    title: Static optimization over three loads
    modifications: null
    optimize:
      objective: ste_h7_loads
      optimizer: ga
      compare:
      - cmaes
      tip_only: false
      lead: false
    loads:
    - nominal
    - p66
    - p33
    misalignments_um:
    - 0.0
    - 10.0
    - 20.0
    sweep: true
    continuation: false
    frf: true
    monte_carlo: false
  D_paper:
    title: The paper's Table 4 case D optimum, evaluated here
    modifications:
      fixed:
        pinion:
          tip_start_roll_deg: 34.488
          tip_magnitude_um: 39.0
          root_start_roll_deg: 23.455
          root_magnitude_um: 10.0
          tip_shape: linear
          root_shape: linear
        gear:
          tip_start_roll_deg: 30.006
          tip_magnitude_um: 37.0
          root_start_roll_deg: 25.168
          root_magnitude_um: 0.0
          tip_shape: linear
          root_shape: linear
    optimize: null
    loads:
    - nominal
    - p66
    - p33
    misalignments_um: null
    sweep: true
    continuation: false
    frf: false
    monte_carlo: false
  D_tip:
    title: Static optimization over three loads, tip relief only (the paper's closing suggestion)
    modifications: null
    optimize:
      objective: ste_h7_loads
      optimizer: ga
      compare:
      - cmaes
      tip_only: true
      lead: false
    loads:
    - nominal
    - p66
    - p33
    misalignments_um: null
    sweep: true
    continuation: false
    frf: false
    monte_carlo: false
  E:
    title: Dynamic optimization over three loads
    modifications: null
    optimize:
      objective: dte_rms_loads
      optimizer: ga
      compare: []
      tip_only: false
      lead: false
    loads:
    - nominal
    - p66
    - p33
    misalignments_um: null
    sweep: true
    continuation: false
    frf: true
    monte_carlo: false
  E_paper:
    title: The paper's Table 4 case E optimum, evaluated here
    modifications:
      fixed:
        pinion:
          tip_start_roll_deg: 32.715
          tip_magnitude_um: 22.0
          root_start_roll_deg: 21.947
          root_magnitude_um: 6.0
          tip_shape: linear
          root_shape: linear
        gear:
          tip_start_roll_deg: 30.886
          tip_magnitude_um: 20.0
          root_start_roll_deg: 22.545
          root_magnitude_um: 2.0
          tip_shape: linear
          root_shape: linear
    optimize: null
    loads:
    - nominal
    - p66
    - p33
    misalignments_um: null
    sweep: true
    continuation: false
    frf: false
    monte_carlo: false
  E_worst:
    title: Dynamic optimization over three loads against the worst stable response
    modifications: null
    optimize:
      objective: dte_worst_loads
      optimizer: ga_worst
      compare: []
      tip_only: false
      lead: false
    loads:
    - nominal
    - p66
    - p33
    misalignments_um: null
    sweep: true
    continuation: false
    frf: true
    monte_carlo: false
  F:
    title: Case D with random manufacturing errors
    modifications:
      from_case: D
    optimize: null
    loads:
    - nominal
    misalignments_um: null
    sweep: true
    continuation: false
    frf: false
    monte_carlo: true
  G:
    title: 'Robust static optimization over three loads: the P90 under manufacturing errors'
    modifications: null
    optimize:
      objective: ste_h7_loads_p90
      optimizer: ga
      compare:
      - cmaes
      tip_only: false
      lead: false
    loads:
    - nominal
    - p66
    - p33
    misalignments_um: null
    sweep: true
    continuation: false
    frf: false
    monte_carlo: true
  H:
    title: Profile and lead optimized together over three loads and misalignments of 0, 10, 20 µm
    modifications: null
    optimize:
      objective: ste_h7_tilts
      optimizer: ga
      compare: []
      tip_only: false
      lead: true
    loads:
    - nominal
    - p66
    - p33
    misalignments_um:
    - 0.0
    - 10.0
    - 20.0
    sweep: false
    continuation: false
    frf: false
    monte_carlo: false
