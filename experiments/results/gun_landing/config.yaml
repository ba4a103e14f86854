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
  - file: landing.png
    x: topspin_radps
    y: landed_rate
    title: "First bounce on the served half vs topspin range"
provenance:
  git_commit: "4bb55fe1b35d5fcde966f95eeadc34b33b5a24db"
  config: "configs/gun_landing.yaml"
