# The README's main job (`./quickstart.sh run`, embedded as the default config of `ttlab run`): the
# whole lab in a few minutes. The WAM learns its striking ProMP from 8 teacher demonstrations
# recorded in MuJoCo, the 5x5 ball detector is trained on rendered frames, and the best policy of
# table 2.3 (re-planning, Gaussian hit-time prior) returns a few gun balls seen only through the
# 4 OSMesa-rendered ceiling cameras (detector + Algorithm 6 + consensus + tracker). Trial 0 is
# written as episode.mp4 (all cameras tiled, detections circled) into the output folder.
# configs/table_2_3.yaml is the full experiment; latencies and judging as there.
#
# Seeds: reporting seed 5 (`seed:`), which no choice looked at; the teacher was chosen on
# configs/table_2_3.yaml's development seed 7777, the threshold on configs/safety.yaml's 71.
experiment: table_tennis
description: "Quick start: ProMP from demonstrations, rendered vision, a few gun balls, one MP4"
seed: 5
trials: 6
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
  log_likelihood_threshold: -2   # chosen and confirmed in configs/safety.yaml
  replan_interval_s: 0.0166667   # the thesis's 60 Hz vision rate
  vision:
    mode: rendered
    train_frames: 40
    video: {file: episode.mp4, trial: 0, fps: 30}
  gun: {speed_mps: 6.0, speed_spread_mps: 0.3, elevation_rad: 0.35, elevation_spread_rad: 0.05}
reference:
  source: "Thesis, table 2.3, best cell (real WAM, re-planning, Gaussian prior)"
  rows:
    - {hit_rate: 0.967, success_rate: 0.677}
