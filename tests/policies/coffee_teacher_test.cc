// Tests for policies/coffee_teacher.h: the planned postures hit their targets on core's DH model,
// the trajectory is continuous and starts and ends at rest, and plans vary like a person's.
#include "policies/coffee_teacher.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/kinematics/wam_kinematics.h"

namespace ttlab::policies {
namespace {

// The lip of models/coffee_spoon.xml in frame 7 (site spoon_lip).
const Eigen::Vector3d kLip(0.02, 0.029, 0.19);
const Eigen::Vector3d kOpening(0.05, -1.1, 0.98);

TEST(CoffeeTeacherTest, PosturesPutTheLipOverTheOpening) {
  const CoffeeTeacher teacher(coffeeTeacherArm(kLip));
  const WamKinematics kin(teacher.arm().kinematics);
  // Start: scoop upright at the configured point (IK tolerance 0.5 mm, 2e-3 in the normal).
  const Eigen::Isometry3d X0 = kin.forward(teacher.startJoints());
  EXPECT_LT((X0.translation() - teacher.config().start_lip_W).norm(), 1e-3);
  EXPECT_GT(X0.linear().col(0).z(), 0.99);
  const auto pour = teacher.planExact(kOpening, teacher.startJoints());
  ASSERT_TRUE(pour.has_value());
  const Eigen::Isometry3d Xa = kin.forward(pour->above());
  const Eigen::Isometry3d Xp = kin.forward(pour->pour());
  const CoffeeTeacherConfig& c = teacher.config();
  // Above: upright, lip at pour height, lip_back_m short of the centre in the table plane.
  EXPECT_GT(Xa.linear().col(0).z(), 0.99);
  EXPECT_NEAR(Xa.translation().z(), kOpening.z() + c.pour_height_m, 1e-3);
  EXPECT_NEAR((Xa.translation() - kOpening).head<2>().norm(), c.lip_back_m, 1e-3);
  // Pour: the lip pour_drop_m lower, floor normal turned by tilt_rad (normal tolerance 2e-3).
  EXPECT_LT((Xp.translation() - Xa.translation() + c.pour_drop_m * Eigen::Vector3d::UnitZ()).norm(),
            1e-3);
  EXPECT_NEAR(std::acos(Xp.linear().col(0).z()), c.tilt_rad, 5e-3);
}

TEST(CoffeeTeacherTest, TrajectoryIsContinuousAndRestsAtItsEnds) {
  const CoffeeTeacher teacher(coffeeTeacherArm(kLip));
  const auto pour = teacher.planExact(kOpening, teacher.startJoints());
  ASSERT_TRUE(pour.has_value());
  const JointSample s0 = pour->sample(0.0), s1 = pour->sample(pour->duration());
  EXPECT_LT((s0.q_rad - teacher.startJoints()).norm(), 1e-12);
  EXPECT_LT(s0.qd_radps.norm(), 1e-12);
  EXPECT_LT((s1.q_rad - pour->pour()).norm(), 1e-12);
  EXPECT_LT(s1.qd_radps.norm(), 1e-12);
  // Velocity is the derivative of position on the approach (one quintic): central differences
  // agree to 1e-5 rad/s (O(h^2) truncation at h = 0.1 ms). Along the tilt the joints follow
  // straight lines between IK knots, so the velocity jumps at the knots: there only positions are
  // checked for continuity (no step above 5 mrad per ms).
  const CoffeeTeacherConfig& c = teacher.config();
  const double T = pour->duration();
  double worst = 0.0, max_jump = 0.0;
  JointSample prev = s0;
  for (double t = 0.001; t < T - 0.001; t += 0.001) {
    const JointSample s = pour->sample(t);
    if (t < c.approach_end * T - 0.001) {
      const RobotJoints fd = (pour->sample(t + 1e-4).q_rad - pour->sample(t - 1e-4).q_rad) / 2e-4;
      worst = std::max(worst, (fd - s.qd_radps).cwiseAbs().maxCoeff());
    }
    max_jump = std::max(max_jump, (s.q_rad - prev.q_rad).cwiseAbs().maxCoeff());
    prev = s;
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_LT(max_jump, 0.005);
}

TEST(CoffeeTeacherTest, PlansVaryWithTheRngAndRepeatWithItsSeed) {
  const CoffeeTeacher teacher(coffeeTeacherArm(kLip));
  std::mt19937_64 a(3), b(3), c(4);
  const auto pa = teacher.plan(kOpening, teacher.startJoints(), a);
  const auto pb = teacher.plan(kOpening, teacher.startJoints(), b);
  const auto pc = teacher.plan(kOpening, teacher.startJoints(), c);
  ASSERT_TRUE(pa && pb && pc);
  EXPECT_EQ(pa->pour(), pb->pour());
  EXPECT_GT((pa->pour() - pc->pour()).norm(), 1e-4);
}

TEST(CoffeeTeacherTest, RejectsBadPhases) {
  CoffeeTeacherConfig c;
  c.approach_end = 0.9;
  c.tilt_end = 0.8;
  EXPECT_THROW(CoffeeTeacher(coffeeTeacherArm(kLip), c), std::invalid_argument);
}

}  // namespace
}  // namespace ttlab::policies
