# Nyanko: a 6.0 kg muscle-driven cat (Habu, Uta & Fukuoka 2019), rebuilt for MuJoCo.
#
# Frame: x forward, y left, z up; torso origin midway between the hip joints.  Every joint is a hinge
# about +y; angle 0 is the standing posture set by the segments' `pitch` (angle from straight down,
# + = distal end forward).  A positive angle turns the distal segment backwards; `extension_sign`
# says whether that extends (+1) or flexes (-1) the joint.
#
# Segment lengths are the Prilutsky-lab "GenericCat" (3.2 kg) values, multiplied by length_scale =
# (6.0/3.2)^(1/3) = 1.233 (geometric similarity); masses are GenericCat x 1.875 (= 6.0/3.2); the
# torso (head + trunk + tail, one rigid body) takes the rest of the 6.0 kg.  Muscle forces are
# NSM TheCat-v7 / Rahmati-Prilutsky values x 1.52 (= 1.875^(2/3), force ~ cross-section), then
# balanced so that equal co-activation of a leg's muscles holds the standing posture (docs/reference/body.md).
# Muscle L_opt is the path length in the standing posture divided by l_stand (see docs/reference/body.md).
name: nyanko
description: >
  Habu et al. 2019 'Nyanko' cat: head, torso and tail one rigid body; four legs with three pitch
  joints (fore: scapula, shoulder, elbow; hind: hip, knee, ankle), six Brown-type muscles per leg
  (two bi-articular), sphere feet.
total_mass: 6.0 kg
length_scale: 1.233

physics:
  timestep: 1 ms
  integrator: implicitfast
  gravity: 9.81
  iterations: 20

muscle_model:          # Brown, Scott & Loeb 1996, feline soleus (equations.md §4.1)
  beta: 2.30
  omega: 1.26
  rho: 1.62
  V_max: -7.39         # L_opt/s
  c_v0: -3.21
  c_v1: 4.17
  b_v: 0.62
  a_v0: -3.12
  a_v1: 4.21
  a_v2: -2.67
  k1: 0.01             # width of F_P's knee (l/L_opt)
  tau_act: 0 ms        # 0: activation = excitation (Markin 2010, Habu)
  tau_deact: 0 ms

torso:
  height: 0.3011 m     # torso origin above ground in the standing posture (feet just touching)
  geoms:
    - {name: trunk, type: capsule, fromto: [-0.17, 0, 0.025, 0.17, 0, 0.03], size: [0.06], mass: 3.5626 kg}
    - {name: head, type: sphere, pos: [0.27, 0, 0.085], size: [0.045], mass: 0.60 kg}
    - {name: tail, type: capsule, fromto: [-0.22, 0, 0.04, -0.46, 0, -0.03], size: [0.012], mass: 0.20 kg}

