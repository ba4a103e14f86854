experiment: coffee_pouring
description: "Pouring success at trained and new machine positions vs demonstrations (thesis table 2.2)"
seed: 29
trials: 40
sweep:
  demos: [2, 5, 10]
params:
  policy: promp
  pattern_seed: 1
  demo_seed: 1
  basis:
    num_rbf: 12
    rbf_width: 0.05
    poly_degree: 1
  teacher:
    pour_height_m: 0.04
    lip_back_m: 0.015
    pour_drop_m: 0.02
    tilt_rad: 2.3
    aim_sd_m: 0.003
    height_sd_m: 0.005
    tilt_sd_rad: 0.05
  placement_sd_m: 0.005
  start_sd_rad: 0.02
  target_sd_m: 0.003
  settle_s: 1.0
  vision:
    mode: rendered
    pixel_noise_px: 1.3
    frames: 30
    report_noise_m: 0.0
reference:
  source: "Thesis, table 2.2 (real WAM, one trial per position)"
  rows:
    - demos: 1
      training_success: 1.0
      validation_success: 0.1
    - demos: 2
      training_success: 1.0
      validation_success: 1.0
    - demos: 3
      training_success: 1.0
      validation_success: 1.0
    - demos: 4
      training_success: 1.0
      validation_success: 1.0
    - demos: 5
      training_success: 1.0
      validation_success: 1.0
    - demos: 6
      training_success: 1.0
      validation_success: 1.0
    - demos: 7
      training_success: 1.0
      validation_success: 1.0
    - demos: 8
      training_success: 1.0
      validation_success: 1.0
    - demos: 9
      training_success: 1.0
      validation_success: 1.0
    - demos: 10
      training_success: 1.0
      validation_success: 1.0
provenance:
  git_commit: "97d6ba5b19da420c39c3eca5eee40bcdea882772"
  config: "configs/table_2_2.yaml"
