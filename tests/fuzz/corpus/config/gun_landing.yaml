# Where the ball gun's balls go in the MuJoCo world (sim/episode.h, geometry only, dt 2 ms): the
# rate of first bounces on the served half, net and racket contacts with robot a holding its home
# posture, against the launch spin. The thesis's gun served the robot's half every time; its
# settings are not published, so there is no reference row.
experiment: gun_landing
description: "Gun launches: landing on the served half, net and home-racket contacts vs spin"
seed: 3
trials: 200
sweep:
  topspin_radps: [0, 30, 60]
params:
  timestep_s: 0.002
  posture: home
  speed_mps: 6.0
  sidespin_radps: 20
plots:
  - {file: landing.png, x: topspin_radps, y: landed_rate, title: "First bounce on the served half vs topspin range"}
