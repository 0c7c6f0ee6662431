# The topology study (docs/results/comparison.md): the paper's 12-neuron CPG, Markin-2016-style PF half-centres
# per joint, the classic two-level CPG, and the paper's CPG coupled by Danner 2017's interlimb
# interneurons, tuned on equal terms and put through the same experiments; the shipped habu2019_cat
# values (the long tuning of docs/results/walking.md) as the reference row.
#
# Equal terms: every topology starts from the same shared values (tunes/compare/start_shared*.yaml),
# and goes through the same stages with the same budgets, fitness and optimiser seeds 1, 2, 3
# (tunes/study/<topology>.<stage>.yaml, each runnable alone):
#   motor      5,000 candidates: open loop on the shipped walk's sensor streams, fitted to its motor pattern
#   supported  2,016 candidates: flat ground, 10 s, the body-weight support lowered 60 % -> 30 % -> 10 % -> 0 % (one start each)
#   free       1,008 candidates: flat ground, unsupported, 20 s episodes (two starts each)
#   motor_emg  5,000 candidates (side stage, not continued): fitted to cat EMG timing instead
# The experiments then run on each topology with its best seed's values.
#
#   neurodsl compare --study studies/topologies.yaml --out records/studies/topologies --workers 2 --resume
#   neurodsl compare --study-page records/studies/topologies --page docs/results/comparison.md
neurodsl_study: 1
name: topologies
description: four CPG topologies on the same cat, tuned in the same stages from the same start, and the shipped walk
seeds: [1, 2, 3]
topologies:
  habu2019:
    label: habu2019 (staged tuning)
    network: ../networks/habu2019_cat.yaml
    stages: [../tunes/study/habu2019.motor.yaml, ../tunes/study/habu2019.supported.yaml, ../tunes/study/habu2019.free.yaml]
    side_stages: [../tunes/study/habu2019.motor_emg.yaml]
  markin2016:
    label: markin2016 (staged tuning)
    network: ../networks/markin2016_cat.yaml
    stages: [../tunes/study/markin2016.motor.yaml, ../tunes/study/markin2016.supported.yaml, ../tunes/study/markin2016.free.yaml]
    side_stages: [../tunes/study/markin2016.motor_emg.yaml]
  rybak2006:
    label: rybak2006 (staged tuning)
    network: ../networks/rybak2006_cat.yaml
    stages: [../tunes/study/rybak2006.motor.yaml, ../tunes/study/rybak2006.supported.yaml, ../tunes/study/rybak2006.free.yaml]
    side_stages: [../tunes/study/rybak2006.motor_emg.yaml]
  habu2019_danner:
    label: habu2019 + Danner CINs (staged tuning)
    network: ../networks/habu2019_danner_cat.yaml
    stages: [../tunes/study/habu2019_danner.motor.yaml, ../tunes/study/habu2019_danner.supported.yaml,
             ../tunes/study/habu2019_danner.free.yaml]
    side_stages: [../tunes/study/habu2019_danner.motor_emg.yaml]
  habu2019_shipped:
    label: habu2019 (shipped values)
    network: ../networks/habu2019_cat.yaml
experiments: [flat, step, pendulum_front, pendulum_side, slope, speed_drive]
