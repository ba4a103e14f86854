experiment: vision_racket_tracking
description: "Ball on the moving racket: 3D error histogram, ours vs RTBlob-like (thesis fig. 3.4)"
seed: 34
trials: 300
params:
  train_frames: 40
  frame_period_s: 0.0333333
  amplitude_rad: 0.5
  epsilon_px: 4.0
  gross_error_cm: 10.0
  bin_cm: 1.0
  histogram_max_cm: 40.0
  gate_m:
    min: [-1.0, -2.4, 0.76]
    max: [1.0, 2.4, 2.0]
  detector:
    high_probability: 0.5
    low_probability: 0.2
  rtblob:
    sigma: 50.0
    min_score: 0.35
    disc_radius_px: 3
reference:
  source: "Thesis fig. 3.4 and section 3.3.2 (real robot, RT^2 = Algorithm 7)"
  match: [method]
  rows:
    - method: alg7
      error_cm: 1.99
      error_std_cm: 1.15
      error_max_cm: 10
plots:
  - file: error_histogram.png
    x: bin_lo_cm
    y: fraction
    series: [method]
    style: linespoints
    title: "3D error of reported positions (fraction per 1 cm bin)"
    reference: false
provenance:
  git_commit: "4adcd3d1ad6617945c5b522ce87badb612d8ddf4"
  config: "configs/fig_3_4.yaml"
