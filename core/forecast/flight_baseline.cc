#include "core/forecast/flight_baseline.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ttlab {
namespace {

// Observations this close to the bounce plane (or below it) mean the ball has reached the table
// or left it, and this many of them are needed (fewer may be outliers).
constexpr double kBounceReached_m = 0.03;
constexpr int kBounceReachedPoints = 3;
// Fewer fitted points than this give their mean: the slope of a few noisy (or outlying) points
// would extrapolate wildly.
constexpr int kBaselineLinePoints = 5;
// Bound on the line's change over T steps in normalised units (data standard deviations): a
// safety net for the network input; real flights change by < 15.
constexpr double kBaselineMaxChange = 50.0;

// True once the observations have reached the bounce plane (no bounce is predicted then).
bool bounceReached(std::span<const TimedPoint> all, const BouncePlaneModel& bounce) {
  int reached = 0;
  for (const TimedPoint& p : all) reached += p.p_m.z() < bounce.plane_z_m + kBounceReached_m;
  return reached >= kBounceReachedPoints;
}

// The first descending crossing (tau > 0) of the baseline z(tau) = c0 + c1 tau + h tau^2
// (metres) through the bounce plane, and the velocity change there; none if the observations
// have already reached the plane.
void addBounce(std::span<const TimedPoint> all, const Eigen::Vector3d& c0_m,
               const Eigen::Vector3d& c1_m, const Eigen::Vector3d& h_m, const PositionScaling& norm,
               const BouncePlaneModel& bounce, FlightBaseline* b) {
  if (bounceReached(all, bounce) || c0_m.z() <= bounce.plane_z_m) return;
  // h tau^2 + c1 tau + (c0 - plane) = 0; with h < 0 (gravity) and c0 above the plane exactly one
  // root is positive, and z descends there.
  const double qa = h_m.z(), qb = c1_m.z(), qc = c0_m.z() - bounce.plane_z_m;
  double tau_b;
  if (std::abs(qa) < 1e-12) {
    if (qb >= 0) return;
    tau_b = -qc / qb;
  } else {
    const double disc = qb * qb - 4 * qa * qc;
    if (disc < 0) return;
    const double r1 = (-qb + std::sqrt(disc)) / (2 * qa), r2 = (-qb - std::sqrt(disc)) / (2 * qa);
    tau_b = std::numeric_limits<double>::infinity();
    for (double r : {r1, r2}) {
      if (r > 0 && 2 * qa * r + qb < 0) tau_b = std::min(tau_b, r);
    }
    if (!std::isfinite(tau_b)) return;
  }
  const Eigen::Vector3d v_m = c1_m + 2 * tau_b * h_m;  // metres per unit tau at contact
  b->bounces = true;
  b->tau_b = tau_b;
  b->dv = (bounce.restitution - Eigen::Vector3d::Ones())
              .cwiseProduct(v_m)
              .cwiseQuotient(norm.scale_m);
}

// The baseline_drag flight from p0_m, v0_mps at the anchor to step T - 1 (grid step dt_s), with
// the bounce (`bounce` may be null) at the first crossing of the plane during the integration.
void addDragFlight(std::span<const TimedPoint> all, const Eigen::Vector3d& p0_m,
                   const Eigen::Vector3d& v0_mps, int T, double dt_s, const DragFlightModel& drag,
                   const PositionScaling& norm, const BouncePlaneModel* bounce, FlightBaseline* b) {
  bool may_bounce =
      bounce != nullptr && !bounceReached(all, *bounce) && p0_m.z() > bounce->plane_z_m;
  b->path.resize(T - b->anchor);
  Eigen::Vector3d p = p0_m, v = v0_mps;
  b->path[0] = norm.toNet(p);
  for (int k = 1; k < T - b->anchor; ++k) {
    Eigen::Vector3d p1 = p, v1 = v;
    drag.step(dt_s, &p1, &v1);
    if (may_bounce && p1.z() <= bounce->plane_z_m) {
      // p is above the plane (else the crossing would have come earlier): 0 <= f < 1.
      const double f = (p.z() - bounce->plane_z_m) / (p.z() - p1.z());
      drag.step(f * dt_s, &p, &v);
      v = v.cwiseProduct(bounce->restitution);
      drag.step((1 - f) * dt_s, &p, &v);
      b->bounces = true;
      b->tau_b = (k - 1 + f) / T;
      may_bounce = false;
    } else {
      p = p1;
      v = v1;
    }
    b->path[k] = norm.toNet(p);
  }
}

// Least-squares line c0 + c1 tau (metres; tau = (step - anchor) / T) on top of the fixed terms
// h tau^2 + j tau^3 (metres) of the newest `pts` (oldest first), with the worst point dropped
// while it is more than kFlightFitOutlier_m off (at most a third of them). With fewer than
// kBaselineLinePoints points the slope of a few noisy (or outlying) points would extrapolate
// wildly: their mean instead.
void fitNewestLine(std::span<const TimedPoint> pts, int anchor, int T, const Eigen::Vector3d& h_m,
                   const Eigen::Vector3d& j_m, Eigen::Vector3d* c0_m, Eigen::Vector3d* c1_m) {
  const int n = static_cast<int>(pts.size());
  auto fixed = [&](double tau) -> Eigen::Vector3d { return (tau * tau) * (h_m + tau * j_m); };
  std::vector<char> used(n, 1);
  int n_used = n;
  for (int removed = 0;; ++removed) {
    const int deg = n_used >= kBaselineLinePoints ? 1 : 0;
    double s0 = 0, s1 = 0, s2 = 0;
    Eigen::Vector3d y0 = Eigen::Vector3d::Zero(), y1 = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) {
      if (!used[i]) continue;
      const double tau = static_cast<double>(pts[i].step - anchor) / T;
      const Eigen::Vector3d p = pts[i].p_m - fixed(tau);
      s0 += 1;
      s1 += tau;
      s2 += tau * tau;
      y0 += p;
      y1 += tau * p;
    }
    const double det = s0 * s2 - s1 * s1;
    if (deg >= 1 && det > 1e-12 * s0 * s2) {
      *c1_m = (s0 * y1 - s1 * y0) / det;
      *c0_m = (y0 - s1 * *c1_m) / s0;
    } else {
      c1_m->setZero();
      *c0_m = y0 / s0;
    }
    if (n_used <= deg + 2 || 3 * (removed + 1) > n) break;
    int worst = -1;
    double worst_m = kFlightFitOutlier_m;
    for (int i = 0; i < n; ++i) {
      if (!used[i]) continue;
      const double tau = static_cast<double>(pts[i].step - anchor) / T;
      const double r = (pts[i].p_m - *c0_m - tau * *c1_m - fixed(tau)).norm();
      if (r > worst_m) {
        worst_m = r;
        worst = i;
      }
    }
    if (worst < 0) break;
    used[worst] = 0;
    --n_used;
  }
}

}  // namespace

