# A network using the user-defined models of my_models.yaml next to a built-in one.
# Both adapting neurons get the same excitatory step at t = 200 ms; the fast-adapting one
# fades sooner.  The adapting neuron also excites a built-in leak-only interneuron.
neurodsl: 1
name: user_model
include: [my_models.yaml]
variables:
  drive: 0.15
populations:
  slow: {model: adapting}
  fast: {model: adapting_fast}
  relay: {model: markin_interneuron}
synapses:
  - slow -> relay: 0.5
drives:
  step:
    signal:
      value: 0
      steps: [{at: 200 ms, value: drive}]
    targets: {slow: 1.0, fast: 1.0}
monitors:
  - {populations: all, variables: [V, out], every: 1 ms}
simulation: {duration: 2 s, dt: 0.5 ms, method: rk4, substeps: 2}
