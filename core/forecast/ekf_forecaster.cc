#include "core/forecast/ekf_forecaster.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "core/check.h"

namespace ttlab {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

}  // namespace

BallEkf::BallEkf(EkfConfig config) : config_(std::move(config)) {
  const char* where = "BallEkf";
  config_.model.ball.validate(where);
  TTLAB_CHECK(config_.noise_std_m > 0, where, "noise_std_m = ", config_.noise_std_m,
              ", expected > 0");
  TTLAB_CHECK(config_.accel_noise_m2_s3 >= 0, where, "accel_noise_m2_s3 = ",
              config_.accel_noise_m2_s3, ", expected >= 0");
  TTLAB_CHECK(config_.gate_chi2 > 0, where, "gate_chi2 = ", config_.gate_chi2, ", expected > 0");
  TTLAB_CHECK(config_.init_points >= 4, where, "init_points = ", config_.init_points,
              ", expected >= 4");
  TTLAB_CHECK(config_.reinit_after >= 1, where, "reinit_after = ", config_.reinit_after,
              ", expected >= 1");
  pending_.reserve(std::max(config_.init_points, config_.reinit_after));
}

bool BallEkf::initialiseFrom(const std::vector<BallObservation>& obs) {
  StateFitOptions fit_options;
  fit_options.fit_points = static_cast<int>(obs.size());
  fit_options.noise_std_m = config_.noise_std_m;
  const BallStateFit fit = fitBallState(config_.model, obs, fit_options);
  // A fit that had to drop a third of its points, or leaves residuals well above the noise, is
  // not one ball flight (yet).
  if (fit.dropped * 3 > static_cast<int>(obs.size()) ||
      fit.rms_residual_m > 2.5 * config_.noise_std_m) {
    return false;
  }
  x_ = config_.model.propagate(fit.x, obs.back().t_s - fit.t_s);
  // Covariance at the last observation: the fit's, carried by the flight's Jacobian.
  Matrix6d F;
  for (int j = 0; j < 6; ++j) {
    const double h = 1e-6;
    Vector6d xp = fit.x, xm = fit.x;
    xp[j] += h;
    xm[j] -= h;
    F.col(j) = (config_.model.propagate(xp, obs.back().t_s - fit.t_s) -
                config_.model.propagate(xm, obs.back().t_s - fit.t_s)) /
               (2 * h);
  }
  P_ = F * fit.cov * F.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
  t_s_ = obs.back().t_s;
  initialised_ = true;
  return true;
}

void BallEkf::predict(double dt_s) {
  if (dt_s <= 0.0) return;
  const Vector6d x0 = x_;
  x_ = config_.model.propagate(x0, dt_s);
  Matrix6d F;
  for (int j = 0; j < 6; ++j) {
    const double h = 1e-6;
    Vector6d xp = x0, xm = x0;
    xp[j] += h;
    xm[j] -= h;
    F.col(j) = (config_.model.propagate(xp, dt_s) - config_.model.propagate(xm, dt_s)) / (2 * h);
  }
  // Discrete white-noise acceleration model.
  const double q = config_.accel_noise_m2_s3;
  Matrix6d Q = Matrix6d::Zero();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  Q.topLeftCorner<3, 3>() = q * dt_s * dt_s * dt_s / 3.0 * I;
  Q.topRightCorner<3, 3>() = q * dt_s * dt_s / 2.0 * I;
  Q.bottomLeftCorner<3, 3>() = q * dt_s * dt_s / 2.0 * I;
  Q.bottomRightCorner<3, 3>() = q * dt_s * I;
  P_ = F * P_ * F.transpose() + Q;
  P_ = 0.5 * (P_ + P_.transpose());
}

BallEkf::Update BallEkf::update(const BallObservation& z) {
  TTLAB_CHECK(std::isfinite(z.t_s), "BallEkf::update", "observation time is not finite");
  last_d2_ = std::numeric_limits<double>::quiet_NaN();
  if (!initialised_) {
    if (!z.valid()) return Update::kInitialising;
    pending_.push_back(z);
    if (static_cast<int>(pending_.size()) < config_.init_points) return Update::kInitialising;
    if (!initialiseFrom(pending_)) pending_.erase(pending_.begin());
    else pending_.clear();
    return initialised_ ? Update::kAccepted : Update::kInitialising;
  }
  TTLAB_CHECK(z.t_s >= t_s_ - 1e-9, "BallEkf::update", "observation at ", z.t_s,
              " s precedes the filter time ", t_s_, " s");
  predict(z.t_s - t_s_);
  t_s_ = std::max(t_s_, z.t_s);
  if (!z.valid()) return Update::kMissing;
  const Eigen::Vector3d nu = z.p_WBall_m - x_.head<3>();
  const double r = config_.noise_std_m * config_.noise_std_m;
  const Eigen::Matrix3d S = P_.topLeftCorner<3, 3>() + r * Eigen::Matrix3d::Identity();
  const Eigen::LLT<Eigen::Matrix3d> llt(S);
  last_d2_ = nu.dot(llt.solve(nu));
  if (!(last_d2_ <= config_.gate_chi2)) {
    ++rejected_total_;
    pending_.push_back(z);
    if (static_cast<int>(pending_.size()) >= config_.reinit_after) {
      std::vector<BallObservation> recent = pending_;
      pending_.clear();
      if (static_cast<int>(recent.size()) >= 4 && initialiseFrom(recent)) {
        return Update::kReinitialised;
      }
    }
    return Update::kRejected;
  }
  pending_.clear();
  // K = P H^T S^-1 with H = [I 0].
  const Eigen::Matrix<double, 6, 3> PHt = P_.leftCols<3>();
  const Eigen::Matrix<double, 6, 3> K = llt.solve(PHt.transpose()).transpose();
  x_ += K * nu;
  Eigen::Matrix<double, 6, 6> IKH = Matrix6d::Identity();
  IKH.leftCols<3>() -= K;
  P_ = IKH * P_ * IKH.transpose() + r * K * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
  return Update::kAccepted;
}

EkfForecaster::EkfForecaster(EkfConfig config) : config_(std::move(config)) {
  BallEkf check(config_);  // validates the config
}

BallForecast EkfForecaster::forecast(std::span<const BallObservation> observations,
                                     const ForecastGrid& grid, int num_samples,
                                     std::mt19937_64& rng) const {
  BallEkf ekf(config_);
  for (const auto& o : observations) ekf.update(o);
  TTLAB_CHECK(ekf.initialised(), "EkfForecaster::forecast", "the filter needs ",
              config_.init_points, " valid observations to start");
  return propagateStateForecast(config_.model, ekf.time_s(), ekf.state(), ekf.covariance(), grid,
                                num_samples, rng);
}

}  // namespace ttlab
