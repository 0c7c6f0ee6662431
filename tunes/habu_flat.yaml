# The paper's GA on the paper's CPG: walking on flat ground (issue 5, point 4).
# Every variable of networks/habu2019_cat.yaml that declares min and max is tuned within them; the
# leg-load and Ia feedback are switched on (they are 0 in the suspended stage).  Fitness: the
# paper's continuous locomotion time at >= 0.05 m/s, averaged over three initial conditions
# (perturbed posture and neural state), plus a small reward for staying up (a direction for the
# early generations, in which every candidate falls before it could walk) and a weak pull towards
# 0.5 m/s.
neurodsl_tune: 1
description: habu2019 cat, flat ground, paper's GA
network: ../networks/habu2019_cat.yaml
parameters:
  "*": spec                               # the 68 variables with min/max in the network (session 2)
  w_load: {bounds: spec, init: 1.0}       # feedback on: start away from the suspended stage's 0
  w_Ia: {bounds: spec, init: 0.3}
initial: {distribution: gaussian, spread: 10 %, relative_to: range, include_current: true}
optimizer: {method: ga, population: 300, generations: 50, seed: 1, elites: 2, alpha: 0.5,
            locus_rate: 0.3, pair_rate: 1.0}
task: {name: flat, duration: 10 s, record_every: 10, stop_on_fall: true}
evaluation: {seeds: [0, 1, 2], posture_noise: 0.02 rad, neural_noise: 1 mV, aggregate: mean}
fitness:
  locomotion_time: {weight: 1, min_speed: 0.05 m/s, window: 0.5 s, settle: 0.5 s, mode: longest}
  survival: {weight: 0.2}
  target_speed: {weight: 0.5, target: 0.5 m/s}
