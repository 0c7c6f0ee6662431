# The quadruped CPG of Danner, Shevtsova, Frigon & Rybak (2017), "Computational modeling of spinal
# circuits controlling limb coordination and gaits in quadrupeds", eLife 6:e31050 — standalone.
#
# Written from the published model file (SimonDanner/CPGNetworkSimulator, models/Danner-etal-eLife.txt;
# ../shared/reference/danner2017_model.txt): every population, synapse, drive and variable of that file,
# with its numbers.  Four limb circuits (LH, RH, LF, RF) of one circuit `limb`; the forelimbs have
# its optional part `fore` (the two forelimb-only neurons).  Neurons: `danner_nap` (the NaP rhythm
# generators, g_L 4.5 nS, E_L -62.5 mV) and `danner_interneuron` (g_L 2.8 nS, E_L -60 mV); weights are
# conductances in nS, as in the file.  The brainstem drive alpha excites the RG-F half-centres
# (1 nS per unit alpha) and inhibits V0D (7.5), V0V (1.5) and the forelimbs' V0D-diag (7.5); a
# tonic drive of 1 nS excites every RG-E.  `neurodsl sweep` over alpha gives the gaits
# (docs/results/danner.md).
#
# Names: Danner's file -> this network (per limb; L/R and hind/front become the instance):
#   RGF_NaP, RGE_NaP -> RG-F, RG-E       InF, InE -> In-F, In-E
#   V2aV0V -> V2a     V0V -> V0V     InV0V -> In-V0V     V0D -> V0D     V0D2 -> V0D2     V3 -> V3
#   V2aHom -> V2a-hom     V2aV0V_diag -> V2a-diag     V0V_diag -> V0V-diag
#   forelimbs only: InFront -> In-fh     V0D_diag -> V0D-diag
# The variables keep the file's names (RGFtoV0D, V0DtoRGF, ...), so its ablations read the same
# (`--set inV0VtoRGF=0`).  The simulator's Ornstein-Uhlenbeck noise current (sigma 0.005 pA by
# default) is not modelled (docs/results/danner.md says what it changes).
neurodsl: 1
name: danner2017_quadruped
description: >-
  Danner et al. (2017) quadruped CPG: four NaP rhythm generators coupled by commissural (V0D, V0V,
  V3) and long propriospinal neurons, driven by the brainstem drive alpha (56 populations).
metadata:
  source: "Danner SM, Shevtsova NA, Frigon A, Rybak IA (2017) eLife 6:e31050, doi:10.7554/eLife.31050"
  model_file: "SimonDanner/CPGNetworkSimulator models/Danner-etal-eLife.txt"
  # Danner's neuron names are TYPE_SIDE_GIRDLE (InFront_SIDE): read by scripts/danner2017_state.py
  # and by the test that compares this network's equations with the file's
  danner_names:
    types: {RGF_NaP: RG-F, RGE_NaP: RG-E, InF: In-F, InE: In-E, V2aV0V: V2a, V0V: V0V, InV0V: In-V0V,
            V0D: V0D, V0D2: V0D2, V3: V3, V2aHom: V2a-hom, V2aV0V_diag: V2a-diag, V0V_diag: V0V-diag,
            InFront: In-fh, V0D_diag: V0D-diag}
    limbs: {L_hind: LH, R_hind: RH, L_front: LF, R_front: RF, L: LF, R: RF}
