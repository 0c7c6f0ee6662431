# The topology study on equal terms (docs/results/comparison.md, studies/topologies.yaml), stage 'motor': the network open loop on the shipped walk's sensor streams, fitted to that walk's motor pattern
# Topology: the paper's 12-neuron CPG (networks/habu2019_cat.yaml).  Every topology has the same stages, start
# (tunes/compare/start_shared.yaml: the shared suspended values), budgets, fitness and seeds; the study
# runs each stage from the previous stage's best with optimiser seeds 1, 2, 3 (--seed, --start).  Alone:
#   neurodsl tune tunes/study/habu2019.motor.yaml --out runs/study/habu2019.motor --workers 2 [--seed N] [--start PREVIOUS/best.yaml]
neurodsl_tune: 1
description: "topology study, motor: the paper's 12-neuron CPG"
network: ../../networks/habu2019_cat.yaml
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
  "f_*": [0.0, 4.0]
  "h_*": [0.0, 4.0]
  "pf_*": spec
  c_pf: spec
  C_td: spec
  C_lo: spec
optimizer: {method: cmaes, population: 50, generations: 100, seed: 1, sigma0: 0.1}
task:
  name: motor_pattern
  duration: 5 s
  options:
    replay: {network: ../../networks/habu2019_cat.yaml, task: flat, duration: 6 s}  # the shipped walk, recorded every step
    target: replay
    transient: 1 s
evaluation: {seeds: [0], neural_noise: 1 mV}
fitness: {motor_pattern: {weight: 1}}
