// Ball ProMP forecaster (thesis sections 2.2.3 and 4.4.4): a ProMP over ball positions (D = 3,
// K = 8 basis functions by default) learned with Algorithm 1 (EM, MAP prior; core/promp/promp_learning.h)
// from recorded flights of one ball gun, conditioned on the observations of the present flight.
//
// Time and phase: a flight's phase is z = (t - t_launch) / span_s, one fixed time scale for every
// flight (a ball's flight is not a time-stretched copy of another, so there is no per-flight
// duration to estimate). Training flights carry their launch time (SampledTrajectory::t0_s is the
// launch, entry k is at t0_s + k dt). At forecast time the launch time is unknown: the model
// takes the launch lead (time from the launch to the first valid observation) in
// [0, max_launch_lead_s] that maximises the ProMP's exact marginal log-likelihood of the
// observations (ProMP::logLikelihood, w integrated out), searched on a coarse grid and refined
// around its best point. The thesis does not say how it aligned the ball ProMP in time.
//
// Conditioning: the weights are conditioned on each valid observation in time order with the
// learned Sigma_y (ProMP::conditionJoint, eqs. 2.9-2.10). An observation whose squared
// Mahalanobis distance under the current predictive N(Phi mu_w, Phi Sigma_w Phi^T + Sigma_y)
// exceeds gate_chi2 is rejected as an outlier; if any is, the launch time is searched again
// without the rejected ones and the conditioning repeated.
// The forecast at each grid time is that predictive (it includes Sigma_y, which also holds the
// learned misfit of K basis functions to a bouncing flight); samples are whole trajectories
// Phi w + eps with w from the conditioned weights.
//
// Span: grid times must lie within the model's phase range, z <= 1 + span_margin (the basis
// beyond the training data is an extrapolation the model knows nothing about); the forecaster
// throws std::invalid_argument otherwise. Frames and units as core/forecast/ball_forecaster.h.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/forecast/ball_forecaster.h"
#include "core/promp/basis_functions.h"
#include "core/promp/promp.h"
#include "core/promp/promp_learning.h"

namespace ttlab {

struct BallProMPConfig {
  // K = 12 RBFs + constant + linear term = 14 (the linear term carries the near-constant
  // velocity along the table). Section 2.2.3's K = 8 cannot follow the table bounce: on 1.2 s
  // flights it predicts the hitting region with ~7 cm mean error (thesis, real data: ~10 cm),
  // K = 14 with < 5 cm (tests/core/forecast/promp_ball_forecaster_test.cc).
  BasisConfig basis{.num_rbf = 12, .rbf_width = 0.05, .poly_degree = 1};
  double span_s = 1.2;              // time of phase z = 1 after the launch
  double span_margin = 0.0;         // grid times may reach z = 1 + span_margin
  double max_launch_lead_s = 0.1;   // first valid observation at most this after the launch
  double lead_coarse_step_s = 0.005;
  double lead_fine_step_s = 0.001;
  double gate_chi2 = 16.27;         // 3 dof, 99.9%
  int min_observations = 3;         // valid observations needed for a forecast
  LearningOptions learning{.method = LearningMethod::kMap, .max_iterations = 200};
};

class BallProMPForecaster final : public BallForecaster {
 public:
  // Learns from `flights` (each t0_s = its launch time; entries past span_s are not used; NaN =
  // missing). Throws std::invalid_argument for fewer than 2 flights or a flight without valid
  // positions inside the span.
  static BallProMPForecaster train(std::span<const SampledTrajectory> flights,
                                   const BallProMPConfig& config,
                                   LearningReport* report = nullptr);
  // A given ProMP (D = 3) with the config's time scale and search settings.
  BallProMPForecaster(ProMP promp, const BallProMPConfig& config);

  std::string name() const override { return "promp"; }
  BallForecast forecast(std::span<const BallObservation> observations, const ForecastGrid& grid,
                        int num_samples, std::mt19937_64& rng) const override;

  // The launch time the model infers from `observations` (the time-alignment step of forecast()).
  double estimateLaunchTime(std::span<const BallObservation> observations) const;

  const ProMP& promp() const { return promp_; }
  const BallProMPConfig& config() const { return config_; }

 private:
  double logLikelihoodAt(std::span<const BallObservation> valid, double t_launch_s) const;

  ProMP promp_;
  BallProMPConfig config_;
};

}  // namespace ttlab
