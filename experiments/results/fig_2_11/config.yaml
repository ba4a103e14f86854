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
  teacher:
    swing_min_s: 0.4
    swing_max_s: 0.4
    follow_s: 0.4
    target_sd_m: 0.05
    flight_time_min_s: 0.55
    flight_time_max_s: 0.6
    timing_sd: 0
    amplitude_sd: 0
    noise_sd_rad: 0
  basis:
    num_rbf: 8
    rbf_width: 0.1
    poly_degree: 1
  replanning: true
  hit_prior: gaussian
  forecaster: physics
  log_likelihood_threshold: -2
  replan_interval_s: 0.0166667
  vision:
    mode: rendered
    pixel_noise_px: 1.3
    detection_miss_prob: 0.05
    detection_outlier_prob: 0.05
  bootstrap:
    resamples: 5000
    sample_trials: 50
  gun:
    speed_mps: 6.0
    speed_spread_mps: 0.3
    elevation_rad: 0.35
    elevation_spread_rad: 0.05
reference:
  source: "Thesis, section 2.4.3 / fig. 2.11 (averages over gun settings)"
  rows:
    - learning: map
      hit_rate: 0.954
      success_rate: 0.663
    - learning: mle-blockdiag
      hit_rate: 0.798
      success_rate: 0.477
plots:
  - file: hit_bootstrap.png
    x: rate
    y: hit_freq
    series: [learning, gun.speed_mps]
    title: "Bootstrap hit rate (5000 x 50 trials)"
    style: linespoints
  - file: success_bootstrap.png
    x: rate
    y: success_freq
    series: [learning, gun.speed_mps]
    title: "Bootstrap success rate (5000 x 50 trials)"
    style: linespoints
provenance:
  git_commit: "c99617350af4e56a837e8e486b1b53b2f85f529a"
  config: "configs/fig_2_11.yaml"
