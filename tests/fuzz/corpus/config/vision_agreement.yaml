# Rendered vs geometric vision on the same recorded flights: fig 4.3's spin data set is geometric
# vision whose noise, gaps and outliers are meant to match rendered vision's statistics; a
# rendered subset shows whether the two agree. One trial = one 180 Hz frame of a MuJoCo gun flight with
# spin: trial t is frame t mod 270 of flight t div 270 (frames past the floor are empty trials), so
# trials = 40 flights x 270 = 10800. Cell `rendered`: the scene as recorded (arms parked, gun at the
# launch), the 4 ceiling cameras rendered, the 5x5 unit + Algorithm 6 (trained in prepare() on 40
# rendered frames, as table_3_1_rendered), robust consensus. Cell `rendered_region`: the same, but
# each camera renders and searches only the tracked region around the gating forecast (full frames
# for the first 10 frames of a flight; experiments/runners/vision_agreement.cc). Cell `geometric`:
# experiments/lab/forecast_vision.h with the values meant for fig_4_3's spin dataset (1.3 px, 5%
# outliers, 5% misses). Columns: see experiments/runners/vision_agreement.cc.
# First: ttlab record configs/record_spin.yaml --out data/spin   (or --set params.recorded=DIR)
experiment: vision_agreement
description: "Rendered vs geometric vision on recorded spin flights"
seed: 71
trials: 10800
sweep:
  pipeline: [rendered, rendered_region, geometric]
params:
  pipeline: rendered
  recorded: ../data/spin
  floor_z_m: 0.1
  first_flight: 0
  max_frames: 270
  frame_stride: 1
  outlier_px: 10.0
  gross_error_cm: 10.0
  vision: {pixel_noise_px: 1.3, detection_outlier_prob: 0.05, detection_miss_prob: 0.05, epsilon_px: 4.0, consensus: robust,
           gate_m: {min: [-1.0, -2.4, 0.76], max: [1.0, 2.4, 2.0]}}
  region: {margin_px: 6.0, min_px: 24, history_noise_m: 0.005, history_seed: 1}
  train_frames: 40
  train_seed: 1
  detector: {high_probability: 0.5, low_probability: 0.2}
reference:
  source: "Fig 4.3 spin dataset: the geometric vision should match rendered statistics"
  notes: "fit_* columns: the geometric parameters that would reproduce each row"
