# Thesis figure 2.7 (section 2.4.1): convergence of the MAP estimates to a known reference ProMP
# that contradicts the prior: K = 5, D = 4, DoF 3 = DoF 1 + DoF 2 and DoF 4 = DoF 1 - DoF 2.
# Errors are Frobenius norms relative to the reference's own: mean (mu_w), variability (the
# diagonal K x K blocks of Sigma_w) and correlation (the off-diagonal blocks). The thesis instead
# normalises each curve to [0, 1]; the shapes compare, the scales do not.
experiment: promp_parameter_convergence
description: "ProMP parameter error vs demonstrations, adversarial 4-DoF reference (figure 2.7)"
seed: 27
trials: 10
sweep:
  demos: [2, 5, 10, 20, 50, 100, 200, 500]
params:
  method: map
  samples_per_demo: 100
  noise_sd: 0.01
  iterations: 100
  model_seed: 7
reference:
  source: "Thesis figure 2.7 (no published numbers)"
  notes: "All errors fall towards zero; the correlation error converges last."
plots:
  - {file: mean_error.png, x: demos, y: mean_error, logx: true, title: "Relative error of mu_w"}
  - {file: variability_error.png, x: demos, y: variability_error, logx: true,
     title: "Relative error of the diagonal blocks of Sigma_w"}
  - {file: correlation_error.png, x: demos, y: correlation_error, logx: true,
     title: "Relative error of the off-diagonal blocks of Sigma_w"}
