# Habu, Uta & Fukuoka 2019: the 12-neuron two-level CPG per leg, four legs, coupled alpha/beta.
#
# Per leg (circuit `leg`): RG-E, RG-F (rhythm generation, NaP+K); PFsw, PFtd, PFst, PFlo (pattern
# formation, one neuron per phase); Mn1-Mn6 (one per muscle): 12 neurons.  Interneurons: In-F, In-E
# (the RG half-centre inhibits through them), In-sw, In-td, In-st, In-lo (each PF neuron inhibits
# through its own interneuron, exactly the pattern of the paper's Discussion: PFlo -| PFst;
# PFtd -| PFst; PFsw -| PFlo, PFst; PFst -| PFlo, PFsw, PFtd) and Inab-E (gates the Ia stretch
# feedback onto the scapula/hip extensor motoneuron Mn2).
#
# Phase placement (shared reference habu_pf_phases.md): PFsw and PFst follow RG-F and RG-E; PFtd
# and PFlo are also driven by RG-F and RG-E but through a slow membrane (C = C_slow), so they rise
# late in each half-cycle and outlast it until PFst (resp. PFsw) inhibits them: swing -> touchdown
# -> stance -> liftoff.
#
# Motoneurons -> muscles (bodies/cat.yaml): Mn1 proximal flexor (BRC / IP), Mn2 proximal extensor
# (SVT / BFA), Mn3 middle extensor (SSP / VA), Mn4 distal flexor (BRA / TA), Mn5 and Mn6 the two
# bi-articular muscles (BB, TRI / BFP, GA).
#
# Each population says the half-centre side or step phase it is active in (`phase:`; the figures
# colour and order by it): RG-F, In-F, Mn1, Mn4, Mn5 flexor; RG-E, In-E, Inab-E, Mn2, Mn3, Mn6 extensor;
# PFsw, PFtd, PFst, PFlo and their interneurons swing, touchdown, stance, liftoff.
#
# Feedback (off in the suspended stage: w_Ia = w_load = 0): Ia of the proximal extensor, gated by
# leg load, excites Inab-E -> Mn2 (paper eq. 11); leg load inhibits RG-F (paper eq. 13).
#
# Values: the ground stage's, with which the cat walks on flat ground (lateral-sequence walk,
# 0.55 m/s, 0.55 s cycle; docs/results/walking.md, "The walking cat"; found by
# `neurodsl tune tunes/habu_walk_gated.yaml`).  Other stages and gaits as variable files beside this
# one (`neurodsl run ... --variables FILE`): habu2019_cat.suspended.yaml (the paper's first stage,
# stepping in the air), habu2019_cat.catlike.yaml (a walk with the cat's 0.62 s cycle, less robust),
# habu2019_cat.bound.yaml (a bound), habu2019_cat.walk.yaml (a slow walk).
neurodsl: 1
name: habu2019_cat
include: [interlimb/alpha_beta.yaml]   # the interlimb coupling alpha/beta (swappable: networks/interlimb/)
description: >-
  Habu et al. (2019) four-leg two-level CPG (12 neurons per leg plus inhibitory interneurons and
  Inab-E), with inter-CPG inhibition alpha (contralateral) and beta (ipsilateral), Ia and leg-load
  feedback, for the 24-muscle cat of bodies/cat.yaml.

