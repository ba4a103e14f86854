# Thesis table 2.2 (section 2.4.2, Algorithm 4): one pouring ProMP learned from the teacher's
# demonstrations at T1..Tn, evaluated at T1..Tn and at V1..V10 (positions of fig. 2.9's kind:
# Lloyd's algorithm on the A2 area, farthest points; experiments/runners/coffee_pouring.cc), with
# the machine's position from the cameras (geometric vision, 1.3 px). Each position is tried
# trials / 20 times with a new placement error (5 mm sd) and start posture (0.02 rad sd).
# Sweeps: n = 1..10, learning method (Algorithm 1 MAP vs least squares), and noise on the reported
# machine position. The demonstrator's own success rate (the baseline row) is the same config with
# `--set params.policy=teacher --set 'sweep={demos: [10]}'`.
#
# Seeds: development seed 11 (every free choice — the teacher's shape and variability, the target
# sd, the basis, the order of the conditionings — was made on it), reporting seed 29 (`seed:`).
# Size: 40 cells x 40 trials, about 0.7 s of CPU per trial on an idle core: ~10 min on 2 cores.
experiment: coffee_pouring
description: "Pouring success at trained and new machine positions vs demonstrations (thesis table 2.2)"
seed: 29
trials: 40
sweep:
  demos: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  learning: [map, lsm]
  vision.report_noise_m: [0.0, 0.01]
params:
  policy: promp
  pattern_seed: 1
  demo_seed: 1
  # Not the thesis's five functions per joint: on the development seed five fit the teacher's
  # pour (approach, tilt, hold) with a 0.24 rad worst joint error, and a single-demonstration
  # ProMP then missed even its own training position; 12 RBFs + a line fit it within 0.06 rad.
  basis: {num_rbf: 12, rbf_width: 0.05, poly_degree: 1}
  # The teacher's pour, chosen on the development seed by its own success (200 pours at the 20
  # positions): lip 4 cm above the opening while upright, 1.5 cm short of its centre, 2 cm lower
  # once the scoop has turned past horizontal, tilted 2.3 rad.
  teacher: {pour_height_m: 0.04, lip_back_m: 0.015, pour_drop_m: 0.02, tilt_rad: 2.3,
            aim_sd_m: 0.003, height_sd_m: 0.005, tilt_sd_rad: 0.05}
  placement_sd_m: 0.005
  start_sd_rad: 0.02
  target_sd_m: 0.003
  settle_s: 1.0
  vision: {mode: geometric, pixel_noise_px: 1.3, frames: 30, report_noise_m: 0.0}
reference:
  source: "Thesis, table 2.2 (real WAM, one trial per position)"
  rows:
    - {demos: 1, training_success: 1.0, validation_success: 0.1}
    - {demos: 2, training_success: 1.0, validation_success: 1.0}
    - {demos: 3, training_success: 1.0, validation_success: 1.0}
    - {demos: 4, training_success: 1.0, validation_success: 1.0}
    - {demos: 5, training_success: 1.0, validation_success: 1.0}
    - {demos: 6, training_success: 1.0, validation_success: 1.0}
    - {demos: 7, training_success: 1.0, validation_success: 1.0}
    - {demos: 8, training_success: 1.0, validation_success: 1.0}
    - {demos: 9, training_success: 1.0, validation_success: 1.0}
    - {demos: 10, training_success: 1.0, validation_success: 1.0}
