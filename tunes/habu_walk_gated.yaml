# The walking search of docs/results/walking.md ("The walking cat") with the product: CMA-ES over the 72
# variables that the research script scripts/research/walk_search/explore.py searched (PF -> Mn synergies,
# every muscle's passive element and output gain, k1, feedback gains, the rhythm generator's drive,
# time constant and coupling), from the spec's current values (records/tunes/habu_walk_gated started
# from the first walk, scripts/research/walk_search/best_walk_fast.json, and gave the shipped walk), with the
# gates that made the search find a walk: the CPG keeps bursting (rhythm), a cycle of 0.45-0.8 s (period), PF phases in order,
# one stance per CPG cycle and a mean speed of 0.45 m/s.  Fitness = (locomotion time + 3 x distance
# + 0.05 x time up) x the gates, averaged over four perturbed starts.
#
#   neurodsl tune tunes/habu_walk_gated.yaml --out runs/walk_gated --workers 2
neurodsl_tune: 1
description: habu2019 cat, flat ground, gated walking search (CMA-ES)
network: ../networks/habu2019_cat.yaml
parameters:
  "f_*": [0.0, 4.0]
  "h_*": [0.0, 4.0]
  "ks_*": spec
  "leq_*": spec
  "lam_*": spec
  k1: spec
  w_Ia: spec
  w_load: [0.0, 0.5]
  w_inab: [0.0, 3.0]
  d: [1.6, 2.6]
  alpha: [0.0, 1.0]
  beta: [0.0, 1.0]
  tau_rg: spec
  c_rgf: spec
  c_rge: spec
  w_rg_in: spec
  w_in_rg: spec
optimizer: {method: cmaes, population: 16, generations: 30, seed: 7, sigma0: 0.02}
task: {name: flat, duration: 10 s, record_every: 10, stop_on_fall: true, fall_height: 0.24 m, fall_angle: 20 deg}
evaluation: {seeds: [0, 1, 2, 3], posture_noise: 0.02 rad, neural_noise: 1 mV, aggregate: mean}
fitness:
  locomotion_time: {weight: 1, min_speed: 0.05 m/s, window: 0.5 s, settle: 0.5 s, mode: longest}
  distance: {weight: 3}
  survival: {weight: 0.05}
  gates:
    rhythm: {population: "{leg}.RG-F", transient: 1 s, max_period: 0.8 s}
    period: {min: 0.45 s, max: 0.8 s, power: 4}
    phase_order: {floor: 0.3}
    single_stance: {power: 4}
    speed: {target: 0.45 m/s, power: 2}
