experiment: table_tennis
description: "Best policy with each ball model (thesis section 4.4.4)"
seed: 444
trials: 100
sweep:
  forecaster: [physics, ekf, promp, tvae]
  gun.muzzle_x_m: [0.0, 0.3]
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
    muzzle_x_m: 0.0
  ball_model:
    seed: 1
    flights: 400
    flight_s: 2.0
    min_z_m: 0.6
    train_gun:
      muzzle_x_m: 0.0
    promp:
      flights: 80
      num_rbf: 20
      rbf_width: 0.03
      poly_degree: 1
      span_s: 2.0
    tvae:
      horizon_steps: 361
      hidden_units: 512
      hidden_layers: 2
      latent_dim: 32
      output: residual
      baseline_bounce: true
      baseline_drag: true
    training:
      max_epochs: 600
      batch_size: 32
      learning_rate: 0.001
      lr_decay: 0.995
      patience: 600
      threads: 1
      missing_prob: 0.1
      outlier_prob: 0.02
      clean_outliers_m: 0.1
reference:
  source: "Thesis, section 4.4.4 (TVAE 98.9% vs ball ProMP 96.7% hit rate)"
  rows:
    - forecaster: tvae
      hit_rate: 0.989
    - forecaster: promp
      hit_rate: 0.967
provenance:
  git_commit: "b698a6627702c9f74014e2b3901b257dc224201b"
  config: "configs/ball_models.yaml"
