# Safety of the ProMP policy (Algorithm 5): ordinary gun balls mixed with balls no stroke should
# chase (experiments/lab/policy_safety.h: net_roll, out_of_reach, too_fast, behind), one sweep cell per
# class. The same ProMP (demonstrations on the ordinary gun) and the best table-2.3 policy
# (re-planning, Gaussian hit-time prior); geometric vision through the world's 4 cameras, the
# consensus and the tracker. The policy's only guard is its likelihood threshold: `refused` counts
# balls it did not move for, `dangerous` executed trajectories the judge faulted (must be 0).
# Two thresholds: table 2.3's -10, which chases some net-roll balls into the table, and -2.
experiment: table_tennis
description: "Refusals and dangerous trajectories per ball class (ordinary vs balls not to chase)"
seed: 71
trials: 50
sweep:
  log_likelihood_threshold: [-10, -2]
  ball_class: [ordinary, net_roll, out_of_reach, too_fast, behind]
params:
  policy: promp
  demos: 8
  demo_seed: 1
  # The consistent teacher of table_2_3.yaml (every demonstration hits at mid-stroke, one target
  # region; README "What the demonstrations teach").
  teacher: {swing_min_s: 0.4, swing_max_s: 0.4, follow_s: 0.4, target_sd_m: 0.05,
            flight_time_min_s: 0.55, flight_time_max_s: 0.6}
  basis: {num_rbf: 8, rbf_width: 0.1, poly_degree: 1}
  learning: map
  forecaster: physics
  replanning: true
  hit_prior: gaussian
  replan_interval_s: 0.0166667
  vision: {mode: geometric, pixel_noise_px: 1.3, detection_miss_prob: 0.05, detection_outlier_prob: 0.05}
  gun: {speed_mps: 6.0, speed_spread_mps: 0.3, elevation_rad: 0.35, elevation_spread_rad: 0.05}
