# The rows of the top README's headline table (`ttlab docs` fills it). Each row names a thesis
# artefact, the result folder under experiments/results/ and the config whose `reference:` holds
# the thesis's value, the sweep cell (`row`) and the column shown. A row whose folder is not
# recorded yet shows the thesis's value and "not recorded yet". A timing row names a benchmark
# instead (`bench`: experiments/results/bench/<bench>.json, `benchmark`: its name there): ours is
# its median CPU time in ms.
rows:
  - {artefact: "Table 2.1: joint-space conditioning, KD = 350 (ms)", bench: promp_bench,
     benchmark: BM_ConditionJointSpace/350, config: configs/table_2_1.yaml, row: {kd: 350},
     column: joint_space_ms}
  - {artefact: "Table 2.1: task-space conditioning, KD = 350 (ms)", bench: promp_bench,
     benchmark: BM_ConditionTaskSpace/350, config: configs/table_2_1.yaml, row: {kd: 350},
     column: task_space_ms}
  - {artefact: "Section 2.2.3: ball ProMP prediction error at 1.2 s, Algorithm 1 (cm)",
     result: fig_2_5, config: configs/fig_2_5.yaml, row: {method: map, iteration: 20},
     column: prediction_error_cm}
  - {artefact: "Table 2.2: coffee pour, validation success from 2 demonstrations (MAP)",
     result: table_2_2, config: configs/table_2_2.yaml,
     row: {demos: 2, learning: map, vision.report_noise_m: 0}, column: validation_success}
  - {artefact: "Table 2.2: coffee pour, validation success from 5 demonstrations (MAP)",
     result: table_2_2, config: configs/table_2_2.yaml,
     row: {demos: 5, learning: map, vision.report_noise_m: 0}, column: validation_success}
  - {artefact: "Table 2.3: hit rate, re-planning + Gaussian prior", result: table_2_3,
     config: configs/table_2_3.yaml, row: {replanning: true, hit_prior: gaussian}, column: hit_rate}
  - {artefact: "Table 2.3: success rate, re-planning + Gaussian prior", result: table_2_3,
     config: configs/table_2_3.yaml, row: {replanning: true, hit_prior: gaussian},
     column: success_rate}
  - {artefact: "Table 3.1: 3D error, Algorithm 7, 4 cameras, 10% outliers (cm)", result: table_3_1,
     config: configs/table_3_1.yaml, row: {consensus: alg7, cameras: 4, detection_outlier_prob: 0.1},
     column: error_cm}
  - {artefact: "Table 3.1: failure rate, Algorithm 7, 4 cameras, 50% outliers", result: table_3_1,
     config: configs/table_3_1.yaml, row: {consensus: alg7, cameras: 4, detection_outlier_prob: 0.5},
     column: failure_rate}
  - {artefact: "Table 3.2: consensus time, Algorithm 7, 30 cameras (ms)", bench: vision_bench,
     benchmark: BM_Consensus/30, config: configs/table_3_2.yaml,
     row: {consensus: alg7, cameras: 30}, column: run_time_ms}
  - {artefact: "Section 4.4.4: hit rate with the ball ProMP (trained gun)", result: ball_models,
     config: configs/ball_models.yaml, row: {forecaster: promp, gun.muzzle_x_m: 0.0},
     column: hit_rate}
  - {artefact: "Section 4.4.4: hit rate with the TVAE (trained gun)", result: ball_models,
     config: configs/ball_models.yaml, row: {forecaster: tvae, gun.muzzle_x_m: 0.0},
     column: hit_rate}