FlightBaseline fitFlightBaseline(std::span<const TimedPoint> all, const FlightBaselineModel& model) {
  const int fit_steps = model.fit_steps, T = model.horizon_steps;
  const double dt_s = model.dt_s;
  const Eigen::Vector3d& half_accel_m = model.half_accel_m;
  const PositionScaling& norm = model.scaling;
  const BouncePlaneModel* bounce = model.bounce;
  const DragFlightModel* drag = model.drag;
  FlightBaseline b;
  if (all.empty()) return b;
  b.fitted = true;
  const std::span<const TimedPoint> pts =
      all.size() > static_cast<std::size_t>(fit_steps) ? all.last(fit_steps) : all;
  b.anchor = pts.back().step;
  const double span_s = T * dt_s;
  auto clampedSlope = [&](const Eigen::Vector3d& c1_m) -> Eigen::Vector3d {
    return c1_m.cwiseQuotient(norm.scale_m)
        .cwiseMax(-kBaselineMaxChange)
        .cwiseMin(kBaselineMaxChange)
        .cwiseProduct(norm.scale_m);
  };
  Eigen::Vector3d h_m = half_accel_m, j_m = Eigen::Vector3d::Zero(), c0_m, c1_m;
  fitNewestLine(pts, b.anchor, T, h_m, j_m, &c0_m, &c1_m);
  if (drag != nullptr) {
    for (int refit = 0; refit < 2; ++refit) {
      const Eigen::Vector3d v = clampedSlope(c1_m) / span_s;
      const Eigen::Vector3d a = drag->accel(v);
      h_m = 0.5 * span_s * span_s * a;
      j_m = drag->jerk(v, a) * (span_s * span_s * span_s / 6);
      fitNewestLine(pts, b.anchor, T, h_m, j_m, &c0_m, &c1_m);
    }
  }
  c1_m = clampedSlope(c1_m);
  b.c0 = norm.toNet(c0_m);
  b.c1 = c1_m.cwiseQuotient(norm.scale_m);
  b.c2 = h_m.cwiseQuotient(norm.scale_m);
  if (drag != nullptr) {
    addDragFlight(all, c0_m, c1_m / span_s, T, dt_s, *drag, norm, bounce, &b);
  } else if (bounce != nullptr) {
    addBounce(all, c0_m, c1_m, half_accel_m, norm, *bounce, &b);
  }
  return b;
}

}  // namespace ttlab
