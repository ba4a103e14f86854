#include "core/ball/ball_physics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/check.h"

namespace ttlab {

double BallParams::areaM2() const { return std::numbers::pi * radius_m * radius_m; }

double BallParams::inertiaKgM2() const { return inertia_factor * mass_kg * radius_m * radius_m; }

void BallParams::validate(const char* where) const {
  TTLAB_CHECK(std::isfinite(radius_m) && radius_m > 0.0, where, "ball radius_m is ", radius_m,
              ", expected > 0");
  TTLAB_CHECK(std::isfinite(mass_kg) && mass_kg > 0.0, where, "ball mass_kg is ", mass_kg,
              ", expected > 0");
  TTLAB_CHECK(std::isfinite(inertia_factor) && inertia_factor > 0.0, where,
              "ball inertia_factor is ", inertia_factor, ", expected > 0");
  TTLAB_CHECK(std::isfinite(air_density_kg_m3) && air_density_kg_m3 >= 0.0, where,
              "air_density_kg_m3 is ", air_density_kg_m3, ", expected >= 0");
  TTLAB_CHECK(std::isfinite(drag_coefficient) && drag_coefficient >= 0.0, where,
              "drag_coefficient is ", drag_coefficient, ", expected >= 0");
  TTLAB_CHECK(std::isfinite(magnus_coefficient), where, "magnus_coefficient is ",
              magnus_coefficient, ", expected a finite number");
  TTLAB_CHECK(gravity_W.allFinite(), where, "gravity_W is not finite");
}

Eigen::Vector3d dragAcceleration(const BallParams& ball, const Eigen::Vector3d& v_W) {
  const double k = 0.5 * ball.air_density_kg_m3 * ball.drag_coefficient * ball.areaM2() / ball.mass_kg;
  return -k * v_W.norm() * v_W;
}

Eigen::Vector3d liftAcceleration(const BallParams& ball, const Eigen::Vector3d& v_W,
                                 const Eigen::Vector3d& w_W) {
  const double k = 0.5 * ball.air_density_kg_m3 * ball.magnus_coefficient * ball.areaM2() *
                   ball.radius_m / ball.mass_kg;
  return k * w_W.cross(v_W);
}

Eigen::Vector3d flightAcceleration(const BallParams& ball, const Eigen::Vector3d& v_W,
                                   const Eigen::Vector3d& w_W) {
  return ball.gravity_W + dragAcceleration(ball, v_W) + liftAcceleration(ball, v_W, w_W);
}

BallState flightStepRk4(const BallParams& ball, const BallState& s, double dt_s) {
  TTLAB_CHECK(std::isfinite(dt_s) && dt_s > 0.0, "flightStepRk4", "dt_s is ", dt_s,
              ", expected > 0");
  // Spin is constant in flight, so the ODE is p' = v, v' = a(v, w) with w fixed.
  BallState out = s;
  rk4FlightStep([&](const Eigen::Vector3d& v) { return flightAcceleration(ball, v, s.w_W); }, dt_s,
                &out.p_W, &out.v_W);
  return out;
}

SurfaceParams tableSurface() { return {0.876, 0.25}; }
SurfaceParams racketSurface() { return {0.80, 0.50}; }
SurfaceParams netSurface() { return {0.10, 0.50}; }

BounceResult bounce(const BallParams& ball, const SurfaceParams& surface, const BallState& before,
                    const Eigen::Vector3d& n_W, const Eigen::Vector3d& u_W) {
  TTLAB_CHECK(surface.restitution >= 0.0 && surface.restitution <= 1.0, "bounce",
              "restitution is ", surface.restitution, ", expected in [0, 1]");
  TTLAB_CHECK(surface.friction >= 0.0 && std::isfinite(surface.friction), "bounce",
              "friction is ", surface.friction, ", expected >= 0");
  TTLAB_CHECK(std::abs(n_W.norm() - 1.0) < 1e-6, "bounce", "n_W has norm ", n_W.norm(),
              ", expected a unit vector");
  BounceResult result;
  result.state = before;
  const Eigen::Vector3d r_c = -ball.radius_m * n_W;  // contact point from the ball centre
  const Eigen::Vector3d v_c = before.v_W - u_W + before.w_W.cross(r_c);
  const double v_n = v_c.dot(n_W);
  // Separating or grazing: no impulse. The caller's contact detection may fire a step early.
  if (!(v_n < 0.0)) return result;

  const double m = ball.mass_kg;
  const double k = ball.inertia_factor;
  const double j_n = -(1.0 + surface.restitution) * m * v_n;
  const Eigen::Vector3d v_t = v_c - v_n * n_W;
  const double slip = v_t.norm();
  Eigen::Vector3d j_t = Eigen::Vector3d::Zero();
  // A tangential impulse J at the contact changes the contact point's velocity by J (1 + 1/k) / m,
  // so J = -m k / (1 + k) v_t stops the slip exactly; Coulomb caps it at mu J_n.
  const double j_roll = m * slip * k / (1.0 + k);
  const double j_max = surface.friction * j_n;
  if (slip > 0.0) {
    result.rolling = j_max >= j_roll;
    j_t = -std::min(j_max, j_roll) / slip * v_t;
  } else {
    result.rolling = true;
  }
  result.state.v_W = before.v_W + (j_n * n_W + j_t) / m;
  result.state.w_W = before.w_W + r_c.cross(j_t) / ball.inertiaKgM2();
  result.applied = true;
  return result;
}

bool TableGeometry::onTable(double x_m, double y_m) const {
  return std::abs(x_m) <= 0.5 * width_m && std::abs(y_m) <= 0.5 * length_m;
}

namespace {

enum class Event { kNone, kTable, kNet, kFloor };

// Signed gaps (> 0: no contact) of the ball to the table plane, the net plane (from the side the
// ball started on) and the floor.
double tableGap(const BallParams& ball, const TableGeometry& table, const BallState& s) {
  return s.p_W.z() - ball.radius_m - table.height_m;
}
double netGap(const BallParams& ball, double side, const BallState& s) {
  return side * s.p_W.y() - ball.radius_m;
}
double floorGap(const BallParams& ball, const BallState& s) { return s.p_W.z() - ball.radius_m; }

bool netCovers(const TableGeometry& table, const BallState& s) {
  const double half_span = 0.5 * table.width_m + table.net_overhang_m;
  // The ball meets the net's face while its centre is below the net's top edge; grazes of the top
  // edge itself (centre above the edge) are ignored.
  return std::abs(s.p_W.x()) <= half_span && s.p_W.z() >= table.height_m &&
         s.p_W.z() <= table.height_m + table.net_height_m;
}

// Smallest tau in (0, h] with gap(rk4(s, tau)) <= 0, given gap(s) > 0 >= gap(rk4(s, h)).
template <typename Gap>
double findImpact(const BallParams& ball, const BallState& s, double h, Gap gap) {
  double lo = 0.0;
  double hi = h;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (gap(flightStepRk4(ball, s, mid)) <= 0.0) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return hi;
}

// The earliest contact within the step of `remaining` seconds from s to next (its RK4 end).
struct Contact {
  Event event = Event::kNone;
  double tau_s = 0.0;     // time into the step (remaining if none)
  double net_side = 1.0;  // the side of the net the ball is on: +1 (y >= 0) or -1
};

Contact earliestContact(const BallParams& ball, const TableGeometry& table,
                        const FlightOptions& options, const BallState& s, const BallState& next,
                        double remaining) {
  Contact c;
  c.tau_s = remaining;
  if (tableGap(ball, table, s) > 0.0 && tableGap(ball, table, next) <= 0.0) {
    const double t_hit = findImpact(ball, s, remaining, [&](const BallState& x) {
      return tableGap(ball, table, x);
    });
    const BallState at = flightStepRk4(ball, s, t_hit);
    if (table.onTable(at.p_W.x(), at.p_W.y())) {
      c.event = Event::kTable;
      c.tau_s = t_hit;
    }
  }
  const double side = s.p_W.y() >= 0.0 ? 1.0 : -1.0;
  c.net_side = side;
  if (options.collide_net && netGap(ball, side, s) > 0.0 && netGap(ball, side, next) <= 0.0) {
    const double t_hit = findImpact(ball, s, remaining, [&](const BallState& x) {
      return netGap(ball, side, x);
    });
    if (t_hit < c.tau_s && netCovers(table, flightStepRk4(ball, s, t_hit))) {
      c.event = Event::kNet;
      c.tau_s = t_hit;
    }
  }
  if (options.stop_at_floor && floorGap(ball, s) > 0.0 && floorGap(ball, next) <= 0.0) {
    const double t_hit =
        findImpact(ball, s, remaining, [&](const BallState& x) { return floorGap(ball, x); });
    if (t_hit < c.tau_s || c.event == Event::kNone) {
      c.event = Event::kFloor;
      c.tau_s = t_hit;
    }
  }
  return c;
}

}  // namespace

Flight simulateBallFlight(const BallParams& ball, const TableGeometry& table,
                          const SurfaceParams& table_surface, const BallState& initial,
                          const FlightOptions& options) {
  constexpr const char* kWhere = "simulateBallFlight";
  ball.validate(kWhere);
  TTLAB_CHECK(std::isfinite(options.duration_s) && options.duration_s >= 0.0, kWhere,
              "duration_s is ", options.duration_s, ", expected >= 0");
  TTLAB_CHECK(std::isfinite(options.sample_dt_s) && options.sample_dt_s > 0.0, kWhere,
              "sample_dt_s is ", options.sample_dt_s, ", expected > 0");
  TTLAB_CHECK(std::isfinite(options.max_integration_dt_s) && options.max_integration_dt_s > 0.0,
              kWhere, "max_integration_dt_s is ", options.max_integration_dt_s, ", expected > 0");
  TTLAB_CHECK(initial.p_W.allFinite() && initial.v_W.allFinite() && initial.w_W.allFinite(),
              kWhere, "initial state is not finite");

  const int substeps =
      std::max(1, static_cast<int>(std::ceil(options.sample_dt_s / options.max_integration_dt_s - 1e-9)));
  const double h = options.sample_dt_s / substeps;
  const long n_samples = static_cast<long>(std::floor(options.duration_s / options.sample_dt_s + 1e-9)) + 1;
  const SurfaceParams net_surface = netSurface();

  Flight flight;
  flight.samples.reserve(static_cast<size_t>(n_samples));
  flight.samples.push_back({0.0, initial, false, false});
  BallState s = initial;
  bool ended = false;
  for (long k = 1; k < n_samples && !ended; ++k) {
    FlightSample sample;
    for (int j = 0; j < substeps && !ended; ++j) {
      double t = (k - 1) * options.sample_dt_s + j * h;
      double remaining = h;
      // Each pass integrates to the end of the step or to the earliest contact, which it resolves.
      // A step holds at most a few contacts; the bound guards against a grazing Zeno sequence.
      for (int pass = 0; pass < 8 && remaining > 0.0; ++pass) {
        const BallState next = flightStepRk4(ball, s, remaining);
        const Contact contact = earliestContact(ball, table, options, s, next, remaining);
        const Event event = contact.event;
        const double tau = contact.tau_s;
        const double side = contact.net_side;
        if (event == Event::kNone) {
          s = next;
          remaining = 0.0;
          break;
        }
        const BallState at = flightStepRk4(ball, s, tau);
        t += tau;
        remaining -= tau;
        if (event == Event::kFloor) {
          flight.reached_floor = true;
          ended = true;
          break;
        }
        if (event == Event::kTable) {
          const Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();
          if (-at.v_W.dot(n_W) < options.rest_speed_mps) {
            flight.came_to_rest = true;
            ended = true;
            break;
          }
          s = bounce(ball, table_surface, at, n_W).state;
          sample.table_bounce = true;
          flight.table_bounce_times_s.push_back(t);
          flight.table_bounce_points_W.push_back(at.p_W);
        } else {
          s = bounce(ball, net_surface, at, Eigen::Vector3d(0.0, side, 0.0)).state;
          sample.net_hit = true;
          flight.hit_net = true;
        }
      }
    }
    if (ended) break;
    sample.t_s = k * options.sample_dt_s;
    sample.state = s;
    flight.samples.push_back(sample);
  }
  return flight;
}

}  // namespace ttlab
