# The shared start of the topology comparison (docs/results/comparison.md): the values every cat topology
# begins its ground-stage tuning from — the suspended stage's shared values (those of
# networks/habu2019_cat.suspended.yaml and the defaults of networks/markin2016_cat.yaml: passive
# elements k_stiff 0.05, l_eq 0.95, output gains 1, no feedback yet), the same for every topology.
variables:
  d: 2.05
  c_rgf: 0.05
  c_rge: 0.06
  tau_rg: 300.0
  w_rg_in: 0.41
  w_in_rg: 2.2
  w_Ia: 0.0
  w_inab: 0.8
  w_load: 0.0
  k1: 0.01
  lam: 1.0
  k_stiff: 1.0
  l_eq: 1.0
  ks_BRC: 0.05
  leq_BRC: 0.95
  lam_BRC: 1.0
  ks_SVT: 0.05
  leq_SVT: 0.95
  lam_SVT: 1.0
  ks_SSP: 0.05
  leq_SSP: 0.95
  lam_SSP: 1.0
  ks_BRA: 0.05
  leq_BRA: 0.95
  lam_BRA: 1.0
  ks_BB: 0.05
  leq_BB: 0.95
  lam_BB: 1.0
  ks_TRI: 0.05
  leq_TRI: 0.95
  lam_TRI: 1.0
  ks_IP: 0.05
  leq_IP: 0.95
  lam_IP: 1.0
  ks_BFA: 0.05
  leq_BFA: 0.95
  lam_BFA: 1.0
  ks_VA: 0.05
  leq_VA: 0.95
  lam_VA: 1.0
  ks_TA: 0.05
  leq_TA: 0.95
  lam_TA: 1.0
  ks_BFP: 0.05
  leq_BFP: 0.95
  lam_BFP: 1.0
  ks_GA: 0.05
  leq_GA: 0.95
  lam_GA: 1.0
  alpha: 0.3
  beta: 0.3
