# `ttlab record configs/record_nospin.yaml --out data/nospin`: the forecasting "nospin" dataset,
# the same gun without spin (thesis section 4.4.1's spin-free simulation).
seed: 2
trajectories: 2200
duration_s: 1.5
robot: 0
park_robot: true
world: {timestep_s: 0.001, aerodynamics: true}
gun:
  muzzle_x_m: {mean: 0.0, uniform: 0.05}
  muzzle_y_m: {mean: 1.6, uniform: 0.05}
  muzzle_z_m: {mean: 1.0, uniform: 0.03}
  speed_mps: {mean: 6.0, uniform: 0.3}
  azimuth_rad: {mean: 0.0, uniform: 0.08}
  elevation_rad: {mean: 0.35, uniform: 0.05}
  topspin_radps: 0.0
  sidespin_radps: 0.0
cameras: {rate_hz: 180, latency_s: 0.0}
vision: {enabled: false}
