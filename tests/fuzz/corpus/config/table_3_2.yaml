# Thesis table 3.2's frames: one consensus triangulation vs the number of cameras, 10% outliers.
# Each trial is one frame; the results count what the consensus keeps: its supporters against the
# reports that are the ball (outliers_kept, inliers_dropped), and whether it found a point.
# The table's run times are Google Benchmark's: build/bin/vision_bench (BM_Consensus/CAMERAS =
# alg7, BM_ConsensusRobust/CAMERAS), recorded by experiments/bench/record.sh; the reference rows
# below are the thesis's times, which the headline table sets beside the benchmark's.
experiment: vision_consensus_support
description: "What one consensus call keeps vs cameras (thesis table 3.2's frames)"
seed: 32
trials: 2000
sweep:
  consensus: [alg7, robust]
  cameras: [4, 8, 15, 30, 50]
params:
  detection_outlier_prob: 0.1
  pixel_noise_px: 1.3
  epsilon_px: 4.0
  workspace_m: {min: [-0.7, -1.8, 0.85], max: [0.7, -0.9, 1.5]}
  gate_m: {min: [-1.0, -2.4, 0.76], max: [1.0, 2.4, 2.0]}
  # Also {source: ring, radius_m, height_m, target_m, fovy_deg} or {source: file, file: X.yaml}.
  rig: {source: world}
reference:
  source: "Thesis table 3.2 (sequential C++ Algorithm 7); ours: build/bin/vision_bench"
  rows:
    - {consensus: alg7, cameras: 4, run_time_ms: 0.001}
    - {consensus: alg7, cameras: 8, run_time_ms: 0.012}
    - {consensus: alg7, cameras: 15, run_time_ms: 0.015}
    - {consensus: alg7, cameras: 30, run_time_ms: 3.02}
    - {consensus: alg7, cameras: 50, run_time_ms: 11.46}
plots:
  - {file: outliers_kept.png, x: cameras, y: outliers_kept, series: [consensus], logx: true,
     reference: false, title: "Outlier reports among the consensus's supporters per frame"}
