# Tracker reliability through the vision pipeline: with 4 cameras and <= 25% outliers the
# tracked stream must have no position > 10 cm off the true ball in 100k frames, with its
# dropped-frame rate reported. One trial = one MuJoCo gun launch with spin from a `ttlab record`
# dataset, cut where the ball reaches the floor; each 180 Hz frame is projected into the world's
# 4-camera ceiling rig, 1.3 px noise, each report replaced by a uniformly random pixel with
# probability detection_outlier_prob and lost with probability detection_miss_prob, robust consensus with the
# play-volume gate, then core/ball/ball_tracker.h gated by the physics forecaster.
# First: ttlab record configs/record_spin.yaml --out data/spin   (2200 launches, ~145 frames each
# until the floor; 800 of them give > 100k frames per cell).
# flights.source: physics uses core/ball_physics flights with up to 200 rad/s of spin instead.
experiment: tracker_reliability
description: "Gross errors (> 10 cm) of the raw consensus stream and the tracked stream"
seed: 61
trials: 800
sweep:
  detection_outlier_prob: [0.05, 0.10, 0.25]
params:
  detection_outlier_prob: 0.05
  detection_miss_prob: 0.05
  pixel_noise_px: 1.3
  epsilon_px: 4.0
  consensus: robust
  gate_m: {min: [-1.0, -2.4, 0.76], max: [1.0, 2.4, 2.0]}
  gross_error_cm: 10.0
  flights: {source: world, dataset: ../data/spin, floor_z_m: 0.1}
  tracker: {forecaster: physics, fit_points: 20, noise_std_m: 0.01, gate_chi2: 16.27,
            bootstrap_frames: 10, bootstrap_max_dropped: 2, bootstrap_max_rms_m: 0.02,
            lost_after: 20}
reference:
  source: "Tracker claim; vision's table_3_1 measures the single-frame gross errors"
  notes: "tracked_gross must be 0 in >= 100k frames per cell; the raw stream has gross errors"
