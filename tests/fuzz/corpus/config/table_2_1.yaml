# Thesis table 2.1: latency of the ProMP adaptation operators for D = 7 and KD = 35..350.
# Joint space: conditioning on an exact joint state (eqs. 2.9-2.10). Task space: Laplace
# approximation (Algorithm 3) through the Barrett WAM kinematics, target 8 cm from the racket's
# mean position with 1 cm uncertainty, then eqs. 2.9-2.10. Each trial times one call of each with
# std::chrono::steady_clock; the Google Benchmark numbers (build/bin/promp_bench) are steadier.
# Run with -j 1: parallel trials share the CPU and inflate each other's times.
experiment: promp_latency
description: "ProMP conditioning latency vs KD (thesis table 2.1)"
seed: 1
trials: 1000
sweep:
  kd: [35, 70, 140, 210, 280, 350]
params:
  model_seed: 2020
  target_offset_m: 0.08
reference:
  source: "Thesis table 2.1 (Intel i7-6500U laptop, mean of 1000 runs)"
  rows:
    - {kd: 35, joint_space_ms: 0.0448, task_space_ms: 0.7212}
    - {kd: 70, joint_space_ms: 0.0642, task_space_ms: 0.8328}
    - {kd: 140, joint_space_ms: 0.1880, task_space_ms: 1.0764}
    - {kd: 210, joint_space_ms: 0.5294, task_space_ms: 1.4291}
    - {kd: 280, joint_space_ms: 0.8686, task_space_ms: 1.9267}
    - {kd: 350, joint_space_ms: 1.2095, task_space_ms: 2.3173}
plots:
  - {file: joint_space.png, x: kd, y: joint_space_ms, logy: true,
     title: "Joint-space conditioning time vs KD (ours vs thesis table 2.1)"}
  - {file: task_space.png, x: kd, y: task_space_ms, logy: true,
     title: "Task-space conditioning time vs KD (ours vs thesis table 2.1)"}
