// Tests for sim/judge.h.
#include "sim/judge.h"

#include <gtest/gtest.h>

#include "tests/sim/mujoco_fixture.h"

namespace ttlab::sim {
namespace {

using Eigen::Vector3d;

class JudgeTest : public MujocoTest {};

// Fires a ball head-on at arm a's blade (held kinematically with joint 6 at q6) and judges it.
EpisodeOutcome fireAtRacket(World& world, double q6, double speed, double seconds) {
  world.resetHome();
  ArmVector q = world.homeQ(0);
  q[5] = q6;
  world.setArmState(0, q, ArmVector::Zero());
  world.setArmState(1, ArmVector::Zero(), ArmVector::Zero());  // park b straight up
  world.forward();
  const Eigen::Isometry3d X = world.racketPose(0);
  Vector3d n = X.linear().col(2);
  if (n.y() < 0.0) n = -n;  // the face towards the table
  BallState s;
  s.v_W = -speed * n;
  s.p_W = X.translation() + 0.3 * n;
  world.setBall(s);
  Judge judge({0});
  const int steps = static_cast<int>(seconds / world.timestep());
  for (int i = 0; i < steps && !judge.decided(); ++i) {
    world.setArmState(0, q, ArmVector::Zero());
    world.setArmState(1, ArmVector::Zero(), ArmVector::Zero());
    world.step();
    judge.observe(world, false);
  }
  return judge.outcome();
}

TEST_F(JudgeTest, UpturnedRacketReturnsTheBallOverTheNet) {
  World world;
  // Face normal (0, 0.70, 0.71): the ball leaves at 45 degrees towards the opponent.
  const EpisodeOutcome o = fireAtRacket(world, -0.6, 5.0, 2.0);
  EXPECT_TRUE(o.hit);
  EXPECT_EQ(o.racket_hits, 1);
  EXPECT_TRUE(o.crossed_net);
  EXPECT_TRUE(o.landed);
  EXPECT_GT(o.landing_point_W.y(), 0.0);
  EXPECT_TRUE(o.success);
  EXPECT_FALSE(o.dangerous());
}

TEST_F(JudgeTest, DownturnedRacketHitsButFails) {
  World world;
  // Face normal (0, 0.92, -0.40): the return goes down onto the robot's own half.
  const EpisodeOutcome o = fireAtRacket(world, 0.6, 7.0, 2.0);
  EXPECT_TRUE(o.hit);
  EXPECT_FALSE(o.crossed_net);
  EXPECT_TRUE(o.landed);
  EXPECT_LT(o.landing_point_W.y(), 0.0);
  EXPECT_FALSE(o.success);
}

TEST_F(JudgeTest, CountsRacketOnTableAndJointLimitFaults) {
  World world;
  world.resetHome();
  // Fold the shoulder forward until the racket rests on the table; j4 past its upper limit.
  ArmVector q = world.homeQ(0);
  q[1] = 1.6;
  q[3] = 3.3;
  Judge judge({0});
  for (int i = 0; i < 5; ++i) {
    world.setArmState(0, q, ArmVector::Zero());
    world.step();
    judge.observe(world, true);
  }
  EXPECT_GT(judge.outcome().position_limit_steps, 0);
  EXPECT_EQ(judge.outcome().torque_limit_steps, 5);
  EXPECT_TRUE(judge.outcome().dangerous());
  EXPECT_FALSE(judge.outcome().hit);
}

}  // namespace
}  // namespace ttlab::sim
