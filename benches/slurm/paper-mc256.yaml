# The cluster benchmark of BENCHMARKS.md ("A sharded run on the local cluster", re-run with
# benches/slurm/mc256.sh): the paper's Monte-Carlo of case D's optimum under manufacturing errors
# (case F) with 256 samples, against the unmodified case A. The other cases are left out.
extends: ../../studies/paper.yaml
name: paper-mc256
title: "The paper's case F Monte-Carlo with 256 samples (cluster benchmark)"
tolerance: {samples: 256}
paper: {optima: null}              # the published optima are cases left out here
cases: {B: null, C: null, E: null, D_tip: null, D_paper: null, E_paper: null}
