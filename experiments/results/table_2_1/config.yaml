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
    - kd: 35
      joint_space_ms: 0.0448
      task_space_ms: 0.7212
    - kd: 70
      joint_space_ms: 0.0642
      task_space_ms: 0.8328
    - kd: 140
      joint_space_ms: 0.1880
      task_space_ms: 1.0764
    - kd: 210
      joint_space_ms: 0.5294
      task_space_ms: 1.4291
    - kd: 280
      joint_space_ms: 0.8686
      task_space_ms: 1.9267
    - kd: 350
      joint_space_ms: 1.2095
      task_space_ms: 2.3173
plots:
  - file: joint_space.png
    x: kd
    y: joint_space_ms
    logy: true
    title: "Joint-space conditioning time vs KD (ours vs thesis table 2.1)"
  - file: task_space.png
    x: kd
    y: task_space_ms
    logy: true
    title: "Task-space conditioning time vs KD (ours vs thesis table 2.1)"
provenance:
  git_commit: "e0599dcac5298bd79e70f1880dbb743f36d0e769"
  config: "configs/table_2_1.yaml"
