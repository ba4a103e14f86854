# Thesis fig. 4.3 (section 4.4.1-4.4.2): forecasting error vs prediction horizon given the first
# 30 observations, for the spin-free physics model, the EKF on the same physics, the TVAE and the
# recursive LSTM, trained on 2000 simulated flights and tested on 200 (thesis sizes).
# nospin: flights as the physics model assumes, 1 cm white noise (the thesis's simulation; the
# physics model is the optimum). spin: launches with up to 200 rad/s of spin about a random axis,
# 1 cm noise, 5% missing frames and 2% gross outliers (the vision error model; see README).
# horizon_steps h = the position h frames (h/180 s) after the last observation.
# loglik_truth: mean log N(truth | predicted mean, predicted covariance), log(1/m^3).
experiment: forecast_error_vs_horizon
description: "Ball forecasting error vs horizon (thesis fig. 4.3)"
seed: 43
trials: 200
sweep:
  dataset: [nospin, spin]
params:
  dataset: nospin
  models: [physics, ekf, tvae, lstm]
  train_flights: 2000
  test_flights: 200
  observed_steps: 30
  horizons: [1, 5, 10, 20, 40, 60, 80, 100, 120, 150]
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
  source: "Thesis fig. 4.3 (claims only; the thesis gives no numbers per horizon)"
  notes: "Simulation: TVAE and physics almost identical; LSTM slightly better for the first 10 steps, about 3x worse at long horizons. Real system: TVAE best at long horizons, physics next, LSTM worst."
plots:
  - {file: error_vs_horizon.png, x: horizon_steps, y: mean_error_cm, series: [dataset, model],
     title: "Forecast error vs horizon (30 observations)", ylabel: "error (cm)",
     xlabel: "frames ahead (180 Hz)", logy: true, errorbars: false}
