# habu2019_danner.motor.yaml with optimizer.seed 1
{
 "neurodsl_tune": 1,
 "description": "topology study, motor: the paper's CPG with Danner 2017's interlimb interneurons",
 "network": "../../networks/habu2019_danner_cat.yaml",
 "parameters": {
  "w_Ia": "spec",
  "w_load": [
   0.0,
   0.5
  ],
  "w_inab": [
   0.0,
   3.0
  ],
  "d": [
   1.6,
   2.6
  ],
  "tau_rg": "spec",
  "c_rgf": "spec",
  "c_rge": "spec",
  "w_rg_in": "spec",
  "w_in_rg": "spec",
  "cin_to_rg": [
   0.0,
   0.5
  ],
  "a_d": [
   0.0,
   0.5
  ],
  "f_*": [
   0.0,
   4.0
  ],
  "h_*": [
   0.0,
   4.0
  ],
  "pf_*": "spec",
  "c_pf": "spec",
  "C_td": "spec",
  "C_lo": "spec"
 },
 "initial": {
  "values": "../compare/start_shared_danner.yaml"
 },
 "optimizer": {
  "method": "cmaes",
  "population": 50,
  "generations": 100,
  "seed": 1,
  "sigma0": 0.1
 },
 "task": {
  "name": "motor_pattern",
  "options": {
   "replay": {
    "network": "../../networks/habu2019_cat.yaml",
    "task": "flat",
    "duration": "6 s"
   },
   "target": "replay",
   "transient": "1 s"
  },
  "duration": 5.0
 },
 "evaluation": {
  "seeds": [
   0
  ],
  "neural_noise": 1.0
 },
 "fitness": {
  "motor_pattern": {
   "weight": 1.0
  }
 }
}