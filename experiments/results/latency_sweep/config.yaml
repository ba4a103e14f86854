experiment: table_tennis
description: "Best table-2.3 cell vs vision latency and planning time"
seed: 2323
trials: 50
sweep:
  vision.latency_s: [0.0, 0.01, 0.02, 0.04, 0.08, 0.16, 0.32]
  planning_time_s: [0.0, 0.005, 0.01, 0.02, 0.05, 0.1]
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
  replanning: true
  hit_prior: gaussian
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
  source: "Thesis, table 2.3, best cell (real WAM, re-planning, Gaussian prior)"
  rows:
    - hit_rate: 0.967
      success_rate: 0.677
provenance:
  git_commit: "64d261285d1c38511c8c8ad21d2010336d01ac94"
  config: "configs/latency_sweep.yaml"
