# Danner et al. (2017)'s quadruped CPG with an Ornstein-Uhlenbeck noise current in every neuron
# (tau = 10 ms as in the model file; sigma 3 pA: about 1 mV of membrane fluctuation in the
# interneurons, 0.6 mV in the rhythm generators), which breaks the network's symmetries the way the
# paper's noise does, instead of sweep's --neural-noise start perturbation (docs/results/danner.md).
neurodsl: 1
name: danner2017_quadruped_noisy
include: [danner2017_quadruped.yaml]
noise:
  "*": {sigma: 3 pA, tau: 10 ms}
simulation: {duration: 10 s, dt: 1 ms, method: rk4, substeps: 1}
