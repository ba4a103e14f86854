# Thesis fig. 4.4 (section 4.4.3): mean forecasting error over the rest of the flight (up to the
# TVAE's 200-frame horizon) vs the number of observed frames, on the spin-free simulation.
# Models and data as configs/fig_4_3.yaml.
experiment: forecast_error_vs_observations
description: "Ball forecasting error vs number of observations (thesis fig. 4.4)"
seed: 44
trials: 200
sweep:
  dataset: [nospin]
params:
  dataset: nospin
  models: [physics, ekf, tvae, lstm]
  train_flights: 2000
  test_flights: 200
  observed_steps: [10, 20, 30, 40, 50, 75, 100, 125, 150]
  future_steps: 200
  samples: 30
  physics: {fit_points: 30, poly_degree: 2, refine_with_physics: true}
  ekf: {accel_noise_m2_s3: 1.0, init_points: 12}
  # TVAE (thesis 4.3) with the residual output on the drag + bounce baseline (not thesis; README
  # "Ball forecasting"); the thesis's parameterisation: output: absolute, baseline_bounce: false,
  # baseline_drag: false.
  # Width and depth chosen on a development seed (README).
  tvae: {horizon_steps: 200, hidden_units: 512, hidden_layers: 2, latent_dim: 32,
         output: residual, baseline_bounce: true, baseline_drag: true}
  lstm: {hidden_units: 64, layers: 1, train_window_steps: 200}
  training: {max_epochs: 150, batch_size: 32, learning_rate: 0.001, patience: 20, threads: 2,
             missing_prob: 0.1, outlier_prob: 0.02, clean_outliers_m: 0.1}
  tvae_training: {max_epochs: 600, lr_decay: 0.995, patience: 600}
reference:
  source: "Thesis fig. 4.4 and thesis_tables.yaml section_4_4.converge_observed_steps"
  notes: "Error converges with 30-50 observations for TVAE and physics, 100-150 for the LSTM."
plots:
  - {file: error_vs_observed.png, x: observed_steps, y: mean_error_cm, series: [model],
     title: "Mean forecast error vs observed frames", ylabel: "error (cm)", logy: true,
     errorbars: false}
