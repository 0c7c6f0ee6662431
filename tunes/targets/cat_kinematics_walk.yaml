# Walking-cat kinematics and gait timing targets for the neurodsl cat (pitch joints only).
# Read with docs/reference/cat_data.md.  The YAML is the record.
neurodsl_target: 1
kind: kinematics
name: cat_kinematics_walk
description: >
  Joint-angle ranges over a stride, timing of swing flexion and early-stance yield (Philippson phases
  F, E1, E2, E3), duty factor, stride length and period of intact cats walking at about 0.64 m/s (inside the
  paper's 0.55-0.72 m/s).  Hind values come from one recorded cycle (one cat), fore values from the mean
  overground cycle of 7 cats; both computed by us from the numeric data the sources released.  Compare
  RANGES and phases, not absolute angles: the sources' zero angles differ from the model's.
confidence_levels:
  data_file: "computed by us from numeric data the source released (not digitised)"
  abstract: "stated in the source's abstract"
  secondary: "stated by a secondary summary; primary paper not identified"
  inferred: "our inference from the data, no source states it"
phase_convention: "cycle_start: touchdown (phase 0 = paw contact of the same leg); fractions of the cycle, rounded to 0.01"
legs:
  hind:
    cycle_start: touchdown
    speed_m_s: 0.64            # 0.437 m hip displacement / 0.683 s (hip_x.tsv: -0.3834 -> 0.0534 m)
    period_s: 0.683
    stance_fraction: 0.66      # 0.6585 (INPUT_PROVENANCE.json "DF")
    liftoff_phase: 0.66
    stride_length_m: 0.437
    n_cycles: 1
    n_cats: 1
    locomotion: "level walkway, intact cat 'Stella', right hindlimb, trial Ted_046"
    source: catfullbody
    where: "Data/Experimental_Reference_Data/Joint_Kinematics/joint_q.tsv (RH_measured_* columns, 101 samples, source phase 0 = lift-off, touchdown at 0.3415), hip_x.tsv, INPUT_PROVENANCE.json"
    confidence: data_file
    angle_convention: "source 'native' joint coordinates in radians, converted to degrees; ranges only. From the cycle's shape (inferred): hip more negative = more extended; knee more negative = more flexed; ankle larger = more flexed (dorsiflexed)"
    joint_range_deg: {hip: 44.6, knee: 48.8, ankle: 49.1}
    swing_flexion_from_liftoff_deg: {knee: 32.9, ankle: 39.1}   # value at lift-off -> maximum flexion in swing
    events:                     # phase of the event (touchdown = 0)
      hip_max_extension: 0.62   # hip starts flexing just before lift-off
      hip_max_flexion: 0.94     # hip starts extending late in swing (E1)
      knee_max_flexion: 0.84    # end of F
      ankle_max_flexion: 0.86
      knee_max_extension_stance: 0.52   # knee flexes again from here to lift-off
      ankle_max_extension_stance: 0.58  # ankle flexes again from here to lift-off
    yield_E2:
      knee: {start: 0.07, end: 0.17, magnitude_deg: 3.5, note: "knee keeps extending for 0.07 cycle after touchdown, then flexes"}
      ankle: {start: 0.06, end: 0.19, magnitude_deg: 4.9}
    philippson_fraction:        # fractions of the cycle; F = lift-off -> max flexion, E1 = -> touchdown, E2 = touchdown -> end of yield, E3 = -> lift-off
      by_knee: {F: 0.18, E1: 0.16, E2: 0.17, E3: 0.49}
      by_ankle: {F: 0.20, E1: 0.14, E2: 0.19, E3: 0.47}
    secondary:
      speed_m_s: 0.73           # 0.73 +/- 0.08 m/s, overground, 3-D motion capture
      joint_range_deg: {hip: [45, 47], knee: [37, 37], ankle: [24, 30]}
      source: grokipedia_hindkin
      where: "summary page (sagittal ROM of hip, stifle, tarsus)"
      confidence: secondary
  fore:
    cycle_start: touchdown
    speed_m_s: 0.64            # inferred: shoulder x displacement 0.438 m per cycle / 0.688 s (xSho -0.274 -> 0.163 m, assumed lab frame)
    speed_confidence: inferred
    period_s: 0.688
    stance_fraction: 0.64      # 0.6368 (GenericCat DutyFactor.Average)
    liftoff_phase: 0.64
    stride_length_m: 0.438     # inferred, as speed
    n_cats: 7
    locomotion: "overground walkway, 7 intact cats, mean 'GenericCat' cycle (source NumberOfCycles.Average = 16.9)"
    per_cat:                   # from the elbow-angle records: period_s, stance_fraction
      blue: [0.684, 0.623]
      inna: [0.736, 0.653]
      karina: [0.611, 0.641]
      maza: [0.592, 0.627]
      ryazan: [0.859, 0.639]
      sveta: [0.620, 0.646]
      tula: [0.800, 0.604]
    source: rahmati2024
    where: "smarahmati/CatForelimbNeuromechanics, Codes/A) Muscle length and moment arm/A2 - Computation of muscle length and moment arm/MotionData.mat -> MotionData.GenericCat (Angles.*.Total, CycleTime, DutyFactor, Coordinates.xSho); source cycle starts at lift-off"
    confidence: data_file
    angle_convention: "source angles in degrees between adjacent segments (elbow 180 = straight); scapula = source 'AngScap' orientation angle; ranges only"
    joint_range_deg: {scapula: 35.1, shoulder: 37.5, elbow: 67.4, wrist: 68.4}
    joint_extremes_deg:
      scapula: [96.0, 131.2]
      shoulder: [86.8, 124.3]
      elbow: [78.5, 146.0]
    events:
      elbow_max_flexion: 0.79   # mid-swing
      elbow_max_extension: 0.58 # late stance; elbow flexes from here to lift-off
      shoulder_min: 0.72        # early swing
      shoulder_max: 0.97        # just before touchdown
      scapula_min: 0.59         # late stance
      scapula_max: 0.99         # at touchdown
    yield_E2:
      elbow: {start: 0.02, end: 0.14, magnitude_deg: 2.8}
paw_clearance_mm:
  hind: null
  fore: null
  why: "no paw/toe trajectory in the files read (GenericCat holds shoulder coordinates only; the hind trial gives joint angles whose segment geometry was not checked). Klishko et al. 2014 (abstract) report that the paw's vertical position is stabilised through swing, without a value."
speed_dependence:
  data_points:                 # speed_m_s, period_s, stance_fraction, stride_length_m
    - {leg: hind, speed_m_s: 0.64, period_s: 0.683, stance_fraction: 0.66, stride_length_m: 0.437, mode: overground, source: catfullbody, confidence: data_file}
    - {leg: fore, speed_m_s: 0.64, period_s: 0.688, stance_fraction: 0.64, stride_length_m: 0.438, mode: overground, source: rahmati2024, confidence: "data_file (speed, stride: inferred)"}
    - {leg: hind, speed_m_s: [0.5, 0.6], period_s: 0.766, period_sd_s: 0.030, stance_fraction: 0.70, stride_length_m: [0.38, 0.46], mode: treadmill, source: trank1996, confidence: "abstract (stride: inferred = speed x period)"}
    - {leg: both, speed_m_s: [0.55, 0.72], period_s: 0.64, mode: "cats at about Nyanko's speed, as the paper states (its Fig. 10); Nyanko's own cycle 0.46 s", source: habu2019, confidence: "paper text"}
  regressions:
    period_vs_speed: null
    stance_vs_speed: null
    stride_vs_speed: null
    why: "Goslow et al. 1973, Halbertsma 1983, Wetzel & Stuart and Grillner 1975 regressions could not be read here; no coefficient is given rather than one recalled"
  qualitative:
    - {statement: "stance duration changes more than swing duration for a given change in cycle duration (treadmill, intact cats; phase dominance becomes co-varying at faster speeds)", source: frigon_phase, confidence: abstract}
    - {statement: "support (stance) duration decreases markedly with treadmill speed, swing much less (spinal kittens, pattern like intact cats)", source: forssberg1980, confidence: abstract}
    - {statement: "hip and knee angular excursions in swing are similar for walking and trotting (0.35-3.5 m/s, treadmill)", source: wisleder1990, confidence: abstract}
sources:
  catfullbody: "Rahmati SM. Cat Full-Body Neuromechanics: fixed-excitation forward dynamics, v1.1.0 (software and reference data), GitHub smarahmati/Cat-FullBody-Neuromechanics, commit dbcf07f6392c979cb5a584a06ea78568a2ac4413 (trial Ted_046, Prilutsky laboratory; no paper reporting this trial identified)."
  rahmati2024: "Rahmati SM, Klishko AN, Martin RS, Bunderson NE, Meslie JA, Nichols TR, Rybak IA, Frigon A, Burkholder TJ, Prilutsky BI (2024) Role of forelimb morphology in muscle sensorimotor functions during locomotion in the cat. J Physiol, doi:10.1113/JP287448. Data: GitHub smarahmati/CatForelimbNeuromechanics, commit dfa303466c43712df74bbffa518e9cb7ab19688f."
  trank1996: "Trank TV, Chen C, Smith JL (1996) Forms of forward quadrupedal locomotion. I. A comparison of posture, hindlimb kinematics, and motor patterns for normal and crouched walking. J Neurophysiol 76:2316-2326 (abstract: 8 cats, treadmill 0.5-0.6 m/s, cycle 766 +/- 30 ms, swing 30 %, stance 70 %)."
  habu2019: "Habu Y, Uta K, Fukuoka Y (2019) Three-dimensional walking of a simulated muscle-driven quadruped robot with neuromorphic two-level central pattern generators. International Journal of Advanced Robotic Systems (/work/shared/seed/000_019c62b924f2ef8f.txt)."
  grokipedia_hindkin: "'Hindlimb Kinematics in Cats During Walking Gait', grokipedia.com (secondary summary of a 3-D motion-capture study; primary paper not identified)."
  frigon_phase: "'Speed-dependent modulation of phase variations on a step-by-step basis and its impact on the consistency of interlimb coordination during quadrupedal locomotion in intact adult cats' (Frigon laboratory; abstract at discovery.researcher.life; authors/journal not shown there)."
  forssberg1980: "'The locomotion of the low spinal cat. I. Coordination within a hindlimb', Acta Physiol Scand (abstract at scienceopen.com; Forssberg, Grillner & Halbertsma 1980 by our attribution, not checked)."
  wisleder1990: "Wisleder D, Zernicke RF, Smith JL (1990) Speed-related changes in hindlimb intersegmental dynamics during the swing phase of cat locomotion. Exp Brain Res 79:651-660 (abstract)."
not_obtained:
  - {key: goslow1973, ref: "Goslow GE Jr, Reinking RM, Stuart DG (1973) J Morphol 141:1-41", why: "not reachable (joint angles, Philippson phases, speed regressions)"}
  - {key: halbertsma1983, ref: "Halbertsma JM (1983) Acta Physiol Scand Suppl 521", why: "not reachable"}
  - {key: wetzel_stuart, ref: "Wetzel MC, Stuart DG", why: "not reachable"}
  - {key: grillner1975, ref: "Grillner S (1975) Physiol Rev 55:247", why: "not reachable"}
