# The topology study on equal terms (docs/results/comparison.md, studies/topologies.yaml), stage 'motor_emg': the same, fitted to walking cats' EMG timing (tunes/targets/cat_emg_walk.yaml), a pattern no topology produced
# Topology: Markin-2016-style PF half-centres per joint (networks/markin2016_cat.yaml).  Every topology has the same stages, start
# (tunes/compare/start_shared.yaml: the shared suspended values), budgets, fitness and seeds; the study
# runs each stage from the previous stage's best with optimiser seeds 1, 2, 3 (--seed, --start).  Alone:
#   neurodsl tune tunes/study/markin2016.motor_emg.yaml --out runs/study/markin2016.motor_emg --workers 2 [--seed N] [--start PREVIOUS/best.yaml]
neurodsl_tune: 1
description: "topology study, motor_emg: Markin-2016-style PF half-centres per joint"
network: ../../networks/markin2016_cat.yaml
initial: {values: ../compare/start_shared.yaml}
parameters:  # the network's own: rhythm, feedback, coupling, PF part and synergies (no body)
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
  "m_*": spec
optimizer: {method: cmaes, population: 50, generations: 100, seed: 1, sigma0: 0.1}
task:
  name: motor_pattern
  duration: 5 s
  options:
    replay: {network: ../../networks/habu2019_cat.yaml, task: flat, duration: 6 s}  # the shipped walk, recorded every step
    target: ../targets/cat_emg_walk.yaml
    transient: 1 s
evaluation: {seeds: [0], neural_noise: 1 mV}
fitness: {motor_pattern: {weight: 1}}
