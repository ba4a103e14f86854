experiment: vision_consensus_timing
description: "Consensus run time vs cameras (thesis table 3.2)"
seed: 32
trials: 20
sweep:
  consensus: [alg7, robust]
  cameras: [4, 8, 15, 30, 50]
params:
  detection_outlier_prob: 0.1
  pixel_noise_px: 1.3
  epsilon_px: 4.0
  repeats: 200
  workspace_m:
    min: [-0.7, -1.8, 0.85]
    max: [0.7, -0.9, 1.5]
  gate_m:
    min: [-1.0, -2.4, 0.76]
    max: [1.0, 2.4, 2.0]
  rig:
    source: world
reference:
  source: "Thesis table 3.2 (sequential C++ Algorithm 7)"
  rows:
    - consensus: alg7
      cameras: 4
      run_time_ms: 0.001
    - consensus: alg7
      cameras: 8
      run_time_ms: 0.012
    - consensus: alg7
      cameras: 15
      run_time_ms: 0.015
    - consensus: alg7
      cameras: 30
      run_time_ms: 3.02
    - consensus: alg7
      cameras: 50
      run_time_ms: 11.46
plots:
  - file: run_time.png
    x: cameras
    y: run_time_ms
    series: [consensus]
    logx: true
    logy: true
    title: "Consensus run time per frame (ms)"
provenance:
  git_commit: "3d0257953983354188e234e466e3f89ff805ed70"
  config: "configs/table_3_2.yaml"
