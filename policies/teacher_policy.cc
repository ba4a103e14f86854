#include "policies/teacher_policy.h"

#include <Eigen/Dense>
#include <cmath>

#include "core/check.h"

namespace ttlab::policies {
namespace {

// Flight after the hit: first table bounce (point, time) or nullopt if the ball hits the net or
// does not land within the horizon.
struct Landing {
  Eigen::Vector3d p_W;
  double t_s;
};

std::optional<Landing> landing(const BallState& after, double horizon_s,
                               const RacketSolverOptions& o) {
  FlightOptions flight;
  flight.duration_s = horizon_s;
  flight.sample_dt_s = 0.01;
  flight.max_integration_dt_s = 1e-3;
  const Flight f = simulateBallFlight(o.ball, o.table, o.table_surface, after, flight);
  if (f.table_bounce_times_s.empty()) return std::nullopt;
  // A ball that touched the net before landing is not a clean return.
  if (f.hit_net) {
    for (const FlightSample& s : f.samples) {
      if (s.net_hit && s.t_s <= f.table_bounce_times_s.front() + flight.sample_dt_s) {
        return std::nullopt;
      }
    }
  }
  return Landing{f.table_bounce_points_W.front(), f.table_bounce_times_s.front()};
}

// Orthonormal tangent basis (e1, e2) of a unit normal n.
void tangentBasis(const Eigen::Vector3d& n, Eigen::Vector3d* e1, Eigen::Vector3d* e2) {
  const Eigen::Vector3d a =
      std::fabs(n.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  *e1 = n.cross(a).normalized();
  *e2 = n.cross(*e1);
}

// Forward differences of the residual `f` (r = f(x)) with step h; nullopt where f is undefined.
template <class Residual>
std::optional<Eigen::Matrix3d> forwardJacobian(const Residual& f, const Eigen::Vector3d& x,
                                               const Eigen::Vector3d& r, double h) {
  Eigen::Matrix3d jac;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d xp = x;
    xp(i) += h;
    const std::optional<Eigen::Vector3d> rp = f(xp);
    if (!rp) return std::nullopt;
    jac.col(i) = (*rp - r) / h;
  }
  return jac;
}

}  // namespace

std::optional<RacketSolution> solveRacket(const BallState& before, const Eigen::Vector3d& target_W,
                                          double flight_time_s,
                                          const RacketSolverOptions& options) {
  TTLAB_CHECK(flight_time_s > 0.0, "solveRacket", "flight_time_s is ", flight_time_s,
              ", expected > 0");
  const double e = options.racket.restitution;
  const double z_land = options.table.height_m + options.ball.radius_m;
  const Eigen::Vector3d g = options.ball.gravity_W;
  // Drag-free outgoing velocity that lands on the target plane point at flight_time_s.
  const Eigen::Vector3d goal(target_W.x(), target_W.y(), z_land);
  const Eigen::Vector3d v_out0 =
      (goal - before.p_W - 0.5 * g * flight_time_s * flight_time_s) / flight_time_s;
  const Eigen::Vector3d dv = v_out0 - before.v_W;
  if (dv.norm() < 1e-6) return std::nullopt;
  const Eigen::Vector3d n0 = dv.normalized();
  // Restitution along n with the racket moving along n: v_out.n - u = -e (v_in.n - u).
  const double u0 = (v_out0.dot(n0) + e * before.v_W.dot(n0)) / (1.0 + e);
  Eigen::Vector3d e1, e2;
  tangentBasis(n0, &e1, &e2);

  const double horizon_s = 2.0 * flight_time_s + 0.5;
  auto evaluate = [&](const Eigen::Vector3d& x, RacketSolution* out) -> std::optional<Eigen::Vector3d> {
    const Eigen::Vector3d n = (n0 + x(0) * e1 + x(1) * e2).normalized();
    const Eigen::Vector3d u = (u0 + x(2)) * n;
    const BounceResult b = bounce(options.ball, options.racket, before, n, u);
    if (!b.applied) return std::nullopt;
    const std::optional<Landing> l = landing(b.state, horizon_s, options);
    if (!l) return std::nullopt;
    if (out) {
      out->n_W = n;
      out->v_WRacket_mps = u;
      out->ball_after = b.state;
      out->p_WLanding_m = l->p_W;
      out->flight_time_s = l->t_s;
      out->landing_error_m = std::hypot(l->p_W.x() - goal.x(), l->p_W.y() - goal.y());
    }
    // Time residual scaled by a nominal ball speed so all three are metres.
    return Eigen::Vector3d(l->p_W.x() - goal.x(), l->p_W.y() - goal.y(),
                           (l->t_s - flight_time_s) * 2.0);
  };

  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> r = evaluate(x, nullptr);
  if (!r) return std::nullopt;
  const double h = 1e-5;
  for (int it = 0; it < options.max_iterations && r->head<2>().norm() > options.tolerance_m;
       ++it) {
    const std::optional<Eigen::Matrix3d> jacobian =
        forwardJacobian([&](const Eigen::Vector3d& xp) { return evaluate(xp, nullptr); }, x, *r, h);
    if (!jacobian) return std::nullopt;
    const Eigen::Matrix3d& jac = *jacobian;
    // Damped Gauss-Newton step with backtracking: the landing map is smooth but the net and the
    // table edge make it locally undefined.
    const double lambda = 1e-6;
    const Eigen::Vector3d step =
        -(jac.transpose() * jac + lambda * Eigen::Matrix3d::Identity()).ldlt().solve(
            jac.transpose() * *r);
    double alpha = 1.0;
    bool improved = false;
    for (int ls = 0; ls < 8; ++ls, alpha *= 0.5) {
      const std::optional<Eigen::Vector3d> rn = evaluate(x + alpha * step, nullptr);
      if (rn && rn->norm() < r->norm()) {
        x += alpha * step;
        r = rn;
        improved = true;
        break;
      }
    }
    if (!improved) break;
  }
  RacketSolution solution;
  if (!evaluate(x, &solution) || solution.landing_error_m > 0.02) return std::nullopt;
  return solution;
}

std::optional<HitPoint> chooseHitPoint(const BallState& now, double now_s,
                                       const HitPointOptions& o) {
  const Eigen::Vector3d fwd = o.forward_W.normalized();
  FlightOptions flight;
  flight.duration_s = 2.0;
  flight.sample_dt_s = 1e-3;
  flight.max_integration_dt_s = 1e-3;
  const Flight f = simulateBallFlight(o.ball, o.table, o.table_surface, now, flight);
  // The bounce on the robot's half (forward coordinate < 0: the net is at the origin).
  double t_bounce = -1.0;
  for (std::size_t i = 0; i < f.table_bounce_times_s.size(); ++i) {
    if (f.table_bounce_points_W[i].dot(fwd) < 0.0) {
      t_bounce = f.table_bounce_times_s[i];
      break;
    }
  }
  if (t_bounce < 0.0) return std::nullopt;
  const double plane = o.p_WShoulder_m.dot(fwd) + o.plane_distance_m;
  for (std::size_t k = 1; k < f.samples.size(); ++k) {
    const FlightSample& a = f.samples[k - 1];
    const FlightSample& b = f.samples[k];
    if (a.t_s < t_bounce) continue;
    if (b.table_bounce) return std::nullopt;  // a second bounce first: the ball is dead
    const double sa = a.state.p_W.dot(fwd) - plane, sb = b.state.p_W.dot(fwd) - plane;
    if (!(sa > 0.0 && sb <= 0.0)) continue;
    const double frac = sa / (sa - sb);
    HitPoint hit;
    hit.t_s = now_s + a.t_s + frac * (b.t_s - a.t_s);
    hit.ball = flightStepRk4(o.ball, a.state, frac * (b.t_s - a.t_s));
    const double reach = (hit.ball.p_W - o.p_WShoulder_m).norm();
    if (reach < o.min_reach_m || reach > o.max_reach_m) return std::nullopt;
    if (hit.ball.p_W.z() < o.table.height_m + o.min_height_above_table_m) return std::nullopt;
    return hit;
  }
  return std::nullopt;
}

QuinticSegment::QuinticSegment(const JointSample& from, const JointSample& to, double duration_s)
    : duration_s_(duration_s) {
  TTLAB_CHECK(duration_s > 0.0, "QuinticSegment", "duration_s is ", duration_s,
              ", expected > 0");
  const double T = duration_s, T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  for (int j = 0; j < kRobotDofs; ++j) {
    const double q0 = from.q_rad(j), v0 = from.qd_radps(j), a0 = from.qdd_radps2(j);
    const double q1 = to.q_rad(j), v1 = to.qd_radps(j), a1 = to.qdd_radps2(j);
    c_(j, 0) = q0;
    c_(j, 1) = v0;
    c_(j, 2) = 0.5 * a0;
    c_(j, 3) = (20 * (q1 - q0) - (8 * v1 + 12 * v0) * T - (3 * a0 - a1) * T2) / (2 * T3);
    c_(j, 4) = (30 * (q0 - q1) + (14 * v1 + 16 * v0) * T + (3 * a0 - 2 * a1) * T2) / (2 * T4);
    c_(j, 5) = (12 * (q1 - q0) - (6 * v1 + 6 * v0) * T - (a0 - a1) * T2) / (2 * T5);
  }
}

JointSample QuinticSegment::at(double s) const {
  s = std::clamp(s, 0.0, duration_s_);
  const double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
  JointSample out;
  out.q_rad = c_.col(0) + c_.col(1) * s + c_.col(2) * s2 + c_.col(3) * s3 + c_.col(4) * s4 +
              c_.col(5) * s5;
  out.qd_radps = c_.col(1) + 2 * c_.col(2) * s + 3 * c_.col(3) * s2 + 4 * c_.col(4) * s3 +
                 5 * c_.col(5) * s4;
  out.qdd_radps2 = 2 * c_.col(2) + 6 * c_.col(3) * s + 12 * c_.col(4) * s2 + 20 * c_.col(5) * s3;
  return out;
}

namespace {

// A segment's state plus the bump e sin^4(pi s / T) at s in [0, T] (and its time derivatives).
JointSample withBump(JointSample x, const RobotJoints& e_rad, double s, double T) {
  constexpr double kPi = 3.14159265358979323846;
  const double w = kPi / T, a = w * s;
  const double sn = std::sin(a), cs = std::cos(a);
  // d/ds sin^4 = 4 w sin^3 cos; d2/ds2 = 4 w^2 (3 sin^2 cos^2 - sin^4).
  x.q_rad += e_rad * (sn * sn * sn * sn);
  x.qd_radps += e_rad * (4.0 * w * sn * sn * sn * cs);
  x.qdd_radps2 += e_rad * (4.0 * w * w * (3.0 * sn * sn * cs * cs - sn * sn * sn * sn));
  return x;
}

}  // namespace

JointTrajectory strokeTrajectory(const JointSample& start, double t_start_s,
                                 const RobotJoints& q_hit_rad, const RobotJoints& qd_hit_radps,
                                 double t_hit_s, double follow_s, const RobotJoints& q_ready_rad,
                                 double back_s, double dt_s, double follow_gain,
                                 const RobotJoints& swing_bump_rad,
                                 const RobotJoints& follow_bump_rad) {
  TTLAB_CHECK(t_hit_s > t_start_s, "strokeTrajectory", "t_hit_s is ", t_hit_s,
              ", expected after t_start_s = ", t_start_s);
  TTLAB_CHECK(follow_s > 0.0 && back_s > 0.0, "strokeTrajectory", "follow_s is ", follow_s,
              " and back_s ", back_s, ", expected both > 0");
  JointSample hit;
  hit.q_rad = q_hit_rad;
  hit.qd_radps = qd_hit_radps;
  JointSample rest;
  rest.q_rad = q_hit_rad + follow_gain * 0.5 * follow_s * qd_hit_radps;
  JointSample ready;
  ready.q_rad = q_ready_rad;
  const QuinticSegment swing(start, hit, t_hit_s - t_start_s);
  const QuinticSegment follow(hit, rest, follow_s);
  const QuinticSegment back(rest, ready, back_s);
  JointTrajectory trajectory(t_start_s, dt_s);
  const double total = swing.duration() + follow_s + back_s;
  const int n = static_cast<int>(std::ceil(total / dt_s - 1e-9)) + 1;
  for (int k = 0; k < n; ++k) {
    const double s = k * dt_s;
    if (s < swing.duration()) {
      trajectory.append(withBump(swing.at(s), swing_bump_rad, s, swing.duration()));
    } else if (s < swing.duration() + follow_s) {
      const double f = s - swing.duration();
      trajectory.append(withBump(follow.at(f), follow_bump_rad, f, follow_s));
    } else {
      trajectory.append(back.at(s - swing.duration() - follow_s));
    }
  }
  return trajectory;
}

}  // namespace ttlab::policies

