# The classic two-level CPG (Rybak et al. 2006; McCrea & Rybak 2008) per leg on the Nyanko cat:
# one rhythm-generator half-centre (RG-F, RG-E with their interneurons In-F, In-E) and one
# pattern-formation half-centre (PF-F, PF-E), each PF neuron driving its side's motoneurons — the
# flexor synergy Mn1, Mn4, Mn5 and the extensor synergy Mn2, Mn3, Mn6 of the same six-muscle leg as
# networks/habu2019_cat.yaml.  The PF half-centre is the Markin et al. 2010 one
# (networks/markin2010_single_joint.yaml): RG-F -> PF-F, RG-E -> PF-E, In-E -| PF-F, In-F -| PF-E.
#
# Everything but the PF part is the paper's spec: the same RG half-centre, motoneurons and
# Mn -> muscle table, the same Ia (through Inab-E onto Mn2) and load feedback, the same alpha/beta
# inter-leg inhibition, the same body binding.  The comparison of docs/results/comparison.md tunes each
# topology alike from the same start; the values here are that start (the paper's spec's shared
# values, the Markin 2010 PF weights, synergy weights of 2).
#
# Populations by side (`phase:`): RG-F, In-F, PF-F, Mn1, Mn4, Mn5 flexor; RG-E, In-E, PF-E, Inab-E,
# Mn2, Mn3, Mn6 extensor.
neurodsl: 1
name: rybak2006_cat
include: [interlimb/alpha_beta.yaml]   # the interlimb coupling alpha/beta (swappable: networks/interlimb/)
description: >-
  The classic two-level CPG (Rybak et al. 2006): per leg one RG half-centre and one PF half-centre
  (PF-F, PF-E) driving the flexor and extensor synergies of six motoneurons, on the paper's cat
  with its feedback, inter-leg coupling and muscle table.
