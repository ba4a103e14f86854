# Self-check of the harness's statistics: do the 95% intervals in every REPORT.md cover the truth
# 95% of the time? Normal data should sit at 0.95 for any sample size; skewed (exponential) data
# and Wilson intervals for rare events show where the approximations strain.
experiment: interval_coverage
description: "Coverage of 95% intervals (Student t for means, Wilson for proportions)"
seed: 7
trials: 4000
sweep:
  distribution: [normal, exponential, bernoulli]
  samples: [5, 20, 100]
params:
  mean: 1.0
  sd: 2.0
  probability: 0.1
reference:
  source: "nominal coverage of a 95% interval"
  rows:
    - {covered: 0.95}
plots:
  - {file: coverage.png, x: samples, y: covered, series: distribution, logx: true,
     title: "Coverage of 95% intervals vs sample size"}
