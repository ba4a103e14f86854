// Extended Kalman filter on the spin-free flight model of core/forecast/physics_forecaster.h, with outlier
// gating, and the forecaster that runs it over the observations and propagates its final state.
//
// State x = (p_WBall m, v_WBall m/s), covariance P (6x6). Prediction over dt: x <- f(x, dt)
// (drag flight + table bounce), P <- F P F^T + Q, with F the central-difference Jacobian of f and
// Q the white-acceleration process noise of spectral density accel_noise_m2_s3 (it absorbs the
// unmodelled spin). Update with a position z: innovation nu = z - p, S = P_pp + R (R = sigma^2 I);
// the observation is rejected when nu^T S^-1 nu exceeds gate_chi2 (chi-square, 3 dof; 16.27 is
// the 99.9% quantile). After `reinit_after` consecutive rejections the filter assumes it has lost
// the ball and re-initialises from those observations.
// Initialisation: fitBallState (polynomial, physics-refined) on the first init_points valid
// observations. Joseph-form covariance update, symmetrised.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/forecast/ball_forecaster.h"
#include "core/forecast/physics_forecaster.h"

namespace ttlab {

struct EkfConfig {
  NoSpinFlightModel model;
  double noise_std_m = 0.01;
  double accel_noise_m2_s3 = 0.1;
  double gate_chi2 = 16.27;
  int init_points = 12;
  int reinit_after = 8;
};

class BallEkf {
 public:
  enum class Update { kInitialising, kAccepted, kRejected, kMissing, kReinitialised };

  explicit BallEkf(EkfConfig config = {});

  // Processes one frame (observations in time order). Missing observations only advance time.
  Update update(const BallObservation& observation);
  bool initialised() const { return initialised_; }
  double time_s() const { return t_s_; }
  const Eigen::Matrix<double, 6, 1>& state() const { return x_; }
  const Eigen::Matrix<double, 6, 6>& covariance() const { return P_; }
  // Squared Mahalanobis distance of the last update's innovation (NaN if none).
  double lastMahalanobis2() const { return last_d2_; }
  int rejected() const { return rejected_total_; }
  const EkfConfig& config() const { return config_; }

 private:
  void predict(double dt_s);
  bool initialiseFrom(const std::vector<BallObservation>& obs);

  EkfConfig config_;
  bool initialised_ = false;
  double t_s_ = 0.0;
  Eigen::Matrix<double, 6, 1> x_ = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> P_ = Eigen::Matrix<double, 6, 6>::Identity();
  std::vector<BallObservation> pending_;  // initialisation or re-initialisation buffer
  double last_d2_ = 0.0;
  int rejected_total_ = 0;
};

class EkfForecaster final : public BallForecaster {
 public:
  explicit EkfForecaster(EkfConfig config = {});
  std::string name() const override { return "ekf"; }
  // grid.t0_s must not precede the last observation's time.
  BallForecast forecast(std::span<const BallObservation> observations, const ForecastGrid& grid,
                        int num_samples, std::mt19937_64& rng) const override;
  const EkfConfig& config() const { return config_; }

 private:
  EkfConfig config_;
};

}  // namespace ttlab
