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
    - covered: 0.95
plots:
  - file: coverage.png
    x: samples
    y: covered
    series: distribution
    logx: true
    title: "Coverage of 95% intervals vs sample size"
provenance:
  git_commit: "e0599dcac5298bd79e70f1880dbb743f36d0e769"
  config: "configs/interval_coverage.yaml"
