// The residual TVAE's baseline (core/forecast/nn/tvae.h, output `residual`): an extrapolation of
// a flight from its newest observations, in the normalised units of a PositionScaling, that the
// network corrects: y-hat_k = b_k + g_k r_k.
//
// Time: grid steps k of dt_s on a horizon of T steps; tau = (k - anchor) / T, anchor = the newest
// fitted step. The baseline is b(tau) = c0 + c1 tau + c2 tau^2 with c2 the fixed half-acceleration
// term (not fitted), plus dv (tau - tau_b) after a predicted bounce at tau_b; or, with a drag
// flight model, the RK4-integrated flight `path` from the anchor on (bouncing at the plane
// crossing found during the integration). c0, c1 are least squares on the newest `fit_steps`
// points with outliers over kFlightFitOutlier_m dropped (at most a third); fewer than 5 points
// give their mean and c1 = 0. No bounce is predicted once 3 or more observations lie within 3 cm
// of the plane or below it (the ball has reached the table, or left it). Pure Eigen.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <span>
#include <vector>

#include "core/ball/flight_fits.h"
#include "core/forecast/position_scaling.h"

namespace ttlab {

struct TimedPoint {
  int step;             // grid step
  Eigen::Vector3d p_m;  // world frame
};

struct FlightBaseline {
  Eigen::Vector3d c0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d c1 = Eigen::Vector3d::Zero();
  Eigen::Vector3d c2 = Eigen::Vector3d::Zero();
  int anchor = 0;
  bool fitted = false;  // false: no observations, b = 0 and g = 1 (an absolute prediction)
  bool bounces = false;
  double tau_b = 0.0;
  Eigen::Vector3d dv = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> path;  // drag flight: steps anchor, anchor + 1, ..., T - 1

  // b_k, normalised.
  Eigen::Vector3d at(int k, int T) const {
    if (!path.empty() && k >= anchor) return path[k - anchor];
    const double tau = static_cast<double>(k - anchor) / T;
    Eigen::Vector3d b = c0 + tau * c1 + (tau * tau) * c2;
    if (bounces && tau > tau_b) b += (tau - tau_b) * dv;
    return b;
  }
  // g_k per axis, normalised units per unit of r: r = 1 is a velocity change of 1 m/s at the
  // newest fitted point, i.e. (t_k - t_anchor) * 1 m/s / scale. The extrapolation is right at its
  // newest point and drifts from the flight with the time since; scaling the correction the same
  // way keeps the optimiser's step noise on the output proportional to the horizon, so the next
  // frames stay as precise as the fit, while a bounce's ~5 m/s change is r ~ 5.
  Eigen::Vector3d gain(int k, double dt_s, const PositionScaling& scaling) const {
    if (!fitted) return Eigen::Vector3d::Ones();
    const double since_s = std::max(0, k - anchor) * dt_s;
    return scaling.scale_m.cwiseInverse() * since_s;
  }
};

struct FlightBaselineModel {
  int fit_steps = 30;   // newest valid observations fitted
  int horizon_steps = 200;  // T
  double dt_s = 1.0 / 180.0;
  Eigen::Vector3d half_accel_m = Eigen::Vector3d::Zero();  // c2 in metres: 0.5 a (T dt)^2
  PositionScaling scaling;
  const BouncePlaneModel* bounce = nullptr;  // null: no bounce
  const DragFlightModel* drag = nullptr;     // null: the parabola
};

// The baseline of `all` (time-ordered, oldest first). No points: the zero baseline (the data's
// mean, fitted = false).
FlightBaseline fitFlightBaseline(std::span<const TimedPoint> all, const FlightBaselineModel& model);

}  // namespace ttlab
