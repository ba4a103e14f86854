// The ball forecaster interface: observations of one ball flight so far -> the distribution of its
// future trajectory on a time grid (thesis ch. 4). The physics model, the EKF, the TVAE and the LSTM
// all implement it, so policies and experiments swap them by config.
//
// Frames and units: positions are p_WBall in the world frame W, metres; times in seconds on the
// clock of the observations (simulation time). An observation with any NaN component is missing
// (a frame in which vision reported nothing); outliers are ordinary observations that happen to be
// wrong, and each forecaster deals with them in its own way.
//
// Invariants of a BallForecast: t_s, mean and cov have grid.num_steps entries; every covariance is
// symmetric positive semi-definite; samples[s] has grid.num_steps entries for each sample s.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace ttlab {

// One frame: where vision saw the ball at time t_s (NaN components = not seen).
struct BallObservation {
  double t_s = 0.0;
  Eigen::Vector3d p_WBall_m = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());

  bool valid() const { return p_WBall_m.allFinite(); }
};

// Times t0_s + k dt_s for k = 0 .. num_steps - 1.
struct ForecastGrid {
  double t0_s = 0.0;
  double dt_s = 1.0 / 180.0;
  int num_steps = 0;

  double time(int k) const { return t0_s + k * dt_s; }
};

// The predictive distribution of the ball's future positions: per-step Gaussian marginals plus
// whole-trajectory samples (which carry the correlation between steps).
struct BallForecast {
  std::vector<double> t_s;                        // grid times, size num_steps
  std::vector<Eigen::Vector3d> mean_WBall_m;      // size num_steps
  std::vector<Eigen::Matrix3d> cov_WBall_m2;      // size num_steps, symmetric PSD
  std::vector<std::vector<Eigen::Vector3d>> samples_WBall_m;  // [sample][step]

  int numSteps() const { return static_cast<int>(t_s.size()); }
  // log N(p | mean[k], cov[k]) in log(1/m^3). Covariances are regularised by `floor_m2` * I so a
  // degenerate forecast gives a finite (very low) value instead of -inf.
  double logLikelihood(int k, const Eigen::Vector3d& p_WBall_m, double floor_m2 = 1e-8) const;
};

// A ball flight sampled at a fixed rate: entry k is the position at t0_s + k dt_s (NaN = missing).
struct SampledTrajectory {
  double t0_s = 0.0;
  double dt_s = 1.0 / 180.0;
  std::vector<Eigen::Vector3d> p_WBall_m;

  int size() const { return static_cast<int>(p_WBall_m.size()); }
  double time(int k) const { return t0_s + k * dt_s; }
  // The first `n` entries as observations (n <= size()).
  std::vector<BallObservation> observations(int n) const;
};

class BallForecaster {
 public:
  virtual ~BallForecaster() = default;

  virtual std::string name() const = 0;

  // Distribution of the ball's positions at the grid times given `observations` (time-ordered,
  // non-decreasing t_s; missing frames may be present or left out). `num_samples` >= 0 whole-
  // trajectory samples are drawn from `rng`. Throws std::invalid_argument on unusable input
  // (e.g. too few valid observations for this model, or a grid it cannot represent).
  // Thread-safe: const models may forecast from several threads at once.
  virtual BallForecast forecast(std::span<const BallObservation> observations,
                                const ForecastGrid& grid, int num_samples,
                                std::mt19937_64& rng) const = 0;
};

// Fills mean and covariance of `forecast` from its samples (empirical, n - 1 normalisation), adding
// `extra_cov_m2` to every step (e.g. a learned observation noise). Needs >= 2 samples.
void setMomentsFromSamples(BallForecast* forecast,
                           const Eigen::Matrix3d& extra_cov_m2 = Eigen::Matrix3d::Zero());

}  // namespace ttlab