variables:
  # descending drive and its gains
  d: {value: 1.9250618895055416, min: 1.0, max: 3.0, description: tonic descending drive (paper d = 2.05)}
  c_rgf: {value: 0.11525726667735599, min: 0.0, max: 0.2}
  c_rge: {value: 0.09468748569397889, min: 0.0, max: 0.2}
  c_pf: {value: 0.4, min: 0.0, max: 1.0}
  # RG half-centre
  tau_rg: {value: 474.83432968494054, min: 100, max: 800, description: RG tau_h max (ms)}
  w_rg_in: {value: 0.517767382742822, min: 0.1, max: 1.0}
  w_in_rg: {value: 1.3585579079683905, min: 0.5, max: 4.0}
  # inter-CPG inhibition (RG-F -> In-F -| RG-F of the neighbours)
  alpha: {value: 0.4072740199120803, min: 0.0, max: 2.0, description: contralateral}
  beta: {value: 0.0007227768051715163, min: 0.0, max: 2.0, description: ipsilateral}
  # PF half-centre (Markin et al. 2010: RG -> PF, In -| PF)
  w_rg_pf: {value: 0.7, min: 0.1, max: 2.0}
  w_in_pf: {value: 6.6, min: 0.0, max: 10.0}
  # PF -> Mn synergies, fore and hind: PF-F -> Mn1, Mn4, Mn5; PF-E -> Mn2, Mn3, Mn6
  f_F1: {value: 2.0, min: 0.0, max: 4.0}
  f_F4: {value: 2.0, min: 0.0, max: 4.0}
  f_F5: {value: 2.0, min: 0.0, max: 4.0}
  f_E2: {value: 2.0, min: 0.0, max: 4.0}
  f_E3: {value: 2.0, min: 0.0, max: 4.0}
  f_E6: {value: 2.0, min: 0.0, max: 4.0}
  h_F1: {value: 2.0, min: 0.0, max: 4.0}
  h_F4: {value: 2.0, min: 0.0, max: 4.0}
  h_F5: {value: 2.0, min: 0.0, max: 4.0}
  h_E2: {value: 2.0, min: 0.0, max: 4.0}
  h_E3: {value: 2.0, min: 0.0, max: 4.0}
  h_E6: {value: 2.0, min: 0.0, max: 4.0}
  # feedback
  w_Ia: {value: 0.3378334049997878, min: 0.0, max: 1.0, description: Ia -> Inab-E (0 in the suspended stage)}
  w_inab: 0.19623892629879428
  w_pfe_inab: 0.35
  w_load: {value: 0.3470150463032991, min: 0.0, max: 5.0, description: leg load -| RG-F per body weight}
  F_load_th: {value: 2.0, description: leg load above which Ia passes (N)}
  # muscles: passive element (paper eq. 4) and output gain (eq. 1)
  k_stiff: {value: 1.0, min: 0.0, max: 4.0, description: "scales every muscle's passive stiffness (k_stiff = k_stiff x ks_<muscle>; the paper's k_stiff 'in each muscle')"}
  l_eq: {value: 1.0, min: 0.7, max: 1.3, description: "scales every muscle's passive equilibrium length (l_eq = l_eq x leq_<muscle>)"}
  lam: {value: 1.0, min: 0.3, max: 2.0, description: "scales every muscle's output gain (lambda = lam x lam_<muscle>; the paper's lambda 'in each muscle')"}
  k1: {value: 0.029948162769520805, min: 0.005, max: 0.1, description: "width of the passive element's knee (l/L_opt), all muscles"}
  # per muscle: passive stiffness ks_, equilibrium length leq_ and output gain lam_ (the scales above multiply them)
  ks_BRC: {value: 0.20742503511902563, min: 0.0, max: 0.5}
  leq_BRC: {value: 0.9088427837848614, min: 0.7, max: 1.3}
  ks_SVT: {value: 0.22869083965722267, min: 0.0, max: 0.5}
  leq_SVT: {value: 1.2945735420485263, min: 0.7, max: 1.3}
  ks_SSP: {value: 0.15251122655486019, min: 0.0, max: 0.5}
  leq_SSP: {value: 0.7001217004941473, min: 0.7, max: 1.3}
  ks_BRA: {value: 0.277741726056104, min: 0.0, max: 0.5}
  leq_BRA: {value: 0.864835168631753, min: 0.7, max: 1.3}
  ks_BB: {value: 0.428352225018299, min: 0.0, max: 0.5}
  leq_BB: {value: 0.7471379710838365, min: 0.7, max: 1.3}
  ks_TRI: {value: 0.2790259045750551, min: 0.0, max: 0.5}
  leq_TRI: {value: 0.7631531203250199, min: 0.7, max: 1.3}
  ks_IP: {value: 0.37172236300338884, min: 0.0, max: 0.5}
  leq_IP: {value: 0.8896184378251786, min: 0.7, max: 1.3}
  ks_BFA: {value: 0.29187699775737624, min: 0.0, max: 0.5}
  leq_BFA: {value: 0.7100726541698802, min: 0.7, max: 1.3}
  ks_VA: {value: 0.31097278663554695, min: 0.0, max: 0.5}
  leq_VA: {value: 0.7145780235761423, min: 0.7, max: 1.3}
  ks_TA: {value: 0.0013269642220089806, min: 0.0, max: 0.5}
  leq_TA: {value: 0.9085034228793212, min: 0.7, max: 1.3}
  ks_BFP: {value: 0.4406929003740653, min: 0.0, max: 0.5}
  leq_BFP: {value: 0.9267988204771043, min: 0.7, max: 1.3}
  ks_GA: {value: 0.29053849652882435, min: 0.0, max: 0.5}
  leq_GA: {value: 0.7392217506874041, min: 0.7, max: 1.3}

  # per muscle output gain lambda (paper eq. 1; default: the common value above)
  lam_BRC: {value: 1.7401235713325023, min: 0.3, max: 3.0}
  lam_SVT: {value: 2.2082847192539665, min: 0.3, max: 3.0}
  lam_SSP: {value: 1.7832324622728652, min: 0.3, max: 3.0}
  lam_BRA: {value: 1.8149763650143942, min: 0.3, max: 3.0}
  lam_BB: {value: 1.8209852200344763, min: 0.3, max: 3.0}
  lam_TRI: {value: 1.4480691397048344, min: 0.3, max: 3.0}
  lam_IP: {value: 2.848485576417739, min: 0.3, max: 3.0}
  lam_BFA: {value: 2.4505024029112707, min: 0.3, max: 3.0}
  lam_VA: {value: 1.1166989167091896, min: 0.3, max: 3.0}
  lam_TA: {value: 1.5401041288746664, min: 0.3, max: 3.0}
  lam_BFP: {value: 2.363101032879158, min: 0.3, max: 3.0}
  lam_GA: {value: 0.730093009498185, min: 0.3, max: 3.0}

