# Thesis table 2.3: the same ProMP (trained once from 8 teacher demonstrations recorded in MuJoCo,
# Algorithm 1) with re-planning on/off and a uniform or Gaussian (z ~ N(0.5, 0.1)) hit-time prior,
# the ball gun fixed. Rendered vision: at every 180 Hz frame the world's 4 ceiling cameras are
# rendered (OSMesa; tracked regions once the tracker holds the ball), the trained detector finds
# the ball in each image, robust consensus and the chi-square tracker give its position
# (experiments/lab/policy_vision.h); frames after the stroke is sent are not rendered (nothing
# reads them). `--set params.vision.mode=geometric` instead projects the true ball into the same
# cameras (1.3 px noise, 5% of the reports lost, 5% replaced by a random pixel). Latencies as on a real robot: each
# frame reaches the policy 8 ms after its capture (vision.latency_s; derived in
# experiments/lab/policy_vision.h) and a plan takes effect 4 ms after its cycle starts
# (planning_time_s; BM_ReplanCycle/0 rounded up, experiments/lab/policy_forecasters.h). Every
# trial is judged until the arm rests after its return (sim/episode.h).
#
# Seeds: development seed 7777 (the teacher's shape below was chosen on it); reporting seed 23
# (`seed:`), which no choice looked at. The threshold was chosen on configs/safety.yaml's
# development seed 71.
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
  # the Gaussian prior's mean), aims at one region (target sd 5 cm) and plays a safe, high arc
  # (flight 0.55-0.6 s). Development seed 7777, best cell, 4 demonstration sets x 50 trials
  # (README): success 0.67 with flights of 0.50-0.55 s, 0.86 with 0.55-0.6 s; the teacher's
  # defaults (swing 0.35-0.45 s, follow 0.35 s, target sd 12 cm, flight 0.45-0.6 s) 22/60.
  teacher: {swing_min_s: 0.4, swing_max_s: 0.4, follow_s: 0.4, target_sd_m: 0.05,
            flight_time_min_s: 0.55, flight_time_max_s: 0.6}
  basis: {num_rbf: 8, rbf_width: 0.1, poly_degree: 1}
  learning: map
  forecaster: physics
  # Below this hitting log-likelihood the robot does not move (thesis 2.3.5); chosen and
  # confirmed in configs/safety.yaml.
  log_likelihood_threshold: -2
  replan_interval_s: 0.0166667   # the thesis's 60 Hz vision rate
  vision: {mode: rendered, pixel_noise_px: 1.3, detection_miss_prob: 0.05, detection_outlier_prob: 0.05}
  gun: {speed_mps: 6.0, speed_spread_mps: 0.3, elevation_rad: 0.35, elevation_spread_rad: 0.05}
reference:
  source: "Thesis, table 2.3 (real WAM, 4 cameras at 60 Hz)"
  rows:
    - {replanning: false, hit_prior: uniform,  hit_rate: 0.737, success_rate: 0.052}
    - {replanning: false, hit_prior: gaussian, hit_rate: 0.795, success_rate: 0.409}
    - {replanning: true,  hit_prior: uniform,  hit_rate: 0.932, success_rate: 0.091}
    - {replanning: true,  hit_prior: gaussian, hit_rate: 0.967, success_rate: 0.677}