namespace ttlab::policies {

TeacherArm defaultTeacherArm() {
  TeacherArm arm;
  arm.kinematics.X_WB = Eigen::Isometry3d::Identity();
  arm.kinematics.X_WB.translation() = Eigen::Vector3d(0.0, -1.92, 1.25);
  arm.kinematics.X_WB.linear() =
      Eigen::AngleAxisd(0.5 * 3.14159265358979323846, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  arm.kinematics.X_7T = Eigen::Isometry3d::Identity();
  arm.kinematics.X_7T.translation() = Eigen::Vector3d(0.0, 0.0, 0.17);
  arm.normal_T = -Eigen::Vector3d::UnitX();
  return arm;
}

namespace {

// Racket pose and the 6 x 7 Jacobian [d p / dq; angular velocity per joint rate].
void racketJacobian(const TeacherArm& arm, const WamKinematics& kin, const RobotJoints& q,
                    Eigen::Vector3d* p, Eigen::Vector3d* n, Eigen::Matrix<double, 6, 7>* jac) {
  const std::array<Eigen::Isometry3d, 9> frames = kin.frames(q);
  *p = frames[8].translation();
  *n = frames[8].linear() * arm.normal_T;
  for (int i = 0; i < 7; ++i) {
    const Eigen::Vector3d z = frames[i].linear().col(2);
    jac->block<3, 1>(0, i) = z.cross(*p - frames[i].translation());
    jac->block<3, 1>(3, i) = z;
  }
}

}  // namespace

void racketPose(const TeacherArm& arm, const RobotJoints& q_rad, Eigen::Vector3d* p_W,
                Eigen::Vector3d* n_W) {
  const Eigen::Isometry3d x = WamKinematics(arm.kinematics).forward(q_rad);
  *p_W = x.translation();
  *n_W = x.linear() * arm.normal_T;
}

IkResult racketInverseKinematics(const TeacherArm& arm, const Eigen::Vector3d& p_W,
                                 const Eigen::Vector3d& n_W, const RobotJoints& q_start_rad,
                                 const RobotJoints& q_posture_rad, const IkOptions& o) {
  const WamKinematics kin(arm.kinematics);
  const Eigen::Vector3d n_goal = n_W.normalized();
  const RobotJoints lo = arm.q_min_rad.array() + o.margin_rad;
  const RobotJoints hi = arm.q_max_rad.array() - o.margin_rad;
  IkResult result;
  RobotJoints q = q_start_rad.cwiseMax(lo).cwiseMin(hi);
  Eigen::Vector3d p, n;
  Eigen::Matrix<double, 6, 7> jac6;
  Eigen::Matrix<double, 6, 7> task;
  const int polish = 30;
  for (int it = 0; it <= o.max_iterations + polish; ++it) {
    // The last iterations drop the posture pull and most of the damping: plain Gauss-Newton
    // from the posture-shaped solution converges quadratically onto the task.
    const bool polishing = it >= o.max_iterations;
    const double damping = polishing ? 1e-4 : o.damping;
    const double posture_gain = polishing ? 0.0 : o.posture_gain;
    racketJacobian(arm, kin, q, &p, &n, &jac6);
    Eigen::Matrix<double, 6, 1> r;
    r.head<3>() = p_W - p;
    r.tail<3>() = n_goal - n;
    result.position_error_m = r.head<3>().norm();
    result.normal_error = r.tail<3>().norm();
    result.iterations = it;
    if (result.position_error_m < o.position_tolerance_m &&
        result.normal_error < o.normal_tolerance) {
      result.converged = true;
      break;
    }
    if (it == o.max_iterations + polish) break;
    // Rows for the normal: dn/dq_i = w_i x n.
    task.topRows<3>() = jac6.topRows<3>();
    for (int i = 0; i < 7; ++i) task.block<3, 1>(3, i) = jac6.block<3, 1>(3, i).cross(n);
    const Eigen::Matrix<double, 6, 6> jjt =
        task * task.transpose() + damping * damping * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(jjt);
    const RobotJoints dq_task = task.transpose() * ldlt.solve(r);
    // Null-space projector of the damped pseudo-inverse: I - J^T (J J^T + l^2 I)^-1 J.
    const RobotJoints posture = posture_gain * (q_posture_rad - q);
    const RobotJoints dq_null = posture - task.transpose() * ldlt.solve(task * posture);
    q = (q + dq_task + dq_null).cwiseMax(lo).cwiseMin(hi);
  }
  result.q_rad = q;
  return result;
}

RobotJoints racketJointVelocity(const TeacherArm& arm, const RobotJoints& q_rad,
                                const Eigen::Vector3d& v_W, double damping) {
  const WamKinematics kin(arm.kinematics);
  const Eigen::Matrix<double, 3, 7> jac = kin.positionJacobian(q_rad);
  const Eigen::Matrix3d jjt = jac * jac.transpose() + damping * damping * Eigen::Matrix3d::Identity();
  return jac.transpose() * jjt.ldlt().solve(v_W);
}

std::optional<TeacherStroke> planTeacherStroke(const TeacherConfig& c, const BallState& ball,
                                               double now_s, const RobotState& robot,
                                               std::mt19937_64& rng, double face_offset_m) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Every draw happens up front, so one stroke consumes the same numbers whatever fails.
  const double plane_jitter = c.plane_distance_sd_m * normal(rng);
  const Eigen::Vector3d target_jitter(c.target_sd_m * normal(rng), c.target_sd_m * normal(rng), 0.0);
  const double flight_time =
      c.flight_time_min_s + (c.flight_time_max_s - c.flight_time_min_s) * unit(rng);
  const double swing_draw = c.swing_min_s + (c.swing_max_s - c.swing_min_s) * unit(rng);
  RobotJoints posture = c.q_posture_rad;
  for (int j = 0; j < kRobotDofs; ++j) posture(j) += c.posture_sd_rad * normal(rng);
  RobotJoints q_start = c.q_ready_rad;
  for (int j = 0; j < kRobotDofs; ++j) q_start(j) += c.ready_sd_rad * normal(rng);
  // The human variability of fig. 2.3 (TeacherConfig), drawn only when switched on.
  const double tempo = c.timing_sd > 0 ? std::exp(c.timing_sd * normal(rng)) : 1.0;
  const double amplitude = c.amplitude_sd > 0 ? 1.0 + c.amplitude_sd * normal(rng) : 1.0;
  RobotJoints swing_bump = RobotJoints::Zero(), follow_bump = RobotJoints::Zero();
  if (c.noise_sd_rad > 0) {
    for (int j = 0; j < kRobotDofs; ++j) swing_bump(j) = c.noise_sd_rad * normal(rng);
    for (int j = 0; j < kRobotDofs; ++j) follow_bump(j) = c.noise_sd_rad * normal(rng);
  }

  TeacherStroke stroke;
  HitPointOptions hit_options = c.hit;
  hit_options.plane_distance_m += plane_jitter;
  const std::optional<HitPoint> hit = chooseHitPoint(ball, now_s, hit_options);
  if (!hit) return std::nullopt;
  stroke.hit = *hit;
  stroke.target_W = c.target_W + target_jitter;
  const std::optional<RacketSolution> racket =
      solveRacket(hit->ball, stroke.target_W, flight_time, c.racket);
  if (!racket) return std::nullopt;
  stroke.racket = *racket;
  stroke.p_WRacket_m = hit->ball.p_W - (c.racket.ball.radius_m + face_offset_m) * racket->n_W;
  stroke.ik = racketInverseKinematics(c.arm, stroke.p_WRacket_m, racket->n_W, posture, posture,
                                      c.ik);
  if (!stroke.ik.converged) return std::nullopt;
  stroke.q_hit_rad = stroke.ik.q_rad;
  stroke.qd_hit_radps = racketJointVelocity(c.arm, stroke.q_hit_rad, racket->v_WRacket_mps);
  const double swing = tempo * swing_draw;
  const double follow = tempo * c.follow_s;
  if (c.amplitude_sd > 0) q_start = stroke.q_hit_rad + amplitude * (q_start - stroke.q_hit_rad);
  stroke.t_start_s = hit->t_s - swing;
  stroke.q_start_rad = q_start;
  // Settle into the start posture over at least 0.15 s before the swing.
  const double settle_s = stroke.t_start_s - now_s;
  if (settle_s < 0.15) return std::nullopt;
  JointSample now_state;
  now_state.q_rad = robot.q_rad;
  now_state.qd_radps = robot.qd_radps;
  JointSample start;
  start.q_rad = q_start;
  const QuinticSegment settle(now_state, start, settle_s);
  const JointTrajectory swing_part = strokeTrajectory(
      start, stroke.t_start_s, stroke.q_hit_rad, stroke.qd_hit_radps, hit->t_s, follow,
      c.q_ready_rad, c.back_s, c.control_dt_s, amplitude, swing_bump, follow_bump);
  // One trajectory on the control grid from now: settle, then the stroke.
  stroke.trajectory = JointTrajectory(now_s, c.control_dt_s);
  const double t_end = swing_part.endTime();
  const int n = static_cast<int>(std::ceil((t_end - now_s) / c.control_dt_s - 1e-9)) + 1;
  for (int k = 0; k < n; ++k) {
    const double t = now_s + k * c.control_dt_s;
    stroke.trajectory.append(t < stroke.t_start_s ? settle.at(t - now_s) : swing_part.at(t));
  }
  return stroke;
}

}  // namespace ttlab::policies
