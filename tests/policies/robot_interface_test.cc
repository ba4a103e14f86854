// Tests for policies/robot_interface.h.
#include "policies/robot_interface.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace ttlab::policies {
namespace {

// q_j(t) = sin(t + j): smooth, with known derivatives.
JointSample sineSample(double t) {
  JointSample s;
  for (int j = 0; j < kRobotDofs; ++j) {
    s.q_rad(j) = std::sin(t + j);
    s.qd_radps(j) = std::cos(t + j);
    s.qdd_radps2(j) = -std::sin(t + j);
  }
  return s;
}

TEST(JointTrajectory, InterpolatesBetweenSamples) {
  const double dt = 0.002;
  JointTrajectory traj(1.0, dt);
  for (int k = 0; k <= 100; ++k) traj.append(sineSample(k * dt));
  EXPECT_DOUBLE_EQ(traj.endTime(), 1.0 + 100 * dt);
  for (double s : {0.0, 0.0013, 0.05, 0.1111, 0.2}) {
    const JointSample got = traj.at(1.0 + s);
    const JointSample want = sineSample(s);
    // Cubic Hermite error is O(dt^4) ~ 1e-12 for q and O(dt^3) for qd; qdd is linear, O(dt^2).
    EXPECT_LT((got.q_rad - want.q_rad).cwiseAbs().maxCoeff(), 1e-10) << s;
    EXPECT_LT((got.qd_radps - want.qd_radps).cwiseAbs().maxCoeff(), 1e-6) << s;
    EXPECT_LT((got.qdd_radps2 - want.qdd_radps2).cwiseAbs().maxCoeff(), 1e-5) << s;
  }
}

TEST(JointTrajectory, HoldsFirstBeforeAndStopsAfterEnd) {
  JointTrajectory traj(0.5, 0.01);
  traj.append(sineSample(0.0));
  traj.append(sineSample(0.01));
  EXPECT_EQ(traj.at(0.0).q_rad, sineSample(0.0).q_rad);
  EXPECT_EQ(traj.at(0.0).qd_radps, sineSample(0.0).qd_radps);
  const JointSample after = traj.at(3.0);
  EXPECT_EQ(after.q_rad, sineSample(0.01).q_rad);
  EXPECT_EQ(after.qd_radps, RobotJoints::Zero());
  EXPECT_EQ(after.qdd_radps2, RobotJoints::Zero());
  const JointTrajectory hold = JointTrajectory::hold(2.0, RobotJoints::Constant(0.3));
  EXPECT_EQ(hold.at(5.0).q_rad, RobotJoints::Constant(0.3));
}

TEST(JointTrajectory, RejectsBadInput) {
  EXPECT_THAT([] { JointTrajectory(0.0, 0.0); },
              testing::ThrowsMessage<std::invalid_argument>(
                  "JointTrajectory: dt_s is 0, expected > 0"));
  JointTrajectory traj(0.0, 0.002);
  JointSample bad;
  bad.q_rad(3) = std::nan("");
  EXPECT_THAT([&] { traj.append(bad); },
              testing::ThrowsMessage<std::invalid_argument>(
                  "JointTrajectory::append: sample 0 has non-finite entries"));
  EXPECT_THAT([&] { traj.at(0.0); },
              testing::ThrowsMessage<std::invalid_argument>(
                  "JointTrajectory::at: the trajectory is empty"));
}

}  // namespace
}  // namespace ttlab::policies
