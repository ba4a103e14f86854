experiment: table_tennis
description: "map vs mle-blockdiag vs demonstration variability and count (thesis fig. 2.11)"
seed: 2111
trials: 100
sweep:
  learning: [map, mle-blockdiag]
  teacher.variability: [0, 1, 3]
  demos: [6, 8]
params:
  policy: promp
  demos: 8
  demo_seed: 1
  teacher:
    swing_min_s: 0.4
    swing_max_s: 0.4
    follow_s: 0.4
    target_sd_m: 0.05
    flight_time_min_s: 0.55
    flight_time_max_s: 0.6
    timing_sd: 0.1
    amplitude_sd: 0.1
    noise_sd_rad: 0.05
    variability: 1
  basis:
    num_rbf: 8
    rbf_width: 0.1
    poly_degree: 1
  replanning: true
  hit_prior: gaussian
  forecaster: physics
  log_likelihood_threshold: -2
  replan_interval_s: 0.0166667
  vision:
    mode: geometric
    pixel_noise_px: 1.3
    detection_miss_prob: 0.05
    detection_outlier_prob: 0.05
  gun:
    speed_mps: 6.0
    speed_spread_mps: 0.3
    elevation_rad: 0.35
    elevation_spread_rad: 0.05
reference:
  source: "Thesis, section 2.4.3 / fig. 2.11 (averages over gun settings)"
  rows:
    - learning: map
      hit_rate: 0.954
      success_rate: 0.663
    - learning: mle-blockdiag
      hit_rate: 0.798
      success_rate: 0.477
provenance:
  git_commit: "b698a6627702c9f74014e2b3901b257dc224201b"
  config: "configs/fig_2_11_variability.yaml"
