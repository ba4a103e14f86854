// Flight models fitted to sampled ball flights, with no ball or table constant given: the median
// acceleration of short parabola fits, the gravity-and-drag model a(v) = g e_z - k |v| v fitted
// to them, and the first-bounce plane and velocity ratios. The TVAE's residual baseline
// (core/forecast/flight_baseline.h) extrapolates with them; pure Eigen.
//
// Frames and units: world frame W with z up (models/README.md); SI (m, s, m/s, m/s^2).
// Parabola blocks: each consecutive 30-step block of a flight with >= 20 valid positions whose
// least-squares parabola fits every one of them within kFlightFitOutlier_m (so bounces and vision
// outliers are left out); its velocity is taken at the block's middle.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <span>
#include <vector>

#include "core/ball/ball_physics.h"
#include "core/forecast/ball_forecaster.h"

namespace ttlab {

// A fitted point further than this from its fit is an outlier (the vision's inliers are ~1 cm
// off; a constant-velocity line misses a 30-frame parabola by < 2 cm).
inline constexpr double kFlightFitOutlier_m = 0.10;

// Flight under gravity and quadratic drag, a(v) = g e_z - k |v| v (g signed; k in 1/m).
// NaN members = not fitted.
struct DragFlightModel {
  double gravity_mps2 = std::numeric_limits<double>::quiet_NaN();
  double drag_per_m = std::numeric_limits<double>::quiet_NaN();

  Eigen::Vector3d accel(const Eigen::Vector3d& v_mps) const {
    return Eigen::Vector3d(0, 0, gravity_mps2) - drag_per_m * v_mps.norm() * v_mps;
  }
  // da/dt along the flight, for the acceleration a = accel(v).
  Eigen::Vector3d jerk(const Eigen::Vector3d& v_mps, const Eigen::Vector3d& a_mps2) const {
    const double speed = v_mps.norm();
    if (speed <= 0) return Eigen::Vector3d::Zero();
    return -drag_per_m * (speed * a_mps2 + (v_mps.dot(a_mps2) / speed) * v_mps);
  }
  // One RK4 step of h_s seconds (ball_physics.h's integrator).
  void step(double h_s, Eigen::Vector3d* p_m, Eigen::Vector3d* v_mps) const {
    rk4FlightStep([this](const Eigen::Vector3d& v) { return accel(v); }, h_s, p_m, v_mps);
  }
};

// A horizontal bounce plane: where a flight descends through z = plane_z_m its velocity becomes
// restitution .* v (per axis; restitution.z() < 0). NaN members = not fitted.
struct BouncePlaneModel {
  double plane_z_m = std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector3d restitution =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
};

// Median over the parabola blocks' accelerations (gravity plus typical drag); zero if no block
// qualifies.
Eigen::Vector3d medianFlightAcceleration(std::span<const SampledTrajectory> data);

// Least squares of a = g e_z - k |v| v over the parabola blocks' (v, a), all three axes, in the
// unknowns (g, k), refitted twice without the blocks whose misfit is over 3 times the median.
// std::invalid_argument naming `where` with fewer than 2 blocks or speeds that do not determine k.
DragFlightModel fitDragFlightModel(std::span<const SampledTrajectory> data, const char* where);

// Medians over the flights of the plane height and the per-axis velocity ratios of their first
// bounce, seen as a local minimum of z with lines under the fixed acceleration `accel_mps2`
// fitted either side (flight_fits.cc says which minima qualify). A ratio on x or y needs
// > 0.5 m/s of approach speed along it (1 if no flight gives one). std::invalid_argument naming
// `where` if no flight shows a bounce.
BouncePlaneModel medianBounce(std::span<const SampledTrajectory> data,
                              const Eigen::Vector3d& accel_mps2, const char* where);

}  // namespace ttlab
