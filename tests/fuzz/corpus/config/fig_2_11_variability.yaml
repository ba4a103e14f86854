# Thesis fig. 2.11's gap (MAP 95.4 / 66.3 vs MLE 79.8 / 47.7 hit / success) as a function of how
# variable the teacher's demonstrations are and how many there are. The thesis explains the gap by
# the unregularised estimate overfitting few, noisy human demonstrations; our scripted teacher is
# far more consistent than a person. `teacher.variability` scales the three human-variability
# sds of policies/teacher_policy.h together (0: configs/fig_2_11.yaml's consistent teacher):
#   timing_sd 0.1     tempo factor exp(0.1 N(0, 1)): about 0.8-1.2x at two sd, the spread of the
#                     thesis's fig. 2.3 demonstrations (0.4-0.6 s long, section 2.2.3);
#   amplitude_sd 0.1  backswing and follow-through travel times 1 + 0.1 N(0, 1);
#   noise_sd_rad 0.05 per-joint sin^4 shape bumps on swing and follow-through (about 3 degrees),
#                     of the order of the shoulder-yaw spread between fig. 2.3's six curves (the
#                     thesis gives the figure, not its numbers, so amplitude and shape are stated
#                     assumptions, and the sweep brackets them at 3x).
# Everything else as configs/fig_2_11.yaml at its middle gun setting (6.0 m/s).
#
# Seeds: reporting seed 2111 (`seed:`), which no choice looked at; the variability levels and
# demonstration counts were fixed before any run; development runs use --seed 7777 (README).
experiment: table_tennis
description: "map vs mle-blockdiag vs demonstration variability and count (thesis fig. 2.11)"
seed: 2111
trials: 100
sweep:
  learning: [map, mle-blockdiag]
  teacher.variability: [0, 1, 3]
  demos: [6, 8]
params:
  policy: promp
  demos: 8
  demo_seed: 1
  teacher: {swing_min_s: 0.4, swing_max_s: 0.4, follow_s: 0.4, target_sd_m: 0.05,
            flight_time_min_s: 0.55, flight_time_max_s: 0.6,
            timing_sd: 0.1, amplitude_sd: 0.1, noise_sd_rad: 0.05, variability: 1}
  basis: {num_rbf: 8, rbf_width: 0.1, poly_degree: 1}
  replanning: true
  hit_prior: gaussian
  forecaster: physics
  log_likelihood_threshold: -2   # chosen and confirmed in configs/safety.yaml
  replan_interval_s: 0.0166667
  vision: {mode: geometric, pixel_noise_px: 1.3, detection_miss_prob: 0.05, detection_outlier_prob: 0.05}
  gun: {speed_mps: 6.0, speed_spread_mps: 0.3, elevation_rad: 0.35, elevation_spread_rad: 0.05}
reference:
  source: "Thesis, section 2.4.3 / fig. 2.11 (averages over gun settings)"
  rows:
    - {learning: map, hit_rate: 0.954, success_rate: 0.663}
    - {learning: mle-blockdiag, hit_rate: 0.798, success_rate: 0.477}