circuits:
  leg:
    parameters:
      leg: LF
      vf0: -50 mV
      hf0: 0.5
      ve0: -60 mV
      he0: 0.7
      m1: BRC
      m2: SVT
      m3: SSP
      m4: BRA
      m5: BB
      m6: TRI
      F1: f_F1
      F4: f_F4
      F5: f_F5
      E2: f_E2
      E3: f_E3
      E6: f_E6
    populations:
      RG-F: {model: markin_rg, role: RG, phase: flexor, parameters: {tau_h_max: tau_rg}, init: {V: vf0, h: hf0}}
      RG-E: {model: markin_rg, role: RG, phase: extensor, parameters: {tau_h_max: tau_rg}, init: {V: ve0, h: he0}}
      In-F: {model: markin_interneuron, role: In, phase: flexor}
      In-E: {model: markin_interneuron, role: In, phase: extensor}
      PF-F: {model: markin_pf, role: PF, phase: flexor}
      PF-E: {model: markin_pf, role: PF, phase: extensor}
      Inab-E: {model: markin_interneuron, role: In, phase: extensor}
      Mn1: {model: markin_mn, role: Mn, phase: flexor}
      Mn2: {model: markin_mn, role: Mn, phase: extensor}
      Mn3: {model: markin_mn, role: Mn, phase: extensor}
      Mn4: {model: markin_mn, role: Mn, phase: flexor}
      Mn5: {model: markin_mn, role: Mn, phase: flexor}
      Mn6: {model: markin_mn, role: Mn, phase: extensor}
    synapses:
      # RG half-centre through interneurons
    - RG-F -> In-F: w_rg_in
    - RG-E -> In-E: w_rg_in
    - In-F -| RG-E: w_in_rg
    - In-E -| RG-F: w_in_rg
      # RG -> PF half-centre, RG interneurons -| the opposite PF neuron
    - RG-F -> PF-F: w_rg_pf
    - RG-E -> PF-E: w_rg_pf
    - In-E -| PF-F: w_in_pf
    - In-F -| PF-E: w_in_pf
      # PF -> Mn synergies
    - PF-F -> Mn1: F1
    - PF-F -> Mn4: F4
    - PF-F -> Mn5: F5
    - PF-E -> Mn2: E2
    - PF-E -> Mn3: E3
    - PF-E -> Mn6: E6
      # Ia gating interneuron onto the proximal extensor
    - PF-E -> Inab-E: w_pfe_inab
    - Inab-E -> Mn2: w_inab
    drives:
      d:
        targets: {RG-F: c_rgf, RG-E: c_rge, PF-F: c_pf, PF-E: c_pf}
    feedback:
      Ia:
        description: Ia of the proximal extensor (Prochazka form, normalised length), only while loaded (paper eq. 11)
        inputs:
          l: {sensor: "${leg}.${m2}.lnorm"}
          v: {sensor: "${leg}.${m2}.velocity", unit: m/s}
          load: {sensor: "${leg}.foot.load", unit: N}
        parameters: {k_v: 6.2, k_d: 2.0, l_th: 0.88, L0: 0.06 m, F_th: F_load_th}
        transform: "max(0, k_v * sign(v) * abs(v / L0 * 1000) ** 0.6 / 100 + k_d * max(l - l_th, 0)) * heaviside(load - F_th)"
        targets: {Inab-E: w_Ia}
      load:
        description: leg load inhibits RG-F, normalised by body weight (paper eq. 13)
        inputs:
          load: {sensor: "${leg}.foot.load", unit: N}
        parameters: {W: 58.84 N}
        transform: "max(load, 0) / W"
        targets: {RG-F: w_load}
        type: inhibitory
    motors:
      Mn1: "${leg}.${m1}"
      Mn2: "${leg}.${m2}"
      Mn3: "${leg}.${m3}"
      Mn4: "${leg}.${m4}"
      Mn5: "${leg}.${m5}"
      Mn6: "${leg}.${m6}"

