# A cheap tuning task (seconds, no body): tune the drive d and the RG -> In weight of the Markin
# single-joint CPG so that its rhythm has a period of 0.8 s (it starts at about 1.18 s).
# Runs standalone through batched neurodsl.simulate; used by the tests and the tutorial in
# docs/guide/tuning.md.
neurodsl_tune: 1
description: Markin single-joint CPG towards a 0.8 s period
network: ../networks/markin2010_single_joint.yaml
parameters:
  d: spec              # the spec's min/max: [0.5, 3.0]
  w_rg_in: [0.1, 1.0]
initial: {distribution: gaussian, spread: 10 %, relative_to: range}
optimizer: {method: ga, population: 16, generations: 6, seed: 1, elites: 2, alpha: 0.5,
            locus_rate: 0.3, pair_rate: 1.0}
task: {name: network, duration: 4 s}
fitness:
  period: {population: RG-F, target: 0.8 s, transient: 0.5 s, weight: 1}
