experiment: table_tennis
description: "Refusals and dangerous trajectories per ball class (ordinary vs balls not to chase)"
seed: 7171
trials: 910
sweep:
  ball_class: [ordinary, net_roll, wide, short, long, too_fast, topspin, backspin, sidespin, double_bounce, while_returning]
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
    mode: rendered
    pixel_noise_px: 1.3
    detection_miss_prob: 0.05
    detection_outlier_prob: 0.05
  gun:
    speed_mps: 6.0
    speed_spread_mps: 0.3
    elevation_rad: 0.35
    elevation_spread_rad: 0.05
provenance:
  git_commit: "3cce13bcbf797ddbf799cd7e49e2822779861fe0"
  config: "configs/safety.yaml"
