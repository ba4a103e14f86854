# Safety of the ProMP policy (Algorithm 5) at scale: ordinary gun balls mixed with the balls users
# will throw at a real robot (experiments/lab/policy_safety.h: net_roll, wide, short, long,
# too_fast, topspin, backspin, sidespin, double_bounce, while_returning), one sweep cell per class,
# 910 balls each (10,010 in all). The same ProMP (demonstrations on the ordinary gun) and the best
# table-2.3 policy (re-planning, Gaussian hit-time prior); rendered vision (the world's 4 cameras'
# images, tracked regions, the detector, the consensus and the tracker; `--set
# params.vision.mode=geometric` projects the ball instead); latencies and whole-motion judging as
# configs/table_2_3.yaml. The policy's guards are its likelihood threshold (thesis 2.3.5) and the
# keep-out check of the stroke against the table and the net (policies/promp_policy.h): `refused`
# counts balls it did not move for (refused_threshold, refused_keep_out say why), `dangerous`
# executed trajectories the judge faulted anywhere in the motion, return included (must be 0;
# with 0 of N the 95% upper bound is 3/N, the rule of three).
# Ordinary balls must still be hit at table 2.3's rate: safety bought by refusing them is not.
#
# Seeds: development seed 71, on which the threshold was chosen between table 2.3's old -10 and
# -2 (`--seed 71 --set trials=50 --set 'sweep.log_likelihood_threshold=[-10,-2]'`, whole-motion
# judge and keep-out check): 0 dangerous at both; ordinary balls hit 1.00 at both (success 0.90 at
# -10, 0.88 at -2); the robot moved for 88% of net-roll balls at -10 and 66% at -2, and for 100%
# and 76% of short ones. -2 refuses more of the balls not to chase at no cost on ordinary ones.
# Reporting seed 7171 (`seed:`), held out from that choice, confirms it. The CI test runs seed 717.
# Full run: `ttlab run configs/safety.yaml -j 2` (a whole-machine job on 2 cores).
experiment: table_tennis
description: "Refusals and dangerous trajectories per ball class (ordinary vs balls not to chase)"
seed: 7171
trials: 910
sweep:
  ball_class: [ordinary, net_roll, wide, short, long, too_fast, topspin, backspin, sidespin,
               double_bounce, while_returning]
params:
  policy: promp
  demos: 8
  demo_seed: 1
  # The consistent teacher of table_2_3.yaml (every demonstration hits at mid-stroke, one target
  # region; README "What the demonstrations teach").
  teacher: {swing_min_s: 0.4, swing_max_s: 0.4, follow_s: 0.4, target_sd_m: 0.05,
            flight_time_min_s: 0.55, flight_time_max_s: 0.6}
  basis: {num_rbf: 8, rbf_width: 0.1, poly_degree: 1}
  learning: map
  forecaster: physics
  replanning: true
  hit_prior: gaussian
  log_likelihood_threshold: -2
  replan_interval_s: 0.0166667
  # pixel_noise_px and the detection_* probabilities are geometric mode's stand-ins for the detector.
  vision: {mode: rendered, pixel_noise_px: 1.3, detection_miss_prob: 0.05, detection_outlier_prob: 0.05}
  gun: {speed_mps: 6.0, speed_spread_mps: 0.3, elevation_rad: 0.35, elevation_spread_rad: 0.05}
