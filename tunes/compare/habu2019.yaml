# Topology comparison on equal terms (docs/results/comparison.md), ground stage 2 of 2: the paper's 12-neuron CPG (networks/habu2019_cat.yaml).
# From stage 1's best (habu2019.stage1.yaml: standing and shuffling, every CPG silent under load) the
# gated walk of docs/results/walking.md is 0 for every candidate (no rhythm, so the rhythm and period gates
# are 0), so stage 2 keeps stage 1's terms and multiplies them by the two smooth gates only: speed
# (target 0.45 m/s, linear) and single stance (power 4).  The same for every topology: fitness,
# budget (stage 1 24 x 21 = 504, then 24 x 42 = 1,008: 1,512 candidates), seeds and task; the tuned
# set is the shared one (muscles, feedback, drive, RG, coupling) plus the topology's own PF part
# and synergies.
#
#   neurodsl tune tunes/compare/habu2019.yaml --out records/tunes/compare/habu2019 --workers 2
neurodsl_tune: 1
description: "topology comparison, ground stage 2 (walk): the paper's 12-neuron CPG (networks/habu2019_cat.yaml)"
network: ../../networks/habu2019_cat.yaml
initial: {values: ../../records/tunes/compare/habu2019.stage1/best.yaml}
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
optimizer: {method: cmaes, population: 24, generations: 42, seed: 21, sigma0: 0.05}
task: {name: flat, duration: 10 s, record_every: 10, stop_on_fall: true, fall_height: 0.24 m, fall_angle: 35 deg}
evaluation: {seeds: [0, 1], posture_noise: 0.02 rad, neural_noise: 1 mV, aggregate: mean}
fitness:
  locomotion_time: {weight: 1, min_speed: 0.05 m/s, window: 0.5 s, settle: 0.5 s, mode: longest}
  distance: {weight: 3}
  survival: {weight: 1}
  gates:  # smooth only: from stage 1's standing cats (their CPGs silent) the rhythm and period gates are 0 for all
    speed: {target: 0.45 m/s, power: 1}
    single_stance: {power: 4}
