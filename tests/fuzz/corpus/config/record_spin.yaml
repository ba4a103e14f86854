# `ttlab record configs/record_spin.yaml --out data/spin`: the forecasting "spin" dataset, gun
# launches with topspin and sidespin (thesis section 4.4: 2000 training + 200 test trajectories;
# record 2200 and split by trajectory id). Both arms are parked so the flights are undisturbed.
seed: 1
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
  topspin_radps: {mean: 0.0, uniform: 60.0}
  sidespin_radps: {mean: 0.0, uniform: 40.0}
cameras: {rate_hz: 180, latency_s: 0.0}
vision: {enabled: false}
