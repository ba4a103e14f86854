experiment: table_tennis
description: "Hit and success rates vs re-planning and hit-time prior (thesis table 2.3)"
seed: 23
trials: 500
sweep:
  replanning: [false, true]
  hit_prior: [uniform, gaussian]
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
  basis:
    num_rbf: 8
    rbf_width: 0.1
    poly_degree: 1
  learning: map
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
  source: "Thesis, table 2.3 (real WAM, 4 cameras at 60 Hz)"
  rows:
    - replanning: false
      hit_prior: uniform
      hit_rate: 0.737
      success_rate: 0.052
    - replanning: false
      hit_prior: gaussian
      hit_rate: 0.795
      success_rate: 0.409
    - replanning: true
      hit_prior: uniform
      hit_rate: 0.932
      success_rate: 0.091
    - replanning: true
      hit_prior: gaussian
      hit_rate: 0.967
      success_rate: 0.677
provenance:
  git_commit: "c99617350af4e56a837e8e486b1b53b2f85f529a"
  config: "configs/table_2_3.yaml"
