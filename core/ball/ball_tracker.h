// Ball tracker: turns the per-frame consensus positions of the vision pipeline (possibly missing,
// possibly outliers — including pairs of wrong detections that happen to agree, which consensus
// alone cannot reject) into one ball trajectory, by gating each position with a forecaster's
// predictive distribution for that frame.
//
// Per frame at time t with a candidate position z: the forecaster predicts N(m, C) for time t
// from the trajectory accepted so far; z is accepted iff (z - m)^T (C + sigma^2 I)^-1 (z - m) <=
// gate_chi2 (chi-square, 3 dof; 16.27 = 99.9%). Until a trajectory exists (bootstrap), the newest
// `bootstrap_frames` candidates must fit one spin-free flight (fitBallState) with at most
// `bootstrap_max_dropped` outliers and rms residual <= bootstrap_max_rms_m; then its inliers start
// the trajectory. After `lost_after` frames without an accepted position the track is dropped and
// the bootstrap starts again (the next flight). Positions in metres, world frame; times seconds.
#pragma once

#include <deque>
#include <memory>
#include <random>
#include <vector>

#include "core/forecast/ball_forecaster.h"
#include "core/forecast/physics_forecaster.h"

namespace ttlab {

struct BallTrackerConfig {
  double noise_std_m = 0.01;   // measurement noise added to the forecaster's covariance
  double gate_chi2 = 16.27;
  int bootstrap_frames = 10;
  int bootstrap_max_dropped = 2;
  double bootstrap_max_rms_m = 0.02;
  int lost_after = 20;
  int forecast_samples = 0;    // samples per gating forecast (sample-based forecasters need >= 2)
  NoSpinFlightModel model;     // for the bootstrap fit
};

class BallTracker {
 public:
  enum class Decision { kMissing, kBootstrapping, kStarted, kAccepted, kRejected };

  // The forecaster must accept grids starting at the newest accepted observation's successor.
  BallTracker(std::shared_ptr<const BallForecaster> forecaster, BallTrackerConfig config = {});

  // One frame (time-ordered). `candidate` may be missing (NaN).
  Decision update(const BallObservation& candidate, std::mt19937_64& rng);

  // The gate for a frame at t_s while tracking: the forecaster's N(m, C) for t_s from the
  // trajectory so far, and S = C + noise_std_m^2 I (m and m^2, world frame). It is kept until the
  // trajectory changes, so that update() of a frame at the same t_s gates with it instead of
  // forecasting again (callers that place a search region first pay for one forecast, not two).
  // gate() asks for no samples, so the forecaster must give moments without them; with
  // forecast_samples > 0 update() forecasts itself instead, drawing from the rng it is given.
  struct Gate {
    double t_s = 0.0;
    Eigen::Vector3d mean_W = Eigen::Vector3d::Zero();
    Eigen::Matrix3d cov_W = Eigen::Matrix3d::Zero();  // S
  };
  const Gate& gate(double t_s);

  // Accepted observations of the current flight, in time order (rejected frames left out).
  const std::vector<BallObservation>& trajectory() const { return trajectory_; }
  bool tracking() const { return !trajectory_.empty(); }
  double lastMahalanobis2() const { return last_d2_; }
  void reset();

 private:
  std::shared_ptr<const BallForecaster> forecaster_;
  BallTrackerConfig config_;
  std::deque<BallObservation> bootstrap_;
  std::vector<BallObservation> trajectory_;
  int frames_since_accept_ = 0;
  double last_d2_ = 0.0;
  Gate forecastGate(double t_s, int samples, std::mt19937_64& rng) const;

  Gate gate_;
  bool gate_current_ = false;  // gate_ is for the present trajectory_ at gate_.t_s
};

}  // namespace ttlab
