// Physics-based ball forecaster (thesis 4.4): air drag and table bounces, no spin
// (core/ball/ball_physics.h's simulateBallFlight with w = 0), from an initial position and velocity
// estimated from the observations.
//
// Initial state: a polynomial (default degree 2) is fitted per axis to the newest `fit_points`
// valid observations (the thesis fits the first n; with the first 30 observations of fig. 4.3 the
// two are the same), with its value and derivative at the window's first time as the state.
// Observations whose residual exceeds outlier_sigma * noise_std_m are dropped one at a time (the
// worst first) and the fit repeated. If the window holds a table bounce (a local minimum of z near
// the table) the window is cut to the side of the bounce with more points. With
// `refine_with_physics` the state is then refined by Gauss-Newton on the flight model itself,
// which makes the forecast exact on spin-free, noise-free data (a polynomial cannot follow drag).
//
// Uncertainty: the fit's covariance P = sigma^2 (J^T J)^-1 of the 6D state (J = design matrix of
// the polynomial, or the flight model's Jacobian after refinement) is propagated through the
// flight with 12 sigma points x +- columns of chol(P): cov_k = sum_i d_i d_i^T, d_i the half
// difference of the two propagated positions. Samples are exact propagations of draws from
// N(x, P). Frames and units as core/forecast/ball_forecaster.h.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "core/forecast/ball_forecaster.h"
#include "core/ball/ball_physics.h"

namespace ttlab {

// The spin-free flight model shared by the physics forecaster and the EKF.
struct NoSpinFlightModel {
  BallParams ball;
  TableGeometry table;
  SurfaceParams table_surface = tableSurface();
  double max_integration_dt_s = 1e-3;

  // State (p, v) after dt_s >= 0 of flight; spin is zero. Stops at rest on the table; the floor
  // is ignored (the ball keeps falling), so the map stays smooth below the table.
  Eigen::Matrix<double, 6, 1> propagate(const Eigen::Matrix<double, 6, 1>& x, double dt_s) const;
  // Positions at first_offset_s + k step_s (k = 0 .. steps - 1; offset >= 0, step > 0) after x.
  void positionsAt(const Eigen::Matrix<double, 6, 1>& x, double first_offset_s, double step_s,
                   int steps, std::vector<Eigen::Vector3d>* out) const;
};

// Gaussian initial state from a fit to observations.
struct BallStateFit {
  double t_s = 0.0;                    // time the state refers to (first used observation)
  Eigen::Matrix<double, 6, 1> x;       // p_WBall (m), v_WBall (m/s)
  Eigen::Matrix<double, 6, 6> cov;     // of x
  int used = 0;                        // observations kept
  int dropped = 0;                     // observations rejected as outliers
  double rms_residual_m = 0.0;
};

struct StateFitOptions {
  int fit_points = 30;
  int poly_degree = 2;
  double noise_std_m = 0.01;
  double outlier_sigma = 4.0;
  bool refine_with_physics = true;
  int gauss_newton_iterations = 4;
};

// Fits the newest valid observations (see the top of this file). Throws std::invalid_argument if
// fewer than poly_degree + 2 valid observations remain.
BallStateFit fitBallState(const NoSpinFlightModel& model, std::span<const BallObservation> obs,
                          const StateFitOptions& options);

// Forecast from a Gaussian state at time t_state_s on a grid with grid.t0_s >= t_state_s.
BallForecast propagateStateForecast(const NoSpinFlightModel& model, double t_state_s,
                                    const Eigen::Matrix<double, 6, 1>& x,
                                    const Eigen::Matrix<double, 6, 6>& cov,
                                    const ForecastGrid& grid, int num_samples,
                                    std::mt19937_64& rng);

struct PhysicsForecasterConfig {
  NoSpinFlightModel model;
  StateFitOptions fit;
};

class PhysicsForecaster final : public BallForecaster {
 public:
  explicit PhysicsForecaster(PhysicsForecasterConfig config = {});
  std::string name() const override { return "physics"; }
  // grid.t0_s must not precede the first observation used by the fit.
  BallForecast forecast(std::span<const BallObservation> observations, const ForecastGrid& grid,
                        int num_samples, std::mt19937_64& rng) const override;
  const PhysicsForecasterConfig& config() const { return config_; }

 private:
  PhysicsForecasterConfig config_;
};

}  // namespace ttlab
