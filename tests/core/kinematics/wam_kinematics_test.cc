// Tests for core/kinematics/wam_kinematics.h.
#include "core/kinematics/wam_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace ttlab {
namespace {

TEST(WamKinematicsTest, UprightArmStacksTheLinkLengths) {
  const WamKinematics wam;
  // q = 0 points the arm straight up: the +-0.045 elbow offsets cancel, heights add up to
  // 0.55 + 0.30 + 0.0609 m. Exact up to round-off (1e-12 m).
  const Eigen::Vector3d p = wam.position(Vector7d::Zero());
  EXPECT_NEAR(p.x(), 0.0, 1e-12);
  EXPECT_NEAR(p.y(), 0.0, 1e-12);
  EXPECT_NEAR(p.z(), 0.9109, 1e-12);
  const auto frames = wam.frames(Vector7d::Zero());
  EXPECT_NEAR(frames[3].translation().x(), 0.045, 1e-12);  // elbow offset
  EXPECT_NEAR(frames[3].translation().z(), 0.55, 1e-12);
}

TEST(WamKinematicsTest, BaseJointsRotateRigidly) {
  const WamKinematics wam;
  Vector7d q;
  q << 0.0, 0.7, -0.3, 1.1, 0.4, -0.6, 0.2;
  const Eigen::Vector3d p = wam.position(q);
  // Joint 1 is the world z axis through the shoulder: turning it rotates p about z.
  Vector7d turned = q;
  turned[0] = 0.9;
  const Eigen::Vector3d expected = Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitZ()) * p;
  EXPECT_LT((wam.position(turned) - expected).norm(), 1e-12);
  // Joint 2 also passes through the shoulder (the origin): the distance to it is unchanged.
  Vector7d pitched = q;
  pitched[1] = -1.2;
  EXPECT_NEAR(wam.position(pitched).norm(), p.norm(), 1e-12);
}

TEST(WamKinematicsTest, JacobianMatchesCentralDifferences) {
  WamKinematicsConfig config;
  config.X_WB.translation() << 0.2, -1.0, 0.9;
  config.X_WB.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  config.X_7T.translation() << 0.0, 0.05, 0.3;  // racket centre off the flange
  const WamKinematics wam(config);
  Vector7d q;
  q << 0.3, -0.5, 0.8, 1.4, -0.2, 0.6, -1.0;
  const Eigen::Matrix<double, 3, 7> jac = wam.positionJacobian(q);
  const double h = 1e-6;
  for (int i = 0; i < 7; ++i) {
    Vector7d plus = q, minus = q;
    plus[i] += h;
    minus[i] -= h;
    const Eigen::Vector3d fd = (wam.position(plus) - wam.position(minus)) / (2 * h);
    // O(h^2) truncation (~1e-12) plus round-off ~1e-16 / h: 1e-8 m/rad.
    EXPECT_LT((jac.col(i) - fd).norm(), 1e-8) << "joint " << i;
  }
  // The interface entry point agrees with the fixed-size one.
  Eigen::Vector3d p;
  Eigen::Matrix3Xd jac_dyn(3, 7);
  wam.positionJacobian(Eigen::VectorXd(q), p, jac_dyn);
  EXPECT_LT((p - wam.position(q)).norm(), 1e-15);
  EXPECT_LT((jac_dyn - jac).norm(), 1e-15);
}

TEST(WamKinematicsTest, BaseAndToolTransformsCompose) {
  WamKinematicsConfig config;
  config.X_WB.translation() << 1.0, 2.0, 3.0;
  config.X_7T.translation() << 0.0, 0.0, 0.1;
  const WamKinematics wam(config);
  const Eigen::Vector3d p = wam.position(Vector7d::Zero());
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.y(), 2.0, 1e-12);
  EXPECT_NEAR(p.z(), 3.0 + 0.9109 + 0.1, 1e-12);
  const Eigen::Isometry3d x = wam.forward(Vector7d::Zero());
  EXPECT_LT((x.translation() - p).norm(), 1e-15);
}

}  // namespace
}  // namespace ttlab
