#include "core/kinematics/wam_kinematics.h"

#include <cmath>
#include <numbers>

#include "core/check.h"

namespace ttlab {
namespace {

Eigen::Isometry3d dhTransform(const DhLink& link, double q_rad) {
  const double theta = q_rad + link.theta_offset_rad;
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(link.alpha_rad), sa = std::sin(link.alpha_rad);
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() << ct, -st * ca, st * sa,
                st, ct * ca, -ct * sa,
                0.0, sa, ca;
  x.translation() << link.a_m * ct, link.a_m * st, link.d_m;
  return x;
}

}  // namespace

const std::array<DhLink, 7>& WamKinematics::dhTable() {
  constexpr double kHalfPi = std::numbers::pi / 2.0;
  static const std::array<DhLink, 7> table = {{
      {0.0, -kHalfPi, 0.0, 0.0},
      {0.0, kHalfPi, 0.0, 0.0},
      {0.045, -kHalfPi, 0.55, 0.0},
      {-0.045, kHalfPi, 0.0, 0.0},
      {0.0, -kHalfPi, 0.30, 0.0},
      {0.0, kHalfPi, 0.0, 0.0},
      {0.0, 0.0, 0.0609, 0.0},
  }};
  return table;
}

WamKinematics::WamKinematics(const WamKinematicsConfig& config) : config_(config) {}

std::array<Eigen::Isometry3d, 9> WamKinematics::frames(const Vector7d& q) const {
  std::array<Eigen::Isometry3d, 9> out;
  out[0] = config_.X_WB;
  for (int i = 0; i < 7; ++i) out[i + 1] = out[i] * dhTransform(dhTable()[i], q[i]);
  out[8] = out[7] * config_.X_7T;
  return out;
}

Eigen::Isometry3d WamKinematics::forward(const Vector7d& q) const { return frames(q)[8]; }

Eigen::Vector3d WamKinematics::position(const Vector7d& q) const {
  return forward(q).translation();
}

Eigen::Matrix<double, 3, 7> WamKinematics::positionJacobian(const Vector7d& q) const {
  Eigen::Matrix<double, 3, 7> jac;
  Eigen::Vector3d p;
  positionJacobian(Eigen::VectorXd(q), p, jac);
  return jac;
}

Eigen::Isometry3d WamKinematics::taskPose(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  TTLAB_CHECK(q.size() == 7, "WamKinematics::taskPose", "q has ", q.size(), " entries, expected 7");
  return forward(Vector7d(q));
}

void WamKinematics::positionJacobian(const Eigen::Ref<const Eigen::VectorXd>& q,
                                     Eigen::Vector3d& p_W,
                                     Eigen::Ref<Eigen::Matrix3Xd> J_W) const {
  TTLAB_CHECK(q.size() == 7, "WamKinematics::positionJacobian", "q has ", q.size(),
              " entries, expected 7");
  TTLAB_CHECK(J_W.cols() == 7, "WamKinematics::positionJacobian", "J_W has ", J_W.cols(),
              " columns, expected 7");
  // Revolute joint i turns about z_{i-1} through o_{i-1}: dp/dq_i = z_{i-1} x (p - o_{i-1}).
  std::array<Eigen::Vector3d, 7> axis, origin;
  Eigen::Isometry3d x = config_.X_WB;
  for (int i = 0; i < 7; ++i) {
    axis[i] = x.linear().col(2);
    origin[i] = x.translation();
    x = x * dhTransform(dhTable()[i], q[i]);
  }
  p_W = (x * config_.X_7T).translation();
  for (int i = 0; i < 7; ++i) J_W.col(i) = axis[i].cross(p_W - origin[i]);
}

}  // namespace ttlab
