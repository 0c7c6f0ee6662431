# Target EMG burst timing of walking cats, per muscle of the neurodsl cat body (hind: IP BFA VA TA BFP GA;
# fore: BRC SVT SSP BRA BB TRI).  Read with docs/reference/cat_data.md.  The YAML is the record.
neurodsl_target: 1
kind: motor_pattern
name: cat_emg_walk
description: >
  Onset/offset of EMG bursts of intact adult cats walking at about 0.64 m/s, as fractions of the step cycle
  with phase 0 = paw touchdown of the same leg.  Every number below was computed by us from numeric EMG
  envelopes released with the sources (confidence: data_file); none is digitised from a figure.  The classic
  compilations asked for (Engberg & Lundberg 1969, Rossignol 1996, Yakovenko et al. 2002, Krouchev et al.
  2006, Goslow et al. 1973, Cabelguen et al. 1981) could not be read here (see not_obtained); where a model
  muscle had no recorded counterpart its onset is null and `why` gives the nearest evidence.
method:
  burst_rule: "burst = envelope above 0.2 x its own peak (envelopes are peak-normalised per muscle); onset/offset = crossings of that level, rounded to 0.01 cycle; a burst that spans touchdown has offset < onset"
  amplitude: "peak of the burst / peak of the muscle's envelope (1.0 for the main burst); sources give no cross-muscle amplitude"
  peak: "phase of the envelope maximum inside the burst (same convention)"
confidence_levels:
  data_file: "computed by us from the numeric EMG envelopes the source released (not digitised)"
  table: "read from a table of the source"
  digitised: "read off a figure"
  abstract: "stated in the source's abstract"
  inferred: "our inference, no source states it"
