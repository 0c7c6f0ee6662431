# Topology comparison on equal terms (docs/results/comparison.md), ground stage 1 of 2: the paper's 12-neuron CPG (networks/habu2019_cat.yaml).
# From the shared suspended-stage values every candidate collapses within 0.5 s, so the gated
# walk's fitness is 0 for all and gives CMA-ES nothing to follow; stage 1 rewards standing up and
# moving (time up + longest stretch at >= 0.05 m/s + 3 x distance, no gates), stage 2
# (habu2019.yaml) the gated walk from stage 1's best.  The same for every topology: start,
# fitness, budget (stage 1: 24 x 21 = 504 candidates; with stage 2, 1,512), seeds and task.
#
#   neurodsl tune tunes/compare/habu2019.stage1.yaml --out records/tunes/compare/habu2019.stage1 --workers 2
neurodsl_tune: 1
description: "topology comparison, ground stage 1 (stand and step): the paper's 12-neuron CPG (networks/habu2019_cat.yaml)"
network: ../../networks/habu2019_cat.yaml
initial: {values: ../../networks/habu2019_cat.suspended.yaml}
parameters:
  "ks_*": spec
  "leq_*": spec
  "lam_*": spec
  k1: spec
  w_Ia: spec
  w_load: [0.0, 0.5]
  w_inab: [0.0, 3.0]
  d: [1.6, 2.6]
  tau_rg: spec
  c_rgf: spec
  c_rge: spec
  w_rg_in: spec
  w_in_rg: spec
  alpha: [0.0, 1.0]
  beta: [0.0, 1.0]
  "f_*": [0.0, 4.0]
  "h_*": [0.0, 4.0]
  "pf_*": spec
  c_pf: spec
  C_td: spec
  C_lo: spec
optimizer: {method: cmaes, population: 24, generations: 21, seed: 21, sigma0: 0.1}
task: {name: flat, duration: 10 s, record_every: 10, stop_on_fall: true, fall_height: 0.24 m, fall_angle: 35 deg}
evaluation: {seeds: [0, 1], posture_noise: 0.02 rad, neural_noise: 1 mV, aggregate: mean}
fitness:
  locomotion_time: {weight: 1, min_speed: 0.05 m/s, window: 0.5 s, settle: 0.5 s, mode: longest}
  distance: {weight: 3}
  survival: {weight: 1}
