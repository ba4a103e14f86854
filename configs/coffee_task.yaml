# The whole coffee task of thesis section 2.4.2 (fig. 2.8) as a sequence of three primitives:
# pour the beans into the grinder's hopper, hold the scoop under its spout while the grounds fall,
# pour the grounds into the brewing chamber (experiments/runners/coffee_task.cc, models/
# coffee_task.xml). One ProMP per primitive learned (Algorithm 1, MAP) from 12 of the teacher's
# demonstrations at grinder and machine placements around the nominal ones; each trial places
# both anew (1 cm sd), starts each primitive at the current joints (joint-space conditioning) and
# adapts it (Algorithm 3) to the grinder's position and to the machine's as the cameras report
# its ball (geometric vision, 1.3 px). The thesis gives no numbers for the whole task (no
# reference: section). The demonstrator's baseline: `--set params.policy=teacher`.
#
# Seeds: development seed 11 (the teacher's shape, the demonstrations' number and the basis were
# chosen on it; MAP is the thesis's method), reporting seed 31 (`seed:`). Seed 29 was the first
# reporting seed, but one choice was not made blind to it: that the demonstrations start from
# varied rest postures (start_sd_rad, as the trials do) came from looking at its failed trials,
# where a start a few hundredths of a radian off the demonstrations' single start made joint-space
# conditioning throw the weights away. So 29 is no longer reported.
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
  basis: {num_rbf: 20, rbf_width: 0.03, poly_degree: 1}
  teacher:
    pour_beans: {aim_sd_m: 0.003, height_sd_m: 0.005, tilt_sd_rad: 0.05}
    place: {aim_sd_m: 0.003, height_sd_m: 0.003, below_exit_m: 0.05}
    pour_grounds: {aim_sd_m: 0.003, height_sd_m: 0.005, tilt_sd_rad: 0.05}
  grinder: {grind_delay_s: 0.3, release_interval_s: 0.08}
  grinder_m: [-0.40, -1.25, 0.75]
  machine_m: [0.0, -1.11, 0.75]
  demo_spread_m: 0.03
  placement_sd_m: 0.01
  start_sd_rad: 0.02
  target_sd_m: 0.003
  settle_s: 1.0
  vision: {mode: geometric, pixel_noise_px: 1.3, frames: 30, report_noise_m: 0.0}