legs:
  hind:
    cycle_start: touchdown          # phase 0 = hind paw contact
    stance_fraction: 0.66           # 0.6585: duty factor of the trial (INPUT_PROVENANCE.json "DF")
    swing_fraction: 0.34
    liftoff_phase: 0.66
    period_s: 0.683
    speed_m_s: 0.64                 # hip displacement over the cycle, 0.437 m / 0.683 s (hip_x.tsv)
    locomotion: "level walkway (source folder '0%' slope), intact cat 'Stella', right hindlimb, trial Ted_046 (2016-06-27), Prilutsky lab"
    n_cycles: 1
    n_cats: 1
    source: catfullbody
    where: "Data/Experimental_Reference_Data/Recorded_EMG/phase_aligned_available_EMG.csv: columns R_* (source phase 0.5-1.0) and L_* (the same trial shifted by half a cycle, phase 0-0.5); source phase 0 = lift-off, touchdown at 0.3415; converted to touchdown = 0"
    muscles:
      IP:
        bursts: [{onset: 0.54, offset: 0.95, amplitude: 1.0, peak_between: [0.63, 0.66]}]
        recorded_as: "iliopsoas (IP)"
        source: catfullbody
        where: "csv R_IP (onset, late stance) and L_IP (offset, late swing); the maximum lies around lift-off, in a part of the file (source phase 0.97-1.0) not read"
        confidence: data_file
      BFA:
        bursts: [{onset: null, offset: null, amplitude: null}]
        recorded_as: null
        why: "no biceps femoris anterior (or other one-joint hip extensor) EMG in the files read; the source's BFA input is an inverse-optimisation estimate, not EMG. Nearest evidence: Rasmussen, Chan & Goslow 1978 (abstract) report that BFA shows a consistent hip-extensor (stance) pattern at all gaits, and that hip flexor-extensor co-activation at the end of stance (E3) is slight in the walk."
        source: rasmussen1978
        where: abstract
        confidence: null
      VA:
        bursts: [{onset: 0.98, offset: 0.59, amplitude: 1.0, peak: 0.46}]
        recorded_as: "vastus lateralis (VL)"
        source: catfullbody
        where: "csv L_VL (onset, just before touchdown) and R_VL (offset, late stance)"
        confidence: data_file
      TA:
        bursts: [{onset: 0.71, offset: 0.09, amplitude: 1.0, peak: 0.97}]
        recorded_as: "tibialis anterior (TA)"
        source: catfullbody
        where: "csv L_TA; active through swing with its peak just before touchdown, ending early in stance"
        confidence: data_file
      BFP:
        bursts:
          - {onset: 0.51, offset: 0.73, amplitude: 1.0, peak: 0.61}    # late stance -> early swing (hip extension + knee flexion at lift-off)
          - {onset: 0.91, offset: 0.03, amplitude: 0.43, peak: 0.97}   # end of swing -> touchdown
        recorded_as: "biceps femoris posterior (BFP)"
        source: catfullbody
        where: "csv R_BFP (burst 1 onset, peak) and L_BFP (burst 1 offset; burst 2)"
        confidence: data_file
      GA:
        bursts: [{onset: 0.91, offset: 0.51, amplitude: 1.0, peak: 0.35}]
        recorded_as: "medial gastrocnemius (MG)"
        source: catfullbody
        where: "csv L_MG (onset, late swing) and R_MG (offset, late stance)"
        confidence: data_file
    other_recorded:
      SO: {note: "soleus also in the file; not evaluated here"}
      SAM:
        bursts: [{onset: 0.39, offset: 0.91, amplitude: 1.0, peak: 0.61}]
        recorded_as: "'SAM' (the source does not expand the abbreviation; its timing - rising through stance, peak at lift-off, active through most of swing - fits sartorius rather than a hip extensor such as semimembranosus anterior)"
        source: catfullbody
        where: "csv R_SAM, L_SAM"
        confidence: data_file
        use: "not mapped to any model muscle"
  fore:
    cycle_start: touchdown          # phase 0 = fore paw contact
    stance_fraction: 0.72           # 0.7193: mean over the 634 EMG cycles of all sheets (row 103 = swing %, mean 28.07 %, SD 4.7 %)
    swing_fraction: 0.28
    liftoff_phase: 0.72
    period_s: null
    period_why: "the EMG workbook gives per-cycle swing % but no cycle durations; the same source's overground kinematics (GenericCat) have 0.688 s and stance 0.637 (cat_kinematics_walk.yaml)"
    speed_m_s: null
    speed_why: "pooled overground and treadmill walking of 16 (treadmill) and 7 (overground) cats (Rahmati et al. 2024, abstract); speeds per cycle not in the file. The overground kinematic cycle corresponds to about 0.64 m/s (inferred)"
    source: rahmati2024
    where: "smarahmati/CatForelimbNeuromechanics, Codes/I) EMGs vs computed activations/ForeLimbMuscles_EMG_Vertical.xlsx: one sheet per muscle, 101 samples per cycle starting at lift-off; each cycle time-warped piecewise (swing, stance) onto the mean swing fraction 0.281, averaged, peak-normalised, rotated to touchdown = 0"
    muscles:
      BRC:
        bursts: [{onset: null, offset: null, amplitude: null}]
        recorded_as: null
        why: "no cleidobrachialis / brachiocephalicus EMG in the files read. Nearest evidence: English's 33-muscle overground study (abstract): forelimb flexors begin just before the flexion epoch F (i.e. just before lift-off) and cease at or just after the onset of E1 (mid-swing). Habu et al. 2019 Fig. 9a (from Cabelguen et al. 1981) could not be read."
        source: english1978
        where: abstract
        confidence: null
      SVT:
        bursts: [{onset: null, offset: null, amplitude: null}]
        recorded_as: null
        why: "no serratus ventralis, trapezius or latissimus dorsi EMG in the files read. Nearest evidence: English (abstract): forelimb extensors begin during E1 (late swing) and cease near the end of E3 (late stance); shoulder-region muscles mainly translate/rotate the scapula."
        source: english1978
        where: abstract
        confidence: null
      SSP:
        bursts: [{onset: 0.95, offset: 0.62, amplitude: 1.0, peak: 0.38}]
        recorded_as: "supraspinatus (SPS)"
        n_cycles: 7
        source: rahmati2024
        where: "sheet SPS"
        confidence: data_file
        note: "only 7 cycles"
      BRA:
        bursts: [{onset: 0.41, offset: 0.04, amplitude: 1.0, peak: 0.68}]
        recorded_as: "brachialis (BR; identified as Brachialis by the source's EMG-activation pairing script)"
        n_cycles: 13
        source: rahmati2024
        where: "sheet BR"
        confidence: data_file
        note: "only 13 cycles; active from mid-stance through swing, which is longer than a pure swing flexor"
      BB:
        bursts: [{onset: 0.69, offset: 0.99, amplitude: 1.0, peak: 0.87}]
        recorded_as: "biceps brachii (BB)"
        n_cycles: 125
        source: rahmati2024
        where: "sheet BB"
        confidence: data_file
      TRI:
        bursts: [{onset: 0.93, offset: 0.46, amplitude: 1.0, peak: 0.01}]
        recorded_as: "triceps brachii long head (TLONG)"
        n_cycles: 232
        source: rahmati2024
        where: "sheet TLONG"
        confidence: data_file
    other_recorded:
      TLAT:
        bursts: [{onset: 0.97, offset: 0.63, amplitude: 1.0, peak: 0.15}]
        recorded_as: "triceps brachii lateral head (one-joint elbow extensor)"
        n_cycles: 131
        source: rahmati2024
        where: "sheet TLAT"
        confidence: data_file
