# Thesis fig. 2.11 / section 2.4.3: ProMPs trained with Algorithm 1 (map) vs MLE with a
# block-diagonal Sigma_w (joints independent), each over several gun settings, always with
# re-planning and the Gaussian hit-time prior. Rates per cell with 95% intervals, and the thesis's
# bootstrap histograms: 5000 resamples of 50 trials (rows with stat "bootstrap"; 5th/95th
# percentiles in the cell's "all" row). The teacher baseline: `--set params.policy=teacher`.
# Vision, latencies and judging as configs/table_2_3.yaml (rendered cameras, 8 ms vision, 4 ms
# planning, the whole motion; `--set params.vision.mode=geometric` for projected detections).
#
# Seeds: reporting seed 211 (`seed:`), which no choice looked at; the teacher was chosen on
# configs/table_2_3.yaml's development seed 7777, the threshold on configs/safety.yaml's 71.
experiment: table_tennis
description: "map vs mle-blockdiag ProMPs over gun settings (thesis fig. 2.11)"
seed: 211
trials: 200
sweep:
  learning: [map, mle-blockdiag]
  gun.speed_mps: [5.7, 6.0, 6.3]
params:
  policy: promp
  demos: 8
  demo_seed: 1
  # The teacher's demonstrations are all the ProMP knows about where the ball goes: a consistent
  # teacher hits at mid-stroke (swing = follow-through, so every demonstration hits at phase 0.5,
  # the Gaussian prior's mean) and aims at one region (target sd 5 cm, flight 0.55-0.6 s). With
  # the defaults (swing 0.35-0.45 s, follow 0.35 s, target sd 12 cm, flight 0.45-0.6 s) the
  # best cell returned 22/60 instead of 45/60 (development seed 7777; README).
  # Human variability (thesis fig. 2.3; policies/teacher_policy.h): tempo timing_sd, size
  # amplitude_sd and path shape noise_sd_rad, all 0 here (the consistent teacher). The gap as a
  # function of them and of the number of demonstrations: configs/fig_2_11_variability.yaml
  # (timing_sd 0.1 = the thesis's 0.4-0.6 s stroke durations; amplitude_sd 0.1 and
  # noise_sd_rad 0.05 stated assumptions, swept at 0x, 1x and 3x).
  teacher: {swing_min_s: 0.4, swing_max_s: 0.4, follow_s: 0.4, target_sd_m: 0.05,
            flight_time_min_s: 0.55, flight_time_max_s: 0.6,
            timing_sd: 0, amplitude_sd: 0, noise_sd_rad: 0}
  basis: {num_rbf: 8, rbf_width: 0.1, poly_degree: 1}
  replanning: true
  hit_prior: gaussian
  forecaster: physics
  log_likelihood_threshold: -2   # chosen and confirmed in configs/safety.yaml
  replan_interval_s: 0.0166667
  vision: {mode: rendered, pixel_noise_px: 1.3, detection_miss_prob: 0.05, detection_outlier_prob: 0.05}
  bootstrap: {resamples: 5000, sample_trials: 50}
  gun: {speed_mps: 6.0, speed_spread_mps: 0.3, elevation_rad: 0.35, elevation_spread_rad: 0.05}
reference:
  source: "Thesis, section 2.4.3 / fig. 2.11 (averages over gun settings)"
  rows:
    - {learning: map, hit_rate: 0.954, success_rate: 0.663}
    - {learning: mle-blockdiag, hit_rate: 0.798, success_rate: 0.477}
plots:
  - {file: hit_bootstrap.png, x: rate, y: hit_freq, series: [learning, gun.speed_mps],
     title: "Bootstrap hit rate (5000 x 50 trials)", style: linespoints}
  - {file: success_bootstrap.png, x: rate, y: success_freq, series: [learning, gun.speed_mps],
     title: "Bootstrap success rate (5000 x 50 trials)", style: linespoints}
