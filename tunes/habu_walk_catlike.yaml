# tunes/habu_walk_gated.yaml with the cat's cycle: a period gate of 0.62-0.75 s (the cat walks with
# 0.64-0.69 s) and a speed target of 0.5 m/s; CMA-ES seed 8, 60 generations.  Started from the
# shipped walk, it gave networks/habu2019_cat.catlike.yaml (run kept in records/tunes/habu_walk_catlike;
# docs/results/walking.md, "A more cat-like walk").
#
#   neurodsl tune tunes/habu_walk_catlike.yaml --out runs/walk_catlike --workers 2
neurodsl_tune: 1
description: habu2019 cat, flat ground, gated walking search with the cat's cycle (CMA-ES)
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
optimizer: {method: cmaes, population: 16, generations: 60, seed: 8, sigma0: 0.02}
task: {name: flat, duration: 10 s, record_every: 10, stop_on_fall: true, fall_height: 0.24 m, fall_angle: 20 deg}
evaluation: {seeds: [0, 1, 2, 3], posture_noise: 0.02 rad, neural_noise: 1 mV, aggregate: mean}
fitness:
  locomotion_time: {weight: 1, min_speed: 0.05 m/s, window: 0.5 s, settle: 0.5 s, mode: longest}
  distance: {weight: 3}
  survival: {weight: 0.05}
  gates:
    rhythm: {population: "{leg}.RG-F", transient: 1 s, max_period: 0.8 s}
    period: {min: 0.62 s, max: 0.75 s, power: 4}
    phase_order: {floor: 0.3}
    single_stance: {power: 4}
    speed: {target: 0.5 m/s, power: 2}