variables:
  # descending drive and its gains
  d: {value: 1.9250618895055416, min: 1.0, max: 3.0, description: tonic descending drive (paper d = 2.05)}
  c_rgf: {value: 0.11525726667735599, min: 0.0, max: 0.2}
  c_rge: {value: 0.09468748569397889, min: 0.0, max: 0.2}
  c_pf: {value: 0.15, min: 0.0, max: 0.5}
  # RG half-centre
  tau_rg: {value: 474.83432968494054, min: 100, max: 800, description: RG tau_h max (ms)}
  w_rg_in: {value: 0.517767382742822, min: 0.1, max: 1.0}
  w_in_rg: {value: 1.3585579079683905, min: 0.5, max: 4.0}
  # inter-CPG inhibition (RG-F -> In-F -| RG-F of the neighbours)
  alpha: {value: 0.4072740199120803, min: 0.0, max: 2.0, description: contralateral}
  beta: {value: 0.0007227768051715163, min: 0.0, max: 2.0, description: ipsilateral}
  # PF part (RG -> PF, PF -> In, In -| PF, slow PF membrane)
  pf_rg_sw: {value: 0.7, min: 0.1, max: 2.0}
  pf_rg_td: {value: 0.5, min: 0.1, max: 2.0}
  pf_rg_st: {value: 0.7, min: 0.1, max: 2.0}
  pf_rg_lo: {value: 0.7, min: 0.1, max: 2.0}
  pf_in: {value: 0.4, min: 0.1, max: 1.0}
  pf_lo_st: {value: 1.5, min: 0.0, max: 6.0}
  pf_td_st: {value: 1.0, min: 0.0, max: 6.0}
  pf_sw_lo: {value: 3.0, min: 0.0, max: 6.0}
  pf_sw_st: {value: 3.0, min: 0.0, max: 6.0}
  pf_st_lo: {value: 0.6, min: 0.0, max: 6.0}
  pf_st_sw: {value: 3.0, min: 0.0, max: 6.0}
  pf_st_td: {value: 3.0, min: 0.0, max: 6.0}
  pf_rgin: {value: 2.0, min: 0.0, max: 8.0, description: In-E -| PFsw and In-F -| PFst}
  C_td: {value: 400, min: 20, max: 2000, description: "membrane capacitance of PFtd (pF): slow rise, late in swing"}
  C_lo: {value: 600, min: 20, max: 2000, description: "membrane capacitance of PFlo (pF): slow rise, late in stance"}
  g_nap_slow: {value: 0.0, min: 0.0, max: 3.0, description: NaP conductance of PFtd and PFlo (nS)}
  c_pf_slow: {value: 0.0, min: 0.0, max: 0.5, description: drive gain of PFtd and PFlo}
  # PF -> Mn synergies, fore and hind
  f_sw1: 0.7498680752838095
  f_sw4: 3.8225860400800604
  f_td3: 2.252825202667805
  f_td5: 2.9855664309139813
  f_td6: 2.446431856316938
  f_st2: 3.999996475032918
  f_st3: 3.9777249420432463
  f_st6: 3.9989609428761104
  f_lo2: 2.980311029041049
  f_lo4: 0.8080416869632738
  f_lo5: 0.13862030341774917
  f_lo6: 3.5817858347025275
  h_sw1: 3.51054425217663
  h_sw4: 3.1048447305780122
  h_td3: 3.6999540167172595
  h_td5: 3.158421812174258
  h_td6: 3.372805030337673
  h_st2: 3.3771990353616475
  h_st3: 2.0720345924470234
  h_st6: 0.9836195805833481
  h_lo2: 2.4688958974093738
  h_lo4: 2.7102323998666393
  h_lo5: 3.8678365221152653
  h_lo6: 2.2270653576192645
  # feedback
  w_Ia: {value: 0.3378334049997878, min: 0.0, max: 1.0, description: Ia -> Inab-E (0 in the suspended stage)}
  w_inab: 0.19623892629879428
  w_pfst_inab: 0.3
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
      sw1: f_sw1
      sw4: f_sw4
      td3: f_td3
      td5: f_td5
      td6: f_td6
      st2: f_st2
      st3: f_st3
      st6: f_st6
      lo2: f_lo2
      lo4: f_lo4
      lo5: f_lo5
      lo6: f_lo6
    populations:
      RG-F: {model: markin_rg, role: RG, phase: flexor, parameters: {tau_h_max: tau_rg}, init: {V: vf0, h: hf0}}
      RG-E: {model: markin_rg, role: RG, phase: extensor, parameters: {tau_h_max: tau_rg}, init: {V: ve0, h: he0}}
      In-F: {model: markin_interneuron, role: In, phase: flexor}
      In-E: {model: markin_interneuron, role: In, phase: extensor}
      PFsw: {model: markin_pf, role: PF, phase: swing}
      PFtd: {model: markin_pf, role: PF, phase: touchdown, parameters: {C: C_td, g_NaP: g_nap_slow}}
      PFst: {model: markin_pf, role: PF, phase: stance}
      PFlo: {model: markin_pf, role: PF, phase: liftoff, parameters: {C: C_lo, g_NaP: g_nap_slow}}
      In-sw: {model: markin_interneuron, role: In, phase: swing}
      In-td: {model: markin_interneuron, role: In, phase: touchdown}
      In-st: {model: markin_interneuron, role: In, phase: stance}
      In-lo: {model: markin_interneuron, role: In, phase: liftoff}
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
      # RG -> PF
    - RG-F -> PFsw: pf_rg_sw
    - RG-F -> PFtd: pf_rg_td
    - RG-E -> PFst: pf_rg_st
    - RG-E -> PFlo: pf_rg_lo
    - In-E -| PFsw: pf_rgin
    - In-F -| PFst: pf_rgin
      # PF -> own interneuron, then the paper's inhibition pattern
    - PFsw -> In-sw: pf_in
    - PFtd -> In-td: pf_in
    - PFst -> In-st: pf_in
    - PFlo -> In-lo: pf_in
    - In-lo -| PFst: pf_lo_st
    - In-td -| PFst: pf_td_st
    - In-sw -| PFlo: pf_sw_lo
    - In-sw -| PFst: pf_sw_st
    - In-st -| PFlo: pf_st_lo
    - In-st -| PFsw: pf_st_sw
    - In-st -| PFtd: pf_st_td
      # PF -> Mn synergies
    - PFsw -> Mn1: sw1
    - PFsw -> Mn4: sw4
    - PFtd -> Mn3: td3
    - PFtd -> Mn5: td5
    - PFtd -> Mn6: td6
    - PFst -> Mn2: st2
    - PFst -> Mn3: st3
    - PFst -> Mn6: st6
    - PFlo -> Mn2: lo2
    - PFlo -> Mn4: lo4
    - PFlo -> Mn5: lo5
    - PFlo -> Mn6: lo6
      # Ia gating interneuron onto the proximal extensor
    - PFst -> Inab-E: w_pfst_inab
    - Inab-E -> Mn2: w_inab
    drives:
      d:
        targets: {RG-F: c_rgf, RG-E: c_rge, PFsw: c_pf, PFtd: c_pf_slow, PFst: c_pf, PFlo: c_pf_slow}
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
      sw1: h_sw1
      sw4: h_sw4
      td3: h_td3
      td5: h_td5
      td6: h_td6
      st2: h_st2
      st3: h_st3
      st6: h_st6
      lo2: h_lo2
      lo4: h_lo4
      lo5: h_lo5
      lo6: h_lo6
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
      sw1: h_sw1
      sw4: h_sw4
      td3: h_td3
      td5: h_td5
      td6: h_td6
      st2: h_st2
      st3: h_st3
      st6: h_st6
      lo2: h_lo2
      lo4: h_lo4
      lo5: h_lo5
      lo6: h_lo6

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
