# habu2019.motor.yaml with optimizer.seed 3
{
 "neurodsl_tune": 1,
 "description": "topology study, motor: the paper's 12-neuron CPG",
 "network": "../../networks/habu2019_cat.yaml",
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
  "alpha": [
   0.0,
   1.0
  ],
  "beta": [
   0.0,
   1.0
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
  "values": "../compare/start_shared.yaml"
 },
 "optimizer": {
  "method": "cmaes",
  "population": 50,
  "generations": 100,
  "seed": 3,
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