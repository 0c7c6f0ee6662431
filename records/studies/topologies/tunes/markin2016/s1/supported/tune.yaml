# markin2016.supported.yaml with optimizer.seed 1 initial.values ../../records/studies/topologies/tunes/markin2016/s1/motor/best.yaml
{
 "neurodsl_tune": 1,
 "description": "topology study, supported: Markin-2016-style PF half-centres per joint",
 "network": "../../networks/markin2016_cat.yaml",
 "parameters": {
  "ks_*": "spec",
  "leq_*": "spec",
  "lam_*": "spec",
  "k1": "spec",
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
  "m_*": "spec"
 },
 "initial": {
  "values": "../../records/studies/topologies/tunes/markin2016/s1/motor/best.yaml"
 },
 "optimizer": {
  "method": "cmaes",
  "population": 24,
  "generations": 84,
  "seed": 1,
  "sigma0": 0.1
 },
 "task": {
  "name": "flat",
  "duration": 10.0,
  "record_every": 10,
  "fall_height": 0.24,
  "fall_angle": 0.6108652381980153,
  "stop_on_fall": true,
  "support_schedule": [
   [
    0,
    0.6
   ],
   [
    21,
    0.3
   ],
   [
    42,
    0.1
   ],
   [
    63,
    0.0
   ]
  ]
 },
 "evaluation": {
  "seeds": [
   0
  ],
  "posture_noise": 0.02,
  "neural_noise": 1.0
 },
 "fitness": {
  "locomotion_time": {
   "weight": 1.0,
   "min_speed": 0.05,
   "window": 0.5,
   "settle": 0.5,
   "mode": "longest"
  },
  "survival": {
   "weight": 1.0
  },
  "distance": {
   "weight": 3.0
  }
 }
}