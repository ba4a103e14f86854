#include "policies/coffee_teacher.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace ttlab::policies {

void minimumJerk(double u, double* s, double* ds, double* dds) {
  u = std::clamp(u, 0.0, 1.0);
  const double u2 = u * u, u3 = u2 * u;
  *s = u3 * (10.0 - 15.0 * u + 6.0 * u2);
  *ds = 30.0 * u2 * (1.0 - 2.0 * u + u2);
  *dds = 60.0 * u * (1.0 - 3.0 * u + 2.0 * u2);
}

std::optional<RobotJoints> scoopPosture(const TeacherArm& arm, const Eigen::Vector3d& p_W,
                                        const Eigen::Vector3d& n_W, const RobotJoints& q_seed) {
  IkOptions options;
  options.max_iterations = 400;
  IkResult r = racketInverseKinematics(arm, p_W, n_W, q_seed, q_seed, options);
  // Near the reach's edge the posture pull can stall the step: continue from where it stopped
  // with a weaker pull, then none.
  for (double gain : {0.02, 0.0}) {
    if (r.converged) break;
    options.posture_gain = gain;
    r = racketInverseKinematics(arm, p_W, n_W, r.q_rad, q_seed, options);
  }
  if (!r.converged) return std::nullopt;
  return r.q_rad;
}

TeacherArm coffeeTeacherArm(const Eigen::Vector3d& lip_in_flange) {
  TeacherArm arm = defaultTeacherArm();
  arm.kinematics.X_7T = Eigen::Isometry3d::Identity();
  arm.kinematics.X_7T.translation() = lip_in_flange;
  arm.normal_T = Eigen::Vector3d::UnitX();
  return arm;
}

CoffeePour::CoffeePour(const RobotJoints& q_start, std::vector<RobotJoints> tilt,
                       const CoffeeTeacherConfig& config)
    : q_start_(q_start), tilt_(std::move(tilt)), config_(config) {
  TTLAB_CHECK(tilt_.size() >= 2, "CoffeePour", "the tilt has ", tilt_.size(),
              " postures, expected >= 2");
}

JointSample CoffeePour::sample(double t_s) const {
  const double T = config_.duration_s;
  const double z = std::clamp(t_s / T, 0.0, 1.0);
  const bool approach = z < config_.approach_end;
  const double z0 = approach ? 0.0 : config_.approach_end;
  const double z1 = approach ? config_.approach_end : config_.tilt_end;
  const double span_s = (z1 - z0) * T;
  double s, ds, dds;
  minimumJerk((z - z0) / (z1 - z0), &s, &ds, &dds);
  // The segment's path is piecewise linear in its parameter s in [0, 1] through `knots` postures.
  const int segments = approach ? 1 : static_cast<int>(tilt_.size()) - 1;
  const int k = std::min(static_cast<int>(s * segments), segments - 1);
  const RobotJoints& a = approach ? q_start_ : tilt_[k];
  const RobotJoints& b = approach ? tilt_.front() : tilt_[k + 1];
  const RobotJoints dq_ds = segments * (b - a);
  JointSample out;
  out.q_rad = a + (s * segments - k) * (b - a);
  out.qd_radps = (ds / span_s) * dq_ds;
  out.qdd_radps2 = (dds / (span_s * span_s)) * dq_ds;
  return out;
}

