# Thesis section 4.4.4: the best policy (re-planning, Gaussian prior) with each ball model as its
# forecaster (experiments/lab/policy_forecasters.h), at the gun the learned ball models were
# trained on (muzzle x = 0) and at the same gun moved 0.3 m sideways, which they never saw (the
# thesis's point: the TVAE needs no retraining when the gun moves; the striking ProMP's
# demonstrations are recorded at each cell's gun, as the policy needs). The ball ProMP and the
# TVAE learn at prepare() from `ball_model.promp.flights` / `ball_model.flights` gun flights
# recorded in MuJoCo at `ball_model.train_gun` and seen through the cell's geometric vision (what
# the policy sees), the same flights in every cell. The TVAE is configs/fig_4_3.yaml's: residual
# output on the drag + bounce baseline, 2 x 512, K = 32, its training options and data cleaning;
# only its horizon is the policy's (361 frames = the 2 s recorded flight). Latencies and judging
# as configs/table_2_3.yaml: 8 ms vision; the planning time is each forecaster's own
# BM_ReplanCycle median rounded up (physics 4, ekf 4, ball ProMP 6, TVAE 3 ms;
# experiments/lab/policy_forecasters.h).
#
# Seeds: reporting seed 444 (`seed:`), which no choice looked at; the refusal diagnosis (the
# refused_* columns) and the moved gun's offset were looked at on development seed 7777 only; the
# teacher was chosen on configs/table_2_3.yaml's development seed 7777, the threshold on
# configs/safety.yaml's 71; the ball models' sizes come from fig_4_3.yaml, not from these trials.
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
  # The consistent teacher of table_2_3.yaml (every demonstration hits at mid-stroke, one target
  # region; README "What the demonstrations teach").
  teacher: {swing_min_s: 0.4, swing_max_s: 0.4, follow_s: 0.4, target_sd_m: 0.05,
            flight_time_min_s: 0.55, flight_time_max_s: 0.6}
  basis: {num_rbf: 8, rbf_width: 0.1, poly_degree: 1}
  replanning: true
  hit_prior: gaussian
  log_likelihood_threshold: -2   # chosen and confirmed in configs/safety.yaml
  replan_interval_s: 0.0166667
  vision: {mode: geometric, pixel_noise_px: 1.3, detection_miss_prob: 0.05, detection_outlier_prob: 0.05}
  gun: {speed_mps: 6.0, speed_spread_mps: 0.3, elevation_rad: 0.35, elevation_spread_rad: 0.05,
        muzzle_x_m: 0.0}
  ball_model:
    seed: 1
    flights: 400
    flight_s: 2.0
    min_z_m: 0.6
    train_gun: {muzzle_x_m: 0.0}
    promp: {flights: 80, num_rbf: 20, rbf_width: 0.03, poly_degree: 1, span_s: 2.0}
    tvae: {horizon_steps: 361, hidden_units: 512, hidden_layers: 2, latent_dim: 32,
           output: residual, baseline_bounce: true, baseline_drag: true}
    training: {max_epochs: 600, batch_size: 32, learning_rate: 0.001, lr_decay: 0.995,
               patience: 600, threads: 1, missing_prob: 0.1, outlier_prob: 0.02,
               clean_outliers_m: 0.1}
reference:
  source: "Thesis, section 4.4.4 (TVAE 98.9% vs ball ProMP 96.7% hit rate)"
  rows:
    - {forecaster: tvae, hit_rate: 0.989}
    - {forecaster: promp, hit_rate: 0.967}
