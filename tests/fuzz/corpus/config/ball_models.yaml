# Thesis section 4.4.4: the best policy (re-planning, Gaussian prior) with each ball model as its
# forecaster (experiments/lab/policy_forecasters.h), at the gun setting the learned ball models were
# trained on (6.0 m/s) and at a faster one they never saw (6.6 m/s; the striking ProMP's
# demonstrations are recorded at each cell's gun, as the policy needs). The ball ProMP and the
# TVAE learn at prepare() from `ball_model.promp.flights` / `ball_model.flights` gun flights recorded in MuJoCo at
# `ball_model.train_gun`, the same flights in every cell.
experiment: table_tennis
description: "Best policy with each ball model (thesis section 4.4.4)"
seed: 444
trials: 100
sweep:
  forecaster: [physics, ekf, promp, tvae]
  gun.speed_mps: [6.0, 6.6]
params:
  policy: promp
  demos: 8
  demo_seed: 1
  # The consistent teacher of table_2_3.yaml (every demonstration hits at mid-stroke, one target
  # region; README "What the demonstrations teach").
  teacher: {swing_min_s: 0.4, swing_max_s: 0.4, follow_s: 0.4, target_sd_m: 0.05,
            flight_time_min_s: 0.55, flight_time_max_s: 0.6}
  basis: {num_rbf: 8, rbf_width: 0.1, poly_degree: 1}
  replanning: true
  hit_prior: gaussian
  log_likelihood_threshold: -2   # configs/safety.yaml: -10 chases net-roll balls into the table
  replan_interval_s: 0.0166667
  vision: {mode: geometric, pixel_noise_px: 1.3, detection_miss_prob: 0.05, detection_outlier_prob: 0.05}
  gun: {speed_mps: 6.0, speed_spread_mps: 0.3, elevation_rad: 0.35, elevation_spread_rad: 0.05}
  ball_model:
    seed: 1
    flights: 400
    flight_s: 2.0
    min_z_m: 0.6
    train_gun: {speed_mps: 6.0}
    promp: {flights: 80, num_rbf: 20, rbf_width: 0.03, poly_degree: 1, span_s: 2.0}
    tvae: {horizon_steps: 361, hidden_units: 128, latent_dim: 16, prior_path_weight: 0.5}
    training: {max_epochs: 150, patience: 20, threads: 1}
reference:
  source: "Thesis, section 4.4.4 (TVAE 98.9% vs ball ProMP 96.7% hit rate)"
  rows:
    - {forecaster: tvae, hit_rate: 0.989}
    - {forecaster: promp, hit_rate: 0.967}
