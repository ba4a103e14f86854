# Thesis table 3.1: accuracy and failure rate of consensus triangulation as cameras and outliers
# grow (section 3.3.1). Geometric mode: ball positions uniform in robot A's workspace, projected
# into the world's generated ceiling rig of c cameras (sim/camera_rig.h; every camera sees the
# whole workspace, as in the thesis's simulation), 1.3 px pixel noise, each detection replaced
# by a uniform random pixel with probability detection_outlier_prob.
# alg7 is the thesis's Algorithm 7, robust ours (vision/consensus.h; gate_m is the play volume
# over the table; `robust: {cheirality, workspace_gate, reverify}` switch its parts for
# ablations). Failure = no position reported; gross = reported but > 10 cm off.
experiment: vision_consensus
description: "Consensus triangulation under outliers (thesis table 3.1)"
seed: 31
trials: 20000
sweep:
  consensus: [alg7, robust]
  cameras: [4, 8, 15, 30]
  detection_outlier_prob: [0.01, 0.05, 0.1, 0.25, 0.5]
params:
  mode: geometric
  pixel_noise_px: 1.3
  epsilon_px: 4.0
  gross_error_cm: 10.0
  workspace_m: {min: [-0.7, -1.8, 0.85], max: [0.7, -0.9, 1.5]}
  gate_m: {min: [-1.0, -2.4, 0.76], max: [1.0, 2.4, 2.0]}
  robust: {cheirality: true, workspace_gate: true, reverify: true}
  # Also {source: ring, radius_m, height_m, target_m, fovy_deg} or {source: file, file: X.yaml}.
  rig: {source: world}
reference:
  source: "Thesis table 3.1 (Algorithm 7, simulation)"
  rows:
    - {consensus: alg7, cameras: 4, detection_outlier_prob: 0.01, error_cm: 0.71, failure_rate: 0.001}
    - {consensus: alg7, cameras: 4, detection_outlier_prob: 0.05, error_cm: 0.85, failure_rate: 0.005}
    - {consensus: alg7, cameras: 4, detection_outlier_prob: 0.1, error_cm: 0.84, failure_rate: 0.02}
    - {consensus: alg7, cameras: 4, detection_outlier_prob: 0.25, error_cm: 0.79, failure_rate: 0.097}
    - {consensus: alg7, cameras: 4, detection_outlier_prob: 0.5, error_cm: 4.67, failure_rate: 0.377}
    - {consensus: alg7, cameras: 8, detection_outlier_prob: 0.01, error_cm: 0.52, failure_rate: 0.0}
    - {consensus: alg7, cameras: 8, detection_outlier_prob: 0.05, error_cm: 0.53, failure_rate: 0.0}
    - {consensus: alg7, cameras: 8, detection_outlier_prob: 0.1, error_cm: 0.59, failure_rate: 0.0}
    - {consensus: alg7, cameras: 8, detection_outlier_prob: 0.25, error_cm: 0.94, failure_rate: 0.001}
    - {consensus: alg7, cameras: 8, detection_outlier_prob: 0.5, error_cm: 6.84, failure_rate: 0.045}
    - {consensus: alg7, cameras: 15, detection_outlier_prob: 0.01, error_cm: 0.35, failure_rate: 0.0}
    - {consensus: alg7, cameras: 15, detection_outlier_prob: 0.05, error_cm: 0.36, failure_rate: 0.0}
    - {consensus: alg7, cameras: 15, detection_outlier_prob: 0.1, error_cm: 0.37, failure_rate: 0.0}
    - {consensus: alg7, cameras: 15, detection_outlier_prob: 0.25, error_cm: 0.41, failure_rate: 0.0}
    - {consensus: alg7, cameras: 15, detection_outlier_prob: 0.5, error_cm: 4.72, failure_rate: 0.0002}
    - {consensus: alg7, cameras: 30, detection_outlier_prob: 0.01, error_cm: 0.24, failure_rate: 0.0}
    - {consensus: alg7, cameras: 30, detection_outlier_prob: 0.05, error_cm: 0.25, failure_rate: 0.0}
    - {consensus: alg7, cameras: 30, detection_outlier_prob: 0.1, error_cm: 0.25, failure_rate: 0.0}
    - {consensus: alg7, cameras: 30, detection_outlier_prob: 0.25, error_cm: 0.28, failure_rate: 0.0}
    - {consensus: alg7, cameras: 30, detection_outlier_prob: 0.5, error_cm: 0.35, failure_rate: 0.0}
plots:
  - {file: error.png, x: detection_outlier_prob, y: error_cm, series: [consensus, cameras], logx: true,
     logy: true, title: "Mean 3D error of reported positions (cm)"}
  - {file: failure.png, x: detection_outlier_prob, y: failure_rate, series: [consensus, cameras], logx: true,
     title: "Failure rate (no position reported)"}
  - {file: gross.png, x: detection_outlier_prob, y: gross_error_rate, series: [consensus, cameras], logx: true,
     title: "Reported positions more than 10 cm off"}