sources:
  catfullbody: "Rahmati SM. Cat Full-Body Neuromechanics: fixed-excitation forward dynamics, v1.1.0 (software and reference data, MIT licence), GitHub smarahmati/Cat-FullBody-Neuromechanics, commit dbcf07f6392c979cb5a584a06ea78568a2ac4413. Recorded EMG/kinematics of trial Ted_046 (cat 'Stella', right hindlimb, intact control) from the Prilutsky laboratory; no paper reporting this trial was identified."
  rahmati2024: "Rahmati SM, Klishko AN, Martin RS, Bunderson NE, Meslie JA, Nichols TR, Rybak IA, Frigon A, Burkholder TJ, Prilutsky BI (2024) Role of forelimb morphology in muscle sensorimotor functions during locomotion in the cat. J Physiol, doi:10.1113/JP287448 (preprint bioRxiv doi:10.1101/2024.07.11.603106). Data and code: GitHub smarahmati/CatForelimbNeuromechanics, commit dfa303466c43712df74bbffa518e9cb7ab19688f."
  rasmussen1978: "Rasmussen S, Chan AK, Goslow GE Jr (1978) The cat step cycle: electromyographic patterns for hindlimb muscles during posture and unrestrained locomotion. J Morphol 155:253-269 (abstract read; volume/pages not checked here)."
  english1978: "English AW (1978) An electromyographic analysis of forelimb muscles during overground stepping in the cat. J Exp Biol 76:105-122 (abstract read at scilit.net/publications/c607b1b641f451132e6591b94a1a797f, which does not show the bibliographic data; attribution and volume/pages are ours, not checked)."
  habu2019: "Habu Y, Uta K, Fukuoka Y (2019) Three-dimensional walking of a simulated muscle-driven quadruped robot with neuromorphic two-level central pattern generators. International Journal of Advanced Robotic Systems (its Fig. 9 compares with Cabelguen et al. 1981 and Goslow et al. 1973)."
not_obtained:
  - {key: engberg1969, ref: "Engberg I, Lundberg A (1969) Acta Physiol Scand 75:614-630", why: "only cited in a reference list found; no table or text reachable"}
  - {key: rossignol1996, ref: "Rossignol S (1996) Handbook of Physiology sect. 12, ch. 5", why: "not reachable"}
  - {key: yakovenko2002, ref: "Yakovenko S, Mushahwar V, VanderHorst V, Holstege G, Prochazka A (2002) J Neurophysiol 87:1542-1553", why: "full text/table not in the stored pages; only citations of it"}
  - {key: krouchev2006, ref: "Krouchev N, Kalaska JF, Drew T (2006) J Neurophysiol 96:1991-2010", why: "abstract only (26 forelimb bursts in 11 clusters), no phase values"}
  - {key: goslow1973, ref: "Goslow GE Jr, Reinking RM, Stuart DG (1973) J Morphol 141:1-41", why: "not reachable"}
  - {key: cabelguen1981, ref: "Cabelguen J-M et al. (1981)", why: "not reachable"}
  - {key: pratt1991, ref: "Pratt CA, Chanaud CM, Loeb GE (1991)", why: "not reachable"}
  - {key: halbertsma1983, ref: "Halbertsma JM (1983) Acta Physiol Scand Suppl 521", why: "not reachable"}
  - {key: markin2016, ref: "Markin SN et al. (2016) target EMG patterns", why: "not reachable"}
  - {key: drew1993, ref: "Drew T (1993) / English 1979", why: "not reachable"}
