# `ttlab record configs/record_vision.yaml --out data/vision`: spinning gun launches with the
# vision pipeline's observations (simulated detections, 1.3 px noise, 5% outliers, from the scene's
# 4 ceiling cameras, consensus triangulation) next to the ground truth.
seed: 3
trajectories: 200
duration_s: 1.5
robot: 0
park_robot: true
world: {timestep_s: 0.001, aerodynamics: true}
gun:
  topspin_radps: {mean: 0.0, uniform: 60.0}
  sidespin_radps: {mean: 0.0, uniform: 40.0}
cameras: {rate_hz: 180, latency_s: 0.008}
vision: {enabled: true, pixel_noise_px: 1.3, detection_outlier_prob: 0.05, epsilon_px: 4.0}
