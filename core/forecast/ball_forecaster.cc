#include "core/forecast/ball_forecaster.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <numbers>

#include "core/check.h"

namespace ttlab {

double BallForecast::logLikelihood(int k, const Eigen::Vector3d& p_WBall_m,
                                   double floor_m2) const {
  TTLAB_CHECK(k >= 0 && k < numSteps(), "BallForecast::logLikelihood", "step ", k,
              " outside [0, ", numSteps(), ")");
  const Eigen::Matrix3d cov = cov_WBall_m2[k] + floor_m2 * Eigen::Matrix3d::Identity();
  const Eigen::LLT<Eigen::Matrix3d> llt(cov);
  TTLAB_CHECK(llt.info() == Eigen::Success, "BallForecast::logLikelihood",
              "covariance of step ", k, " is not positive definite");
  const Eigen::Vector3d w = llt.matrixL().solve(p_WBall_m - mean_WBall_m[k]);
  const double log_det = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
  return -0.5 * (w.squaredNorm() + log_det + 3.0 * std::log(2.0 * std::numbers::pi));
}

std::vector<BallObservation> SampledTrajectory::observations(int n) const {
  TTLAB_CHECK(n >= 0 && n <= size(), "SampledTrajectory::observations", "n = ", n,
              ", expected 0 <= n <= ", size());
  std::vector<BallObservation> out(n);
  for (int k = 0; k < n; ++k) out[k] = {time(k), p_WBall_m[k]};
  return out;
}

void setMomentsFromSamples(BallForecast* forecast, const Eigen::Matrix3d& extra_cov_m2) {
  const auto& samples = forecast->samples_WBall_m;
  const int n = static_cast<int>(samples.size());
  TTLAB_CHECK(n >= 2, "setMomentsFromSamples", "got ", n, " samples, expected at least 2");
  const int steps = forecast->numSteps();
  forecast->mean_WBall_m.assign(steps, Eigen::Vector3d::Zero());
  forecast->cov_WBall_m2.assign(steps, extra_cov_m2);
  for (int k = 0; k < steps; ++k) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int s = 0; s < n; ++s) mean += samples[s][k];
    mean /= n;
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (int s = 0; s < n; ++s) {
      const Eigen::Vector3d d = samples[s][k] - mean;
      scatter.noalias() += d * d.transpose();
    }
    forecast->mean_WBall_m[k] = mean;
    forecast->cov_WBall_m2[k] += scatter / (n - 1);
  }
}

}  // namespace ttlab