instances:
  LF:
    circuit: leg
    parameters: {leg: LF}
  RF:
    circuit: leg
    parameters: {leg: RF, vf0: -60 mV, hf0: 0.7, ve0: -50 mV, he0: 0.5}
  LH:
    circuit: leg
    parameters:
      leg: LH
      vf0: -60 mV
      hf0: 0.7
      ve0: -50 mV
      he0: 0.5
      m1: IP
      m2: BFA
      m3: VA
      m4: TA
      m5: BFP
      m6: GA
      F1: h_F1
      F4: h_F4
      F5: h_F5
      E2: h_E2
      E3: h_E3
      E6: h_E6
  RH:
    circuit: leg
    parameters:
      leg: RH
      m1: IP
      m2: BFA
      m3: VA
      m4: TA
      m5: BFP
      m6: GA
      F1: h_F1
      F4: h_F4
      F5: h_F5
      E2: h_E2
      E3: h_E3
      E6: h_E6

drives:
  d: {signal: d}


body:
  spec: ../bodies/cat.yaml
  muscle_model: {k1: k1}
  muscles:
    "*.BRC": {k_stiff: k_stiff * ks_BRC, l_eq: l_eq * leq_BRC, lambda: lam * lam_BRC}
    "*.SVT": {k_stiff: k_stiff * ks_SVT, l_eq: l_eq * leq_SVT, lambda: lam * lam_SVT}
    "*.SSP": {k_stiff: k_stiff * ks_SSP, l_eq: l_eq * leq_SSP, lambda: lam * lam_SSP}
    "*.BRA": {k_stiff: k_stiff * ks_BRA, l_eq: l_eq * leq_BRA, lambda: lam * lam_BRA}
    "*.BB": {k_stiff: k_stiff * ks_BB, l_eq: l_eq * leq_BB, lambda: lam * lam_BB}
    "*.TRI": {k_stiff: k_stiff * ks_TRI, l_eq: l_eq * leq_TRI, lambda: lam * lam_TRI}
    "*.IP": {k_stiff: k_stiff * ks_IP, l_eq: l_eq * leq_IP, lambda: lam * lam_IP}
    "*.BFA": {k_stiff: k_stiff * ks_BFA, l_eq: l_eq * leq_BFA, lambda: lam * lam_BFA}
    "*.VA": {k_stiff: k_stiff * ks_VA, l_eq: l_eq * leq_VA, lambda: lam * lam_VA}
    "*.TA": {k_stiff: k_stiff * ks_TA, l_eq: l_eq * leq_TA, lambda: lam * lam_TA}
    "*.BFP": {k_stiff: k_stiff * ks_BFP, l_eq: l_eq * leq_BFP, lambda: lam * lam_BFP}
    "*.GA": {k_stiff: k_stiff * ks_GA, l_eq: l_eq * leq_GA, lambda: lam * lam_GA}

monitors:
- {populations: all, variables: [V], every: 1 ms}

# exponential midpoint (2nd order) at 0.5 ms: stable with the large conductances that load feedback
# can produce (RK4 at 1 ms is not), 4 right-hand-side evaluations per physics step like RK4
simulation: {duration: 10 s, dt: 1 ms, method: exp_midpoint, substeps: 2}
