# The topology study on equal terms (docs/results/comparison.md, studies/topologies.yaml), stage 'supported': on flat ground with a body-weight support lowered from 60 % to 0 % over the generations
# Topology: the paper's CPG with Danner 2017's interlimb interneurons (networks/habu2019_danner_cat.yaml).  Every topology has the same stages, start
# (tunes/compare/start_shared_danner.yaml: the shared suspended values), budgets, fitness and seeds; the study
# runs each stage from the previous stage's best with optimiser seeds 1, 2, 3 (--seed, --start).  Alone:
#   neurodsl tune tunes/study/habu2019_danner.supported.yaml --out runs/study/habu2019_danner.supported --workers 2 [--seed N] [--start PREVIOUS/best.yaml]
neurodsl_tune: 1
description: "topology study, supported: the paper's CPG with Danner 2017's interlimb interneurons"
network: ../../networks/habu2019_danner_cat.yaml
initial: {values: ../compare/start_shared_danner.yaml}
parameters:  # everything: body (passive elements, output gains), rhythm, feedback, coupling, PF part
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
  cin_to_rg: [0.0, 0.5]
  a_d: [0.0, 0.5]
  "f_*": [0.0, 4.0]
  "h_*": [0.0, 4.0]
  "pf_*": spec
  c_pf: spec
  C_td: spec
  C_lo: spec
optimizer: {method: cmaes, population: 24, generations: 84, seed: 1, sigma0: 0.1}
task: {name: flat, duration: 10 s, record_every: 10, stop_on_fall: true, fall_height: 0.24 m, fall_angle: 35 deg, support_schedule: [[0, 0.6], [21, 0.3], [42, 0.1], [63, 0.0]]}
evaluation: {seeds: [0], posture_noise: 0.02 rad, neural_noise: 1 mV}  # one start: a curriculum; the free stage has two
fitness:  # smooth, no gates: from the motor stage's values the cat still falls, and a gate of 0 for all gives the search nothing to follow
  locomotion_time: {weight: 1, min_speed: 0.05 m/s, window: 0.5 s, settle: 0.5 s, mode: longest}
  distance: {weight: 3}
  survival: {weight: 1}
