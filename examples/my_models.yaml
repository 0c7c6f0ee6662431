# A user-defined neuron model in its own file, written in the neurodsl language: no Python.
# Include it from a network (`include: [my_models.yaml]`) and use the models by name.
neurodsl: 1
models:
  adapting:
    description: >-
      Leaky neuron with a slow, voltage-gated adaptation current I_ad = g_ad * a * (V - E_K)
      and a sigmoid output.  A step of excitation gives a burst that fades as a builds up.
    tags: [neuron]
    state:
      V: {init: -60 mV}
      a: {init: 0}
    parameters:
      C: 20 pF
      g_L: 2 nS
      E_L: -60 mV
      E_K: -80 mV
      g_ad: 4 nS
      tau_a: 300 ms
      V_a: -50 mV
      k_a: 4 mV
      gbar_e: 10 nS
      gbar_i: 10 nS
      E_syn_e: -10 mV
      E_syn_i: -70 mV
      V_half: -45 mV
      k_out: 3 mV
    inputs:
      g_e: excitatory
      g_i: inhibitory
    derived:
      a_inf: 1 / (1 + exp(-(V - V_a) / k_a))
      I_L: g_L * (V - E_L)
      I_ad: g_ad * a * (V - E_K)
      I_syn: gbar_e * g_e * (V - E_syn_e) + gbar_i * g_i * (V - E_syn_i)
    equations:
      - dV/dt = -(I_L + I_ad + I_syn) / C
      - da/dt = (a_inf - a) / tau_a
    output: 1 / (1 + exp(-(V - V_half) / k_out))

  adapting_fast:
    description: The same neuron with faster adaptation (tau_a = 100 ms).
    extends: adapting
    parameters: {tau_a: 100 ms}
