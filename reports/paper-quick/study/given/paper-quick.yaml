# Barbieri, Scagliarini, Bonori, Pellicano, Bertacchi: "Optimization methods for spur gear dynamics".
# The paper's study (studies/paper.yaml) with every expensive setting reduced so that it runs in
# seconds: for tests and CI, not for conclusions. Only the reductions are written here.
extends: paper.yaml
name: paper-quick
title: "Optimization methods for spur gear dynamics: cases A-G, reduced settings for tests and CI"

ste: {mesh: coarse}
dynamics: {sweep: {speeds: 24}}
objectives:
  dte_rms_loads: {sweep: {speeds: 12}}
  ste_h7_loads_p90: {quantile: {samples: 4}}
optimizers:
  ga: {n_pop: 8, n_iter: 3}
  cmaes: {max_evaluations: 32}
  de: {max_evaluations: 32, population: 8}
benchmark: {seeds: 3, budgets: [32, 16]}
tolerance: {samples: 6}
cases:
  E: {optimize: {compare: [cmaes]}}
