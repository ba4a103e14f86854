# Thesis figure 2.5 and section 2.2.3: a ball ProMP (D = 3, K = 8: 6 RBFs + linear) learned from
# 80 simulated ball-gun flights (core/ball_physics: drag, Magnus, table bounce) observed at 60 Hz
# with 1 cm noise and 10% missed frames, by Algorithm 1 (map) and Algorithm 2 (em-dirac), both
# from mu_w = 0, Sigma_w = I, Sigma_y = I. Rows: the marginal log-likelihood of the training
# flights after each EM iteration, and the mean error predicting the ball at t = 1.2 s after
# conditioning on the observations of the first 160 ms of 20 test flights.
experiment: promp_ball_em
description: "EM log-likelihood per iteration and ball prediction error, Algorithm 1 vs 2"
seed: 25
trials: 5
sweep:
  method: [map, em-dirac]
params:
  train_flights: 80
  test_flights: 20
  iterations: 20
  num_rbf: 6
  rbf_width: 0.12
  poly_degree: 1
  observation_rate_hz: 60
  noise_m: 0.01
  missing_prob: 0.1
  observe_s: 0.16
  predict_t_s: 1.2
  phase_duration_s: 1.3
  data_seed: 1
reference:
  source: "Thesis section 2.2.3 (80 real ball trajectories): error at t = 1.2 s"
  match: [method]
  rows:
    - {method: map, prediction_error_cm: 10}
    - {method: em-dirac, prediction_error_cm: 50}
plots:
  - {file: log_likelihood.png, x: iteration, y: log_likelihood, series: method,
     title: "Training log-likelihood per EM iteration (Algorithm 1 = map, 2 = em-dirac)"}
  - {file: prediction_error.png, x: iteration, y: prediction_error_cm, series: method,
     title: "Error predicting the ball at 1.2 s from the first 160 ms"}