legs:
  fore:
    attach: [0.15, 0.09, 0.0113]       # scapula rotation centre (dorsal border), torso frame; y: see docs/reference/body.md, "Track width"
    segments:
      - {name: scapula, joint: scapula, length: 57.7 mm, mass: 0.1183 kg, radius: 9 mm,
         pitch: 40 deg, range: [-25 deg, 35 deg], extension_sign: 1}
      - {name: humerus, joint: shoulder, length: 92.8 mm, mass: 0.1519 kg, radius: 8 mm,
         pitch: -30 deg, range: [-30 deg, 35 deg], extension_sign: -1}
      - {name: forearm, joint: elbow, length: 120.8 mm, mass: 0.1010 kg, radius: 7 mm,   # radius/ulna + carpals
         pitch: 10 deg, range: [-60 deg, 15 deg], extension_sign: 1}
    foot: {radius: 12 mm, mass: 0.005 kg, friction: 0.9}
    sites:
      neck:        {segment: torso, at: [0.09, 0.01]}
      thorax:      {segment: torso, at: [-0.09, -0.03]}
      scap_ant:    {segment: scapula, along: 0.35, out: 12 mm}
      scap_post:   {segment: scapula, along: 0.35, out: -12 mm}
      supraspin:   {segment: scapula, along: 0.30, out: 20 mm}
      supraglen:   {segment: scapula, along: 0.95, out: 15 mm}
      infraglen:   {segment: scapula, along: 0.80, out: -12 mm}
      greater_tub: {segment: humerus, along: 0.00, out: 25 mm}
      bicip_groove: {segment: humerus, along: 0.12, out: 16 mm}
      hum_ant:     {segment: humerus, along: 0.45, out: 10 mm}
      radial_tub:  {segment: forearm, along: 0.10, out: 9 mm}
      ulna_ant:    {segment: forearm, along: 0.14, out: 10 mm}
      olecranon:   {segment: forearm, along: -0.16, out: -10 mm}
    muscles:
      - {name: BRC, description: "brachiocephalicus-like scapula flexor (protractor)",
         path: [neck, scap_ant], acts: {scapula: flex},
         F_max: 178 N, L_opt: 75.8 mm, k_stiff: 0.2, l_eq: 0.90}
      - {name: SVT, description: "serratus-ventralis/trapezius-like scapula extensor (retractor)",
         path: [thorax, scap_post], acts: {scapula: extend},
         F_max: 140 N, L_opt: 107.6 mm, k_stiff: 0.2, l_eq: 0.90}
      - {name: SSP, description: "supraspinatus-like shoulder extensor",
         path: [supraspin, greater_tub], acts: {shoulder: extend},
         F_max: 289 N, L_opt: 82.4 mm, k_stiff: 0.2, l_eq: 0.90}
      - {name: BRA, description: "brachialis-like elbow flexor",
         path: [hum_ant, ulna_ant], acts: {elbow: flex},
         F_max: 94 N, L_opt: 81.5 mm, k_stiff: 0.2, l_eq: 0.90}
      - {name: BB, description: "biceps-brachii-like bi-articular shoulder extensor / elbow flexor",
         path: [supraglen, bicip_groove, radial_tub], acts: {shoulder: extend, elbow: flex},
         F_max: 86 N, L_opt: 154.1 mm, k_stiff: 0.2, l_eq: 0.90}
      - {name: TRI, description: "triceps-long-head-like bi-articular shoulder flexor / elbow extensor",
         path: [infraglen, olecranon], acts: {shoulder: flex, elbow: extend},
         F_max: 182 N, L_opt: 107.0 mm, k_stiff: 0.2, l_eq: 0.90}

  hind:
    attach: [-0.15, 0.09, 0.0]         # hip joint, torso frame; y: see docs/reference/body.md, "Track width"
    segments:
      - {name: thigh, joint: hip, length: 96.9 mm, mass: 0.2775 kg, radius: 11 mm,
         pitch: 30 deg, range: [-30 deg, 40 deg], extension_sign: 1}
      - {name: shank, joint: knee, length: 102.0 mm, mass: 0.1176 kg, radius: 8 mm,
         pitch: -30 deg, range: [-40 deg, 40 deg], extension_sign: -1}
      - {name: foot, joint: ankle, length: 68.6 mm, mass: 0.0524 kg, radius: 6 mm,        # tarsals/metatarsals (+ digit mass)
         pitch: 25 deg, range: [-45 deg, 35 deg], extension_sign: 1}
    foot: {radius: 12 mm, mass: 0.005 kg, friction: 0.9}
    sites:
      lumbar:      {segment: torso, at: [0.06, 0.02]}
      ischium:     {segment: torso, at: [-0.04, 0.0]}
      ischial_tub: {segment: torso, at: [-0.03, -0.015]}
      lesser_troc: {segment: thigh, along: 0.15, out: 12 mm}
      thigh_post:  {segment: thigh, along: 0.25, out: -12 mm}
      thigh_ant:   {segment: thigh, along: 0.30, out: 12 mm}
      patella:     {segment: thigh, along: 1.00, out: 20 mm}
      condyle_post: {segment: thigh, along: 0.90, out: -12 mm}
      tibial_tub:  {segment: shank, along: 0.12, out: 14 mm}
      shank_post:  {segment: shank, along: 0.15, out: -10 mm}
      shank_ant:   {segment: shank, along: 0.20, out: 10 mm}
      tarsal_dors: {segment: foot, along: 0.30, out: 8 mm}
      calcaneus:   {segment: foot, along: -0.30, out: -10 mm}
    muscles:
      - {name: IP, description: "iliopsoas-like hip flexor",
         path: [lumbar, lesser_troc], acts: {hip: flex},
         F_max: 91 N, L_opt: 55.8 mm, k_stiff: 0.2, l_eq: 0.90}
      - {name: BFA, description: "biceps-femoris-anterior-like hip extensor",
         path: [ischium, thigh_post], acts: {hip: extend},
         F_max: 70 N, L_opt: 60.9 mm, k_stiff: 0.2, l_eq: 0.90}
      - {name: VA, description: "vastus-like knee extensor",
         path: [thigh_ant, patella, tibial_tub], acts: {knee: extend},
         F_max: 372 N, L_opt: 129.6 mm, k_stiff: 0.2, l_eq: 0.90}
      - {name: TA, description: "tibialis-anterior-like ankle flexor",
         path: [shank_ant, tarsal_dors], acts: {ankle: flex},
         F_max: 114 N, L_opt: 121.9 mm, k_stiff: 0.2, l_eq: 0.90}
      - {name: BFP, description: "biceps-femoris-posterior-like bi-articular hip extensor / knee flexor",
         path: [ischial_tub, shank_post], acts: {hip: extend, knee: flex},
         F_max: 38 N, L_opt: 136.5 mm, k_stiff: 0.2, l_eq: 0.90}
      - {name: GA, description: "gastrocnemius-like bi-articular knee flexor / ankle extensor",
         path: [condyle_post, calcaneus], acts: {knee: flex, ankle: extend},
         F_max: 162 N, L_opt: 128.3 mm, k_stiff: 0.2, l_eq: 0.90}
