# Where the best table-2.3 policy (re-planning, Gaussian hit-time prior; configs/table_2_3.yaml)
# breaks as the loop gets slower: vision latency (capture to observation) 0 / 10 / 20 / 40 ms x
# planning time (a cycle's plan takes effect this long after it starts) 0 / 5 / 10 ms, and beyond
# (vision 80 / 160 / 320 ms, planning 20 / 50 / 100 ms) to find where it breaks. Everything
# else as table_2_3.yaml, including its ProMP and its teacher. The defaults of both latencies
# (vision 8 ms, planning 4 ms for the physics forecaster) are derived in
# experiments/lab/policy_vision.h and experiments/lab/policy_forecasters.h.
#
# Seeds: nothing was chosen on this sweep; it reports on seed 2323, which no choice looked at
# (the teacher and the threshold were chosen on table_2_3.yaml's development seed 7777 and
# safety.yaml's development seed 71).
experiment: table_tennis
description: "Best table-2.3 cell vs vision latency and planning time"
seed: 2323
trials: 50
sweep:
  vision.latency_s: [0.0, 0.01, 0.02, 0.04, 0.08, 0.16, 0.32]
  planning_time_s: [0.0, 0.005, 0.01, 0.02, 0.05, 0.1]
params:
  policy: promp
  demos: 8
  demo_seed: 1
  teacher: {swing_min_s: 0.4, swing_max_s: 0.4, follow_s: 0.4, target_sd_m: 0.05,
            flight_time_min_s: 0.55, flight_time_max_s: 0.6}
  basis: {num_rbf: 8, rbf_width: 0.1, poly_degree: 1}
  learning: map
  forecaster: physics
  replanning: true
  hit_prior: gaussian
  log_likelihood_threshold: -2
  replan_interval_s: 0.0166667   # the thesis's 60 Hz vision rate
  vision: {mode: geometric, pixel_noise_px: 1.3, detection_miss_prob: 0.05, detection_outlier_prob: 0.05}
  gun: {speed_mps: 6.0, speed_spread_mps: 0.3, elevation_rad: 0.35, elevation_spread_rad: 0.05}
reference:
  source: "Thesis, table 2.3, best cell (real WAM, re-planning, Gaussian prior)"
  rows:
    - {hit_rate: 0.967, success_rate: 0.677}
