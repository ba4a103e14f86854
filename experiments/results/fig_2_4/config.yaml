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
  - file: cond_number.png
    x: demos
    y: log10_cond_number
    series: method
    title: "log10 condition number of Sigma_w vs demonstrations"
provenance:
  git_commit: "e0599dcac5298bd79e70f1880dbb743f36d0e769"
  config: "configs/fig_2_4.yaml"
