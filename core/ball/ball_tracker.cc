#include "core/ball/ball_tracker.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "core/check.h"

namespace ttlab {

BallTracker::BallTracker(std::shared_ptr<const BallForecaster> forecaster, BallTrackerConfig config)
    : forecaster_(std::move(forecaster)), config_(std::move(config)) {
  const char* where = "BallTracker";
  TTLAB_CHECK(forecaster_ != nullptr, where, "no forecaster");
  TTLAB_CHECK(config_.noise_std_m > 0, where, "noise_std_m = ", config_.noise_std_m,
              ", expected > 0");
  TTLAB_CHECK(config_.gate_chi2 > 0, where, "gate_chi2 = ", config_.gate_chi2, ", expected > 0");
  TTLAB_CHECK(config_.bootstrap_frames >= 4 + config_.bootstrap_max_dropped, where,
              "bootstrap_frames = ", config_.bootstrap_frames,
              ", expected >= 4 + bootstrap_max_dropped");
  TTLAB_CHECK(config_.lost_after >= 1, where, "lost_after = ", config_.lost_after,
              ", expected >= 1");
}

void BallTracker::reset() {
  bootstrap_.clear();
  trajectory_.clear();
  frames_since_accept_ = 0;
  gate_current_ = false;
}

const BallTracker::Gate& BallTracker::gate(double t_s) {
  TTLAB_CHECK(tracking(), "BallTracker::gate", "no trajectory to forecast from at t = ", t_s, " s");
  if (gate_current_ && gate_.t_s == t_s) return gate_;
  // No samples are asked for, so nothing is drawn: the engine only fills the signature.
  std::mt19937_64 unused_rng(0);
  gate_ = forecastGate(t_s, 0, unused_rng);
  gate_current_ = true;
  return gate_;
}

BallTracker::Gate BallTracker::forecastGate(double t_s, int samples, std::mt19937_64& rng) const {
  const ForecastGrid grid{t_s, 1.0, 1};
  const BallForecast f = forecaster_->forecast(trajectory_, grid, samples, rng);
  return {t_s, f.mean_WBall_m[0],
          f.cov_WBall_m2[0] +
              config_.noise_std_m * config_.noise_std_m * Eigen::Matrix3d::Identity()};
}

BallTracker::Decision BallTracker::update(const BallObservation& z, std::mt19937_64& rng) {
  last_d2_ = std::numeric_limits<double>::quiet_NaN();
  if (tracking()) {
    ++frames_since_accept_;
    if (frames_since_accept_ > config_.lost_after) reset();
  }
  if (!z.valid()) return Decision::kMissing;

  if (!tracking()) {
    bootstrap_.push_back(z);
    while (static_cast<int>(bootstrap_.size()) > config_.bootstrap_frames) bootstrap_.pop_front();
    if (static_cast<int>(bootstrap_.size()) < config_.bootstrap_frames) {
      return Decision::kBootstrapping;
    }
    const std::vector<BallObservation> window(bootstrap_.begin(), bootstrap_.end());
    StateFitOptions options;
    options.fit_points = config_.bootstrap_frames;
    options.noise_std_m = config_.noise_std_m;
    const BallStateFit fit = fitBallState(config_.model, window, options);
    if (fit.dropped > config_.bootstrap_max_dropped ||
        fit.rms_residual_m > config_.bootstrap_max_rms_m) {
      return Decision::kBootstrapping;
    }
    // Keep the window's observations that the fitted flight explains.
    std::vector<Eigen::Vector3d> p;
    for (const auto& o : window) {
      const Eigen::Vector3d pred = config_.model.propagate(fit.x, o.t_s - fit.t_s).head<3>();
      if (o.t_s >= fit.t_s - 1e-9 &&
          (pred - o.p_WBall_m).norm() <= 4.0 * config_.noise_std_m) {
        trajectory_.push_back(o);
      }
    }
    bootstrap_.clear();
    frames_since_accept_ = 0;
    gate_current_ = false;
    if (trajectory_.empty()) return Decision::kBootstrapping;
    return Decision::kStarted;
  }

  const Gate g = config_.forecast_samples > 0
                     ? forecastGate(z.t_s, config_.forecast_samples, rng)
                     : gate(z.t_s);
  const Eigen::Vector3d nu = z.p_WBall_m - g.mean_W;
  const Eigen::LLT<Eigen::Matrix3d> llt(g.cov_W);
  last_d2_ = nu.dot(llt.solve(nu));
  if (!(last_d2_ <= config_.gate_chi2)) return Decision::kRejected;
  trajectory_.push_back(z);
  gate_current_ = false;
  frames_since_accept_ = 0;
  return Decision::kAccepted;
}

}  // namespace ttlab
