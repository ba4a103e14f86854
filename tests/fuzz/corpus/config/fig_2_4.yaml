# Thesis figure 2.4: condition number of the learned Sigma_w vs the number of demonstrations for
# MAP (Algorithm 1), MLE (the same EM without the prior) and the least-squares method (eqs.
# 2.5-2.7). Demonstrations are sampled from a synthetic 7-DoF WAM striking ProMP (K = 5, KD = 35,
# correlated joints, 1e-3 rad sensor noise, 200-500 samples of 0.4-0.6 s each). An empty
# cond_number means infinite: LSM is rank-deficient with fewer demonstrations than KD.
experiment: promp_condition_number
description: "Condition number of Sigma_w vs demonstrations (thesis figure 2.4)"
seed: 24
trials: 5
sweep:
  method: [map, mle, lsm]
  demos: [2, 4, 6, 8, 10, 15, 20, 30, 40, 50, 60]
params:
  k: 5
  iterations: 100
  lsm_ridge: 1.0e-6
  model_seed: 2020
  min_samples: 200
  max_samples: 500
reference:
  source: "Thesis figure 2.4 (no published numbers)"
  notes: "MAP stabilises around 6 demonstrations; MLE and LSM need around 50."
plots:
  - {file: cond_number.png, x: demos, y: log10_cond_number, series: method,
     title: "log10 condition number of Sigma_w vs demonstrations"}
