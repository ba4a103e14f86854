experiment: coffee_task
description: "The whole coffee task as three primitives, judged per step (thesis fig. 2.8)"
seed: 31
trials: 40
sweep:
  policy: [promp, teacher]
params:
  demos: 12
  demo_seed: 1
  learning: map
  basis:
    num_rbf: 20
    rbf_width: 0.03
    poly_degree: 1
  teacher:
    pour_beans:
      aim_sd_m: 0.003
      height_sd_m: 0.005
      tilt_sd_rad: 0.05
    place:
      aim_sd_m: 0.003
      height_sd_m: 0.003
      below_exit_m: 0.05
    pour_grounds:
      aim_sd_m: 0.003
      height_sd_m: 0.005
      tilt_sd_rad: 0.05
  grinder:
    grind_delay_s: 0.3
    release_interval_s: 0.08
  grinder_m: [-0.40, -1.25, 0.75]
  machine_m: [0.0, -1.11, 0.75]
  demo_spread_m: 0.03
  placement_sd_m: 0.01
  start_sd_rad: 0.02
  target_sd_m: 0.003
  settle_s: 1.0
  vision:
    mode: geometric
    pixel_noise_px: 1.3
    frames: 30
    report_noise_m: 0.0
provenance:
  git_commit: "97d6ba5b19da420c39c3eca5eee40bcdea882772"
  config: "configs/coffee_task.yaml"
