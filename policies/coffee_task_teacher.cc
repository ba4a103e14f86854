#include "policies/coffee_task_teacher.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/check.h"

namespace ttlab::policies {
namespace {

// Postures along the straight line a -> b (count knots after the seed), upright scoop.
std::optional<std::vector<RobotJoints>> line(const TeacherArm& arm, const Eigen::Vector3d& a,
                                             const Eigen::Vector3d& b, int count,
                                             const RobotJoints& q_at_a) {
  std::vector<RobotJoints> knots{q_at_a};
  for (int k = 1; k <= count; ++k) {
    const auto q = scoopPosture(arm, a + (b - a) * (static_cast<double>(k) / count),
                                Eigen::Vector3d::UnitZ(), knots.back());
    if (!q) return std::nullopt;
    knots.push_back(*q);
  }
  return knots;
}

}  // namespace

KnotPath::KnotPath(std::vector<Segment> segments, double duration_s)
    : segments_(std::move(segments)), duration_s_(duration_s) {
  if (segments_.empty() || !(duration_s > 0.0)) {
    throw std::invalid_argument("KnotPath: no segments or a non-positive duration");
  }
  double t = 0.0;
  for (const Segment& s : segments_) {
    if (s.knots.size() < 2 || s.t0_s < t || !(s.t1_s > s.t0_s) || s.t1_s > duration_s) {
      throw std::invalid_argument(
          "KnotPath: segments must have >= 2 knots, be in time order, "
          "not overlap and end by the duration");
    }
    t = s.t1_s;
  }
}

JointSample KnotPath::sample(double t_s) const {
  t_s = std::clamp(t_s, 0.0, duration_s_);
  JointSample out;
  out.q_rad = segments_.front().knots.front();
  for (const Segment& seg : segments_) {
    if (t_s < seg.t0_s) break;
    if (t_s >= seg.t1_s) {
      out.q_rad = seg.knots.back();
      continue;
    }
    const double span_s = seg.t1_s - seg.t0_s;
    double s, ds, dds;
    minimumJerk((t_s - seg.t0_s) / span_s, &s, &ds, &dds);
    const int segments = static_cast<int>(seg.knots.size()) - 1;
    const int k = std::min(static_cast<int>(s * segments), segments - 1);
    const RobotJoints& a = seg.knots[k];
    const RobotJoints& b = seg.knots[k + 1];
    const RobotJoints dq_ds = segments * (b - a);
    out.q_rad = a + (s * segments - k) * (b - a);
    out.qd_radps = (ds / span_s) * dq_ds;
    out.qdd_radps2 = (dds / (span_s * span_s)) * dq_ds;
    break;
  }
  return out;
}

PrimitiveMotion motionOf(const CoffeePour& pour) {
  return {pour.duration(), [pour](double t) { return pour.sample(t); }, pour.pour()};
}

PrimitiveMotion motionOf(const KnotPath& path) {
  return {path.duration(), [path](double t) { return path.sample(t); }, path.end()};
}

CoffeeTaskTeacher::CoffeeTaskTeacher(const Eigen::Vector3d& lip_in_flange,
                                     const Eigen::Vector3d& bowl_in_flange,
                                     const CoffeeTaskTeacherConfig& config)
    : config_(config),
      beans_(coffeeTeacherArm(lip_in_flange), config.beans),
      grounds_(coffeeTeacherArm(lip_in_flange), config.grounds),
      bowl_arm_(coffeeTeacherArm(bowl_in_flange)) {
  const CoffeePlaceConfig& c = config.place;
  constexpr const char* kWhere = "CoffeeTaskTeacher";
  TTLAB_CHECK(c.duration_s > 0.0, kWhere, "place.duration_s is ", c.duration_s, ", expected > 0");
  TTLAB_CHECK(0.0 < c.untilt_end && c.untilt_end < c.clear_end && c.clear_end < c.approach_end &&
                  c.approach_end < c.arrive_end && c.arrive_end < c.leave_start &&
                  c.leave_start < c.leave_end && c.leave_end <= 1.0,
              kWhere,
              "place phases must satisfy 0 < untilt_end < clear_end < approach_end < "
              "arrive_end < leave_start < leave_end <= 1");
  TTLAB_CHECK(c.untilt_knots >= 1 && c.line_knots >= 1, kWhere, "knot counts must be >= 1");
  TTLAB_CHECK(
      c.approach_from_W.head<2>().norm() > 1e-9 && c.aim_sd_m >= 0.0 && c.height_sd_m >= 0.0,
      kWhere, "approach_from_W needs a horizontal part; sds must be >= 0");
}

Eigen::Vector3d CoffeeTaskTeacher::underSpout(const Eigen::Vector3d& p_WSpoutExit) const {
  return p_WSpoutExit - Eigen::Vector3d(0.0, 0.0, config_.place.below_exit_m);
}

Eigen::Vector3d CoffeeTaskTeacher::approachPoint(const Eigen::Vector3d& p_WUnder) const {
  Eigen::Vector3d dir = config_.place.approach_from_W;
  dir.z() = 0.0;
  return p_WUnder + config_.place.approach_distance_m * dir.normalized();
}

std::optional<KnotPath> CoffeeTaskTeacher::planPlace(const Eigen::Vector3d& p_WSpoutExit,
                                                     const RobotJoints& q_start,
                                                     std::mt19937_64* rng) const {
  const CoffeePlaceConfig& c = config_.place;
  Eigen::Vector3d under = underSpout(p_WSpoutExit);
  if (rng) {
    std::normal_distribution<double> n01(0.0, 1.0);
    under +=
        Eigen::Vector3d(c.aim_sd_m * n01(*rng), c.aim_sd_m * n01(*rng), c.height_sd_m * n01(*rng));
  }
  const Eigen::Vector3d approach = approachPoint(under);
  // Upright again, turning about the lip (rising a little), so the scoop leaves the hopper's
  // opening the way it tilted over it.
  Eigen::Vector3d lip_W, n_W;
  racketPose(beans_.arm(), q_start, &lip_W, &n_W);
  Eigen::Vector3d side_W(n_W.x(), n_W.y(), 0.0);
  const double tilt = std::atan2(side_W.norm(), n_W.z());
  if (side_W.norm() > 1e-9) side_W.normalize();
  std::vector<RobotJoints> untilt{q_start};
  for (int k = 1; k <= c.untilt_knots; ++k) {
    const double f = static_cast<double>(k) / c.untilt_knots;
    const double angle = tilt * (1.0 - f);
    const auto q = scoopPosture(
        beans_.arm(), lip_W + Eigen::Vector3d(0.0, 0.0, f * c.untilt_rise_m),
        std::cos(angle) * Eigen::Vector3d::UnitZ() + std::sin(angle) * side_W, untilt.back());
    if (!q) return std::nullopt;
    untilt.push_back(*q);
  }
  Eigen::Vector3d bowl_W, normal_W;
  racketPose(bowl_arm_, untilt.back(), &bowl_W, &normal_W);
  const Eigen::Vector3d clear(approach.x(), approach.y(), bowl_W.z());
  const auto away = line(bowl_arm_, bowl_W, clear, c.line_knots, untilt.back());
  if (!away) return std::nullopt;
  const auto down = line(bowl_arm_, clear, approach, c.line_knots, away->back());
  if (!down) return std::nullopt;
  const RobotJoints q_approach = down->back();
  const auto in = line(bowl_arm_, approach, under, c.line_knots, q_approach);
  if (!in) return std::nullopt;
  std::vector<RobotJoints> out(in->rbegin(), in->rend());
  const auto up = line(bowl_arm_, approach, approach + Eigen::Vector3d(0.0, 0.0, c.rise_m),
                       c.line_knots, out.back());
  if (!up) return std::nullopt;
  const double T = c.duration_s;
  std::vector<KnotPath::Segment> segments{{0.0, c.untilt_end * T, untilt},
                                          {c.untilt_end * T, c.clear_end * T, *away},
                                          {c.clear_end * T, c.approach_end * T, *down},
                                          {c.approach_end * T, c.arrive_end * T, *in},
                                          {c.leave_start * T, c.leave_end * T, out},
                                          {c.leave_end * T, T, *up}};
  return KnotPath(std::move(segments), T);
}

std::optional<CoffeePour> CoffeeTaskTeacher::planGroundsPour(const Eigen::Vector3d& p_WOpening,
                                                             const RobotJoints& q_start,
                                                             std::mt19937_64* rng) const {
  const auto exact = grounds_.planExact(p_WOpening, q_start);
  if (!exact) return std::nullopt;
  Eigen::Vector3d handle_W =
      WamKinematics(grounds_.arm().kinematics).forward(exact->pour()).linear().col(2);
  handle_W.z() = 0.0;
  if (handle_W.norm() < 1e-6) return exact;
  const Eigen::Vector3d aim = p_WOpening - config_.stream_back_m * handle_W.normalized();
  return rng ? grounds_.plan(aim, q_start, *rng) : grounds_.planExact(aim, q_start);
}

std::optional<CoffeeTaskDemo> CoffeeTaskTeacher::demonstrate(const Eigen::Vector3d& p_WHopperTop,
                                                             const Eigen::Vector3d& p_WSpoutExit,
                                                             const Eigen::Vector3d& p_WOpening,
                                                             const RobotJoints& q_start,
                                                             std::mt19937_64& rng) const {
  const auto beans = beans_.plan(p_WHopperTop, q_start, rng);
  if (!beans) return std::nullopt;
  const auto place = planPlace(p_WSpoutExit, beans->pour(), &rng);
  if (!place) return std::nullopt;
  const auto grounds = planGroundsPour(p_WOpening, place->end(), &rng);
  if (!grounds) return std::nullopt;
  return CoffeeTaskDemo{motionOf(*beans), motionOf(*place), motionOf(*grounds)};
}

}  // namespace ttlab::policies