variables:
  alpha: {value: 0.3, min: 0.0, max: 1.1, description: brainstem drive (the paper's alpha; 0.02 to 1.05 in its sweep)}
  RGFtoV0D: 7.0
  CINItoRGF: 0.3
  V3toRGF: 0.3
  V0DtoRGF: 0.7
  inV0VtoRGF: 0.7
  V0DtoRGFdiagfh: 0.75
  V0VtoRGFdiagfh: 0.2
  V0VtoRGFdiaghf: 0.65
  V2aHomfh: 0.1
  V2aHomhf: 1.25
  inFH: 0.1
  V0Vlrdrive_off: 0.0
  V0Vfhdrive_off: 0.0
  V0Dfhdrive_off: 0.0
  V3lrdrive_off: 0.0
circuits:
  limb:
    description: >-
      One limb's rhythm generator with its commissural neurons (to the limb ${contra}) and long
      propriospinal neurons (to the homolateral limb ${homo} and the diagonal limb ${diag}).
    parameters:
      contra: null       # the contralateral limb (instance name)
      homo: null         # the homolateral limb of the other girdle
      diag: null         # the diagonal limb
      w_hom: null        # V2a-hom -> homolateral RG-F (V2aHomhf from hind, V2aHomfh from fore)
      w_v0v_diag: null   # V0V-diag -> diagonal RG-F (V0VtoRGFdiaghf from hind, V0VtoRGFdiagfh from fore)
    populations:
      RG-F: {model: danner_nap, role: RG, phase: flexor}
      RG-E: {model: danner_nap, role: RG, phase: extensor}
      In-F: {model: danner_interneuron, role: In, phase: flexor}
      In-E: {model: danner_interneuron, role: In, phase: extensor}
      V2a: {model: danner_interneuron, role: In, phase: flexor}
      V0V: {model: danner_interneuron, role: CIN, phase: flexor}
      In-V0V: {model: danner_interneuron, role: In}
      V0D: {model: danner_interneuron, role: CIN, phase: flexor}
      V0D2: {model: danner_interneuron, role: CIN, phase: extensor}
      V3: {model: danner_interneuron, role: CIN, phase: flexor}
      V2a-hom: {model: danner_interneuron, role: LPN, phase: extensor}
      V2a-diag: {model: danner_interneuron, role: In, phase: flexor}
      V0V-diag: {model: danner_interneuron, role: LPN, phase: flexor}
    synapses:
      # the rhythm generator: flexor and extensor half-centres with their inhibitory interneurons
      - RG-F -> In-F: 4
      - RG-E -> In-E: 4
      - In-F -| RG-E: 10
      - In-E -| RG-F: 0.8
      # commissural pathways to the contralateral limb
      - RG-F -> V0D: RGFtoV0D
      - V0D -| ${contra}.RG-F: V0DtoRGF
      - RG-E -> V0D2: 4
      - V0D2 -| ${contra}.RG-F: CINItoRGF
      - RG-F -> V2a: 10
      - V2a -> V0V: 10
      - V0V -> ${contra}.In-V0V: 6
      - In-V0V -| RG-F: inV0VtoRGF
      - RG-F -> V3: 3.5
      - V3 -> ${contra}.RG-F: V3toRGF
      # long propriospinal pathways to the other girdle
      - RG-E -> V2a-hom: 5
      - V2a-hom -> ${homo}.RG-F: w_hom
      - RG-F -> V2a-diag: 5
      - V2a-diag -> V0V-diag: 9
      - V0V-diag -> ${diag}.RG-F: w_v0v_diag
    drives:
      alpha:
        targets:
          RG-F: 1.0
          V0V: {gain: 1.5, type: inhibitory}
          V0D: {gain: 7.5, type: inhibitory}
      tonic:
        targets:
          RG-E: 1.0
          V3: {gain: V3lrdrive_off, type: inhibitory}
          V0V: {gain: V0Vlrdrive_off, type: inhibitory}
          V0V-diag: {gain: V0Vfhdrive_off, type: inhibitory}
    parts:
      fore:
        description: the forelimbs' neurons onto the hind girdle (fore-to-hind inhibition, diagonal V0D)
        populations:
          In-fh: {model: danner_interneuron, role: In, phase: flexor}
          V0D-diag: {model: danner_interneuron, role: LPN, phase: flexor}
        synapses:
          - RG-F -> In-fh: 7
          - In-fh -| ${homo}.RG-F: inFH
          - RG-F -> V0D-diag: 5
          - V0D-diag -| ${diag}.RG-F: V0DtoRGFdiagfh
        drives:
          alpha:
            targets: {V0D-diag: {gain: 7.5, type: inhibitory}}
          tonic:
            targets: {V0D-diag: {gain: V0Dfhdrive_off, type: inhibitory}}
instances:
  LH: {circuit: limb, parameters: {contra: RH, homo: LF, diag: RF, w_hom: V2aHomhf, w_v0v_diag: V0VtoRGFdiaghf}}
  RH: {circuit: limb, parameters: {contra: LH, homo: RF, diag: LF, w_hom: V2aHomhf, w_v0v_diag: V0VtoRGFdiaghf}}
  LF: {circuit: limb, parts: [fore],
       parameters: {contra: RF, homo: LH, diag: RH, w_hom: V2aHomfh, w_v0v_diag: V0VtoRGFdiagfh}}
  RF: {circuit: limb, parts: [fore],
       parameters: {contra: LF, homo: RH, diag: LH, w_hom: V2aHomfh, w_v0v_diag: V0VtoRGFdiagfh}}
drives:
  alpha: {signal: alpha, description: the brainstem drive}
  tonic: {signal: 1.0, description: constant conductances (1 nS onto RG-E; the file's drive offsets)}
initial:
  file: danner2017_quadruped.state.yaml   # the file's initialConditions
monitors:
  - {populations: all, variables: [out]}
simulation: {duration: 10 s, dt: 1 ms, method: rk4, substeps: 1}
