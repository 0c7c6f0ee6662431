# Second stage on flat ground (docs/results/walking.md, "The walking cat"): the rhythm generator stays as
# tuned in the suspended stage (d, drive gains, tau_h, alpha, beta are not tuned, as in the paper's
# procedure); the GA tunes the PF -> Mn synergies of fore and hind legs, every muscle's passive
# element (k_stiff, l_eq), k1, lambda and the feedback gains, starting from a standing base that
# keeps the CPG running (k1 0.03, k_stiff 0.3, l_eq 0.85).
neurodsl_tune: 1
description: habu2019 cat, flat ground, stage 2 (rhythm fixed)
network: ../networks/habu2019_cat.yaml
parameters:
  "f_*": [0.0, 4.0]
  "h_*": [0.0, 4.0]
  "ks_*": {bounds: spec, init: 0.3}
  "leq_*": {bounds: spec, init: 0.85}
  k1: {bounds: spec, init: 0.03}
  lam: spec
  w_Ia: {bounds: spec, init: 0.1}
  w_load: {bounds: [0.0, 1.5], init: 0.3}
initial: {distribution: gaussian, spread: 10 %, relative_to: range, include_current: true}
optimizer: {method: ga, population: 120, generations: 200, seed: 2, elites: 2, alpha: 0.5,
            locus_rate: 0.3, pair_rate: 1.0}
task: {name: flat, duration: 10 s, record_every: 10, stop_on_fall: true}
evaluation: {seeds: [0, 1], posture_noise: 0.02 rad, neural_noise: 1 mV, aggregate: mean}
fitness:
  locomotion_time: {weight: 1, min_speed: 0.05 m/s, window: 0.5 s, settle: 0.5 s, mode: longest}
  survival: {weight: 0.1}
  target_speed: {weight: 0.5, target: 0.5 m/s}
