// Tests for policies/coffee_task_teacher.h: the knot path's timing, and a whole-task
// demonstration whose primitives join where one ends and the next starts, with the scoop upright
// under the spout during the hold.
#include "policies/coffee_task_teacher.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ttlab::policies {
namespace {

// models/coffee_spoon.xml's sites spoon_lip and spoon_bowl in frame 7 (m).
const Eigen::Vector3d kLip_7(0.02, 0.029, 0.19);
const Eigen::Vector3d kBowl_7(0.002, 0.0, 0.19);
// Nominal placements of configs/coffee_task.yaml and coffee_task_grinder.xml's site offsets.
const Eigen::Vector3d kGrinder_W(-0.40, -1.25, 0.75);
const Eigen::Vector3d kHopperTop_W = kGrinder_W + Eigen::Vector3d(0.0, 0.0, 0.40);
const Eigen::Vector3d kSpoutExit_W = kGrinder_W + Eigen::Vector3d(0.07, 0.0, 0.171);
const Eigen::Vector3d kOpening_W(0.0, -1.11, 0.98);

TEST(KnotPathTest, RestsBetweenSegmentsAndEndsAtTheLastKnot) {
  const RobotJoints a = RobotJoints::Zero();
  const RobotJoints b = RobotJoints::Constant(0.5);
  const RobotJoints c = RobotJoints::Constant(1.0);
  const KnotPath path({{0.5, 1.5, {a, b}}, {2.0, 3.0, {b, c}}}, 4.0);
  EXPECT_TRUE(path.sample(0.2).q_rad.isApprox(a));
  EXPECT_TRUE(path.sample(1.75).q_rad.isApprox(b));
  EXPECT_NEAR(path.sample(1.0).q_rad[0], 0.25, 1e-12);  // minimum jerk: halfway at mid-time
  EXPECT_TRUE(path.sample(3.5).q_rad.isApprox(c));
  EXPECT_TRUE(path.end().isApprox(c));
  // At rest at the segments' ends.
  EXPECT_LT(path.sample(1.5 - 1e-9).qd_radps.norm(), 1e-6);
  EXPECT_LT(path.sample(2.0).qd_radps.norm(), 1e-12);
  EXPECT_GT(path.sample(2.5).qd_radps[0], 0.0);
  EXPECT_THROW(KnotPath({{0.5, 1.5, {a, b}}, {1.0, 3.0, {b, c}}}, 4.0), std::invalid_argument);
  EXPECT_THROW(KnotPath({{0.5, 5.0, {a, b}}}, 4.0), std::invalid_argument);
}

// Joints agree to rounding where one primitive hands over to the next (1e-12 rad: the same
// postures evaluated twice).
TEST(CoffeeTaskTeacherTest, PrimitivesStartWhereThePreviousEnded) {
  const CoffeeTaskTeacher teacher(kLip_7, kBowl_7);
  std::mt19937_64 rng(7);
  const auto demo =
      teacher.demonstrate(kHopperTop_W, kSpoutExit_W, kOpening_W, teacher.startJoints(), rng);
  ASSERT_TRUE(demo.has_value());
  EXPECT_LT((demo->pour_beans.sample(0.0).q_rad - teacher.startJoints()).norm(), 1e-12);
  EXPECT_LT((demo->place.sample(0.0).q_rad - demo->pour_beans.end).norm(), 1e-12);
  EXPECT_LT((demo->pour_beans.sample(demo->pour_beans.duration_s).q_rad - demo->pour_beans.end)
                .norm(),
            1e-12);
  EXPECT_LT((demo->pour_grounds.sample(0.0).q_rad - demo->place.end).norm(), 1e-12);
  EXPECT_LT((demo->place.sample(demo->place.duration_s).q_rad - demo->place.end).norm(), 1e-12);
}

// The noise-free placement holds the bowl point under the spout (IK's 0.5 mm tolerance plus the
// line knots' interpolation, which is exact at the knots: 1 mm) with the scoop upright (IK's
// normal tolerance, 2e-3) throughout the hold, and ends rise_m above the approach point.
TEST(CoffeeTaskTeacherTest, HoldsTheScoopUprightUnderTheSpout) {
  const CoffeeTaskTeacher teacher(kLip_7, kBowl_7);
  std::mt19937_64 rng(8);
  const auto beans = teacher.beansTeacher().plan(kHopperTop_W, teacher.startJoints(), rng);
  ASSERT_TRUE(beans.has_value());
  const auto path = teacher.planPlace(kSpoutExit_W, beans->pour(), nullptr);
  ASSERT_TRUE(path.has_value());
  const CoffeePlaceConfig& c = teacher.config().place;
  const Eigen::Vector3d under = teacher.underSpout(kSpoutExit_W);
  for (double z = c.arrive_end; z <= c.leave_start; z += 0.05) {
    Eigen::Vector3d p_W, n_W;
    racketPose(teacher.bowlArm(), path->sample(z * c.duration_s).q_rad, &p_W, &n_W);
    EXPECT_LT((p_W - under).norm(), 1e-3) << z;
    EXPECT_GT(n_W.z(), 1.0 - 2e-3) << z;
  }
  Eigen::Vector3d p_W, n_W;
  racketPose(teacher.bowlArm(), path->end(), &p_W, &n_W);
  EXPECT_LT((p_W - (teacher.approachPoint(under) + Eigen::Vector3d(0, 0, c.rise_m))).norm(), 1e-3);
  EXPECT_NEAR(under.z(), kSpoutExit_W.z() - c.below_exit_m, 1e-12);
}

}  // namespace
}  // namespace ttlab::policies