CoffeeTeacher::CoffeeTeacher(const TeacherArm& arm, const CoffeeTeacherConfig& config)
    : arm_(arm), config_(config) {
  constexpr const char* kWhere = "CoffeeTeacher";
  TTLAB_CHECK(config.duration_s > 0.0, kWhere, "duration_s is ", config.duration_s,
              ", expected > 0");
  TTLAB_CHECK(config.approach_end > 0.0 && config.approach_end < config.tilt_end &&
                  config.tilt_end <= 1.0,
              kWhere, "phases approach_end = ", config.approach_end, ", tilt_end = ",
              config.tilt_end, ", expected 0 < approach_end < tilt_end <= 1");
  TTLAB_CHECK(config.tilt_knots >= 1, kWhere, "tilt_knots is ", config.tilt_knots,
              ", expected >= 1");
  TTLAB_CHECK(config.aim_sd_m >= 0.0 && config.height_sd_m >= 0.0 && config.tilt_sd_rad >= 0.0,
              kWhere, "standard deviations must be >= 0");
  // Seed: elbow bent forward, wrist turned so frame 7's x points up with the handle forward.
  const RobotJoints seed = (RobotJoints() << 0.0, 0.6, 0.0, 1.9, 0.0, -0.9, 1.5708).finished();
  const auto q = scoopPosture(arm_, config.start_lip_W, Eigen::Vector3d::UnitZ(), seed);
  TTLAB_CHECK(q.has_value(), kWhere, "no IK solution for the start posture at ",
              config.start_lip_W.transpose());
  q_home_ = *q;
}

std::optional<CoffeePour> CoffeeTeacher::planWith(const Eigen::Vector3d& p_WCentre, double tilt_rad,
                                                  const RobotJoints& q_start) const {
  // Tilt towards the lip side: the lip wall's outward direction (frame 7's +y) at "above",
  // found at the centre first, then the lip moved back against it.
  const auto q_centre = scoopPosture(arm_, p_WCentre, Eigen::Vector3d::UnitZ(), q_start);
  if (!q_centre) return std::nullopt;
  Eigen::Vector3d side_W = WamKinematics(arm_.kinematics).forward(*q_centre).linear().col(1);
  side_W.z() = 0.0;
  if (side_W.norm() < 1e-6) return std::nullopt;
  side_W.normalize();
  const Eigen::Vector3d p_WLip = p_WCentre - config_.lip_back_m * side_W;
  const auto q_above = scoopPosture(arm_, p_WLip, Eigen::Vector3d::UnitZ(), *q_centre);
  if (!q_above) return std::nullopt;
  std::vector<RobotJoints> tilt{*q_above};
  constexpr double kHorizontal_rad = 0.5 * 3.14159265358979323846;
  for (int k = 1; k <= config_.tilt_knots; ++k) {
    const double angle = tilt_rad * k / config_.tilt_knots;
    const Eigen::Vector3d n_W =
        std::cos(angle) * Eigen::Vector3d::UnitZ() + std::sin(angle) * side_W;
    const double descent =
        tilt_rad > kHorizontal_rad
            ? std::max(0.0, (angle - kHorizontal_rad) / (tilt_rad - kHorizontal_rad))
            : 0.0;
    const Eigen::Vector3d p_WLipNow = p_WLip - descent * config_.pour_drop_m * Eigen::Vector3d::UnitZ();
    const auto q = scoopPosture(arm_, p_WLipNow, n_W, tilt.back());
    if (!q) return std::nullopt;
    tilt.push_back(*q);
  }
  return CoffeePour(q_start, std::move(tilt), config_);
}

std::optional<CoffeePour> CoffeeTeacher::plan(const Eigen::Vector3d& p_WOpening,
                                              const RobotJoints& q_start,
                                              std::mt19937_64& rng) const {
  std::normal_distribution<double> n01(0.0, 1.0);
  const Eigen::Vector3d p_WLip =
      p_WOpening + Eigen::Vector3d(config_.aim_sd_m * n01(rng), config_.aim_sd_m * n01(rng),
                                   config_.pour_height_m + config_.height_sd_m * n01(rng));
  return planWith(p_WLip, config_.tilt_rad + config_.tilt_sd_rad * n01(rng), q_start);
}

std::optional<CoffeePour> CoffeeTeacher::planExact(const Eigen::Vector3d& p_WOpening,
                                                   const RobotJoints& q_start) const {
  return planWith(p_WOpening + Eigen::Vector3d(0.0, 0.0, config_.pour_height_m), config_.tilt_rad,
                  q_start);
}

}  // namespace ttlab::policies
