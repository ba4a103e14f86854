# Thesis table 3.1 through rendered images (vision_consensus_rendered): per trial a
# ball position uniform in robot A's workspace (arms at home, so the arm may hide the ball), the
# world's generated ceiling rig of c cameras rendered off-screen (OSMesa, 640x480), the 5x5 unit
# trained on rendered frames + Algorithm 6 per image, each camera's report replaced by a uniform
# random pixel with probability p_o, then consensus by alg7 (the thesis) and robust (ours).
# A cell is a camera count; one rendered frame serves all of `detection_outlier_probs` and both methods
# (common random numbers), so results.csv has one row per (cameras, consensus, detection_outlier_prob) with
# vision_consensus's columns (configs/table_3_1.yaml) plus ball_detections / false_detections
# (the detector's own reports per frame, before outliers are injected).
# Size: rendering is the cost (~280 VGA images/s with the 2 cores free); 2 x 600 frames of 4 and
# 8 cameras are 7200 images, a few minutes on the shared machine, and give every row 600 trials
# (a 30% failure rate +- 3.7% at 95%).
experiment: vision_consensus_rendered
description: "Consensus triangulation under outliers through rendered images (thesis table 3.1)"
seed: 32
trials: 600
sweep:
  cameras: [4, 8]
params:
  detection_outlier_probs: [0.01, 0.05, 0.1, 0.25, 0.5]
  epsilon_px: 4.0
  gross_error_cm: 10.0
  workspace_m: {min: [-0.7, -1.8, 0.85], max: [0.7, -0.9, 1.5]}
  gate_m: {min: [-1.0, -2.4, 0.76], max: [1.0, 2.4, 2.0]}
  robust: {cheirality: true, workspace_gate: true, reverify: true}
  # The detector: trained in prepare() on train_frames rendered frames of the scene's 4 cameras
  # (seeded by train_seed, so every cell has the same one), or `classifier: FILE` from
  # `ttlab train detector --source rendered --out FILE`.
  train_frames: 40
  train_seed: 1
  detector: {high_probability: 0.5, low_probability: 0.2}
reference:
  source: "Thesis table 3.1 (Algorithm 7, simulation)"
  match: [consensus, detection_outlier_prob]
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
plots:
  - {file: error.png, x: detection_outlier_prob, y: error_cm, series: [consensus, cameras], logx: true,
     logy: true, title: "Mean 3D error of reported positions (cm), rendered"}
  - {file: failure.png, x: detection_outlier_prob, y: failure_rate, series: [consensus, cameras], logx: true,
     title: "Failure rate (no position reported), rendered"}
  - {file: gross.png, x: detection_outlier_prob, y: gross_error_rate, series: [consensus, cameras], logx: true,
     title: "Reported positions more than 10 cm off, rendered"}
