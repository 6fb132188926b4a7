# Barbieri, Scagliarini, Bonori, Pellicano, Bertacchi: "Optimization methods for spur gear dynamics".
# The paper's study (studies/paper.yaml) with every expensive setting reduced so that it runs in
# seconds: for tests and CI, not for conclusions. Only the reductions are written here.
extends: paper.yaml
name: paper-quick
title: "Optimization methods for spur gear dynamics: cases A-G, reduced settings for tests and CI"

ste: {mesh: coarse}
dynamics:
  sweep: {speeds: 24, rpm_min: 4000}   # the frequency responses spend most of their time below 4000 rpm (long mesh periods)
  frf: {rtol: 1.0e-5, atol: 1.0e-7, newton_tol: 1.0e-4, step_initial: 0.2, step_max: 2.0, max_turn_deg: 45, max_multiplier_change: 1.0, liouville_target: 1.0e-4, layer_step: 4.0, max_period: 1, max_points: 200}
objectives:
  dte_rms_loads: {sweep: {speeds: 12}}
  dte_worst_loads: {sweep: {speeds: 12}, frf: {rtol: 1.0e-5, atol: 1.0e-7, newton_tol: 1.0e-4, step_initial: 0.2, step_max: 2.0, max_turn_deg: 45, max_multiplier_change: 1.0, liouville_target: 1.0e-4, layer_step: 4.0, max_period: 1, max_points: 200}}
  ste_h7_loads_p90: {quantile: {samples: 4}}
optimizers:
  ga: {n_pop: 8, n_iter: 3}
  ga_worst: {n_pop: 4, n_iter: 1}
  cmaes: {max_evaluations: 32}
  de: {max_evaluations: 32, population: 8}
  # Not a reduction: D_stress keeps the paper's GA (about 2 s, STE only). The quick GA's 32 points
  # find no design that holds the root stress at A's, which lies on the grid's zero relief.
  ga_stress: {method: ga, n_pop: 50, n_iter: 60, p_c: 1.0, p_m: 0.4, c_mult: 1.5, mutation: per_string, bits: 10, coding: gray, selection: sus, crossover: single_point, elitism: 1}
benchmark: {seeds: 3, budgets: [32, 16]}
tolerance: {samples: 6}
cases:
  E: {optimize: {compare: [cmaes]}}
  D_stress: {optimize: {optimizer: ga_stress}}
