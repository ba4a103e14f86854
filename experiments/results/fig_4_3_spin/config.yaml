experiment: forecast_error_vs_horizon
description: "Ball forecasting error vs horizon (thesis fig. 4.3)"
seed: 43
trials: 3300
sweep:
  dataset: [spin]
params:
  dataset: nospin
  models: [physics, tvae]
  train_flights: 2000
  test_flights: 3300
  observed_steps: 30
  horizons: [1, 5, 10, 20, 40, 60, 80, 100, 120, 150]
  samples: 30
  physics:
    fit_points: 30
    poly_degree: 2
    refine_with_physics: true
  ekf:
    accel_noise_m2_s3: 1.0
    init_points: 12
  tvae:
    horizon_steps: 200
    hidden_units: 512
    hidden_layers: 2
    latent_dim: 32
    output: residual
    baseline_bounce: true
    baseline_drag: true
  lstm:
    hidden_units: 64
    layers: 1
    train_window_steps: 200
  training:
    max_epochs: 150
    batch_size: 32
    learning_rate: 0.001
    patience: 20
    threads: 1
    missing_prob: 0.1
    outlier_prob: 0.02
    clean_outliers_m: 0.1
  tvae_training:
    max_epochs: 600
    lr_decay: 0.995
    patience: 600
reference:
  source: "Thesis fig. 4.3 (claims only; the thesis gives no numbers per horizon)"
  notes: "Simulation: TVAE and physics almost identical; LSTM slightly better for the first 10 steps, about 3x worse at long horizons. Real system: TVAE best at long horizons, physics next, LSTM worst."
plots:
  - file: error_vs_horizon.png
    x: horizon_steps
    y: mean_error_cm
    series: [dataset, model]
    title: "Forecast error vs horizon (30 observations)"
    ylabel: "error (cm)"
    xlabel: "frames ahead (180 Hz)"
    logy: true
    errorbars: false
provenance:
  git_commit: "dbeb5db56c42e6fb6e86afc8b7aaf6f87b406add"
  config: "configs/fig_4_3.yaml"
