# Thesis table 2.1's operators for D = 7 and KD = 35..350, checked for what they compute. Joint
# space: conditioning on the arm's joint state (eqs. 2.9-2.10); the conditioned mean must reproduce
# it but for the sensor noise's share (joint_residual_rad). Task space: Laplace approximation (Algorithm 3) through
# the Barrett WAM kinematics, target 8 cm from the racket's mean position with 1 cm uncertainty,
# then eqs. 2.9-2.10; task_residual_m is how far the conditioned racket mean stays from the target.
# The table's times are Google Benchmark's: build/bin/promp_bench (BM_ConditionJointSpace/KD,
# BM_ConditionTaskSpace/KD), recorded by experiments/bench/record.sh; the reference rows below are
# the thesis's times, which the headline table sets beside the benchmark's.
experiment: promp_conditioning_accuracy
description: "ProMP conditioning residuals vs KD (thesis table 2.1's operators)"
seed: 1
trials: 1000
sweep:
  kd: [35, 70, 140, 210, 280, 350]
params:
  model_seed: 2020
  target_offset_m: 0.08
reference:
  source: "Thesis table 2.1 (Intel i7-6500U laptop, mean of 1000 runs); ours: build/bin/promp_bench"
  rows:
    - {kd: 35, joint_space_ms: 0.0448, task_space_ms: 0.7212}
    - {kd: 70, joint_space_ms: 0.0642, task_space_ms: 0.8328}
    - {kd: 140, joint_space_ms: 0.1880, task_space_ms: 1.0764}
    - {kd: 210, joint_space_ms: 0.5294, task_space_ms: 1.4291}
    - {kd: 280, joint_space_ms: 0.8686, task_space_ms: 1.9267}
    - {kd: 350, joint_space_ms: 1.2095, task_space_ms: 2.3173}
plots:
  - {file: task_residual.png, x: kd, y: task_residual_m, reference: false,
     title: "Task-space conditioning: conditioned racket mean to target (m) vs KD"}
