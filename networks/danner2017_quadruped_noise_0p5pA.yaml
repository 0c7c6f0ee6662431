# Danner et al. (2017)'s quadruped CPG with an Ornstein-Uhlenbeck noise current of sigma 0.5 pA
# (100 times the model file's 0.005 pA) and tau 10 ms in every neuron: between the model's own
# noise (danner2017_quadruped_model_noise.yaml) and 3 pA (danner2017_quadruped_noisy.yaml);
# docs/results/danner.md, "With the model's noise".
neurodsl: 1
name: danner2017_quadruped_noise_0p5pA
include: [danner2017_quadruped.yaml]
noise:
  "*": {sigma: 0.5 pA, tau: 10 ms}
simulation: {duration: 10 s, dt: 1 ms, method: rk4, substeps: 1}
