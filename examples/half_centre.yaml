# The network of docs/guide/tutorial.md: a two-neuron half-centre oscillator.
# Two rhythm-generator neurons (persistent-sodium, Markin et al. 2010) excite one inhibitory
# interneuron each, which inhibits the other side.  A tonic drive d excites both; the slow
# inactivation of I_NaP ends each burst and the other side escapes: they alternate.
neurodsl: 1
name: half_centre
description: Two markin_rg neurons inhibiting each other through two markin_interneurons.

variables:
  d: {value: 1.4, min: 0.5, max: 3.0, description: tonic drive}
  w_exc: 0.41          # RG -> its interneuron
  w_inh: 2.2           # interneuron -| the other RG

populations:
  RG-F: {model: markin_rg, role: RG, init: {V: -50 mV, h: 0.5}}
  RG-E: {model: markin_rg, role: RG, init: {V: -60 mV, h: 0.7}}
  In-F: {model: markin_interneuron, role: In}
  In-E: {model: markin_interneuron, role: In}

synapses:
  - RG-F -> In-F: w_exc
  - RG-E -> In-E: w_exc
  - In-F -| RG-E: w_inh
  - In-E -| RG-F: w_inh

drives:
  d:
    signal: d
    targets: {RG-F: 0.08, RG-E: 0.08}

monitors:
  - {populations: all, variables: [V, h, out], every: 1 ms}

simulation: {duration: 5 s, dt: 1 ms, method: rk4, substeps: 2}
