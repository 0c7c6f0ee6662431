# The topology study on equal terms (docs/results/comparison.md, studies/topologies.yaml), stage 'free': on flat ground unsupported, from the supported stage's best
# Topology: the paper's CPG with Danner 2017's interlimb interneurons (networks/habu2019_danner_cat.yaml).  Every topology has the same stages, start
# (tunes/compare/start_shared_danner.yaml: the shared suspended values), budgets, fitness and seeds; the study
# runs each stage from the previous stage's best with optimiser seeds 1, 2, 3 (--seed, --start).  Alone:
#   neurodsl tune tunes/study/habu2019_danner.free.yaml --out runs/study/habu2019_danner.free --workers 2 [--seed N] [--start PREVIOUS/best.yaml]
neurodsl_tune: 1
description: "topology study, free: the paper's CPG with Danner 2017's interlimb interneurons"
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
optimizer: {method: cmaes, population: 24, generations: 42, seed: 1, sigma0: 0.05}
task: {name: flat, duration: 20 s, record_every: 10, stop_on_fall: true, fall_height: 0.24 m, fall_angle: 35 deg}  # 20 s: the first seed's 10 s walks fell at 9 s of a 60 s run
evaluation: {seeds: [0, 1], posture_noise: 0.02 rad, neural_noise: 1 mV, aggregate: mean}
fitness:  # the supported stage's, with a smooth speed gate: forward, at a walking speed
  locomotion_time: {weight: 1, min_speed: 0.05 m/s, window: 0.5 s, settle: 0.5 s, mode: longest}
  distance: {weight: 3}
  survival: {weight: 1}
  gates:
    speed: {target: 0.45 m/s, power: 1}
