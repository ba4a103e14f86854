# Thesis table 2.3: the same ProMP (trained once from 8 teacher demonstrations recorded in MuJoCo,
# Algorithm 1) with re-planning on/off and a uniform or Gaussian (z ~ N(0.5, 0.1)) hit-time prior,
# the ball gun fixed. Geometric vision (noisy ball centres at 180 Hz, 5% missing frames).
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
  # The teacher's demonstrations are all the ProMP knows about where the ball goes: a consistent
  # teacher hits at mid-stroke (swing = follow-through, so every demonstration hits at phase 0.5,
  # the Gaussian prior's mean) and aims at one region (target sd 5 cm, flight 0.50-0.55 s). With
  # the defaults (swing 0.35-0.45 s, follow 0.35 s, target sd 12 cm, flight 0.45-0.6 s) the
  # best cell returned 22/60 instead of 45/60 (development seed 7777; README).
  teacher: {swing_min_s: 0.4, swing_max_s: 0.4, follow_s: 0.4, target_sd_m: 0.05,
            flight_time_min_s: 0.5, flight_time_max_s: 0.55}
  basis: {num_rbf: 8, rbf_width: 0.1, poly_degree: 1}
  learning: map
  forecaster: physics
  log_likelihood_threshold: -10
  replan_interval_s: 0.0166667   # the thesis's 60 Hz vision rate
  vision: {noise_m: 0.005, miss_prob: 0.05, outlier_prob: 0.0, latency_s: 0.0}
  gun: {speed_mps: 6.0, speed_spread_mps: 0.3, elevation_rad: 0.35, elevation_spread_rad: 0.05}
reference:
  source: "Thesis, table 2.3 (real WAM, 4 cameras at 60 Hz)"
  rows:
    - {replanning: false, hit_prior: uniform,  hit_rate: 0.737, success_rate: 0.052}
    - {replanning: false, hit_prior: gaussian, hit_rate: 0.795, success_rate: 0.409}
    - {replanning: true,  hit_prior: uniform,  hit_rate: 0.932, success_rate: 0.091}
    - {replanning: true,  hit_prior: gaussian, hit_rate: 0.967, success_rate: 0.677}
