# Danner et al. (2017)'s quadruped CPG with the model file's own noise: an Ornstein-Uhlenbeck
# current of sigma 0.005 pA (the simulator's default sigmaNoise; the file's 0.075 is commented out)
# and tau 10 ms in every neuron.  danner2017_quadruped_noisy.yaml has 3 pA, 600 times more
# (docs/results/danner.md, "With the model's noise").
neurodsl: 1
name: danner2017_quadruped_model_noise
include: [danner2017_quadruped.yaml]
noise:
  "*": {sigma: 0.005 pA, tau: 10 ms}
simulation: {duration: 10 s, dt: 1 ms, method: rk4, substeps: 1}
