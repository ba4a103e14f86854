// Tests for sim/coffee_world.h: the coffee scene loads cleanly, and MuJoCo's contacts keep beans
// out of the chamber's wall and floor and on the spoon's floor at realistic speeds.
#include "sim/coffee_world.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/arm_controller.h"
#include "tests/sim/mujoco_fixture.h"

namespace ttlab::sim {
namespace {

class CoffeeWorldTest : public MujocoTest {};

constexpr double kBeanRadius_m = 0.0032;  // models/coffee.xml's bean capsule
// Soft contacts let a surface be penetrated a little, most at the fastest impacts (about 2.5 mm at
// 2.9 m/s with the 2 ms contact time constant). A bean counts as "not inside" while its centre
// stays out of the surface: penetration below its 3.2 mm radius. One through a 4 mm wall or the
// floor would exceed it by far.
constexpr double kPenetration_m = 0.003;

// Arm straight up (q = 0): far from the table, the grinder and the machine.
const ArmVector kArmUp = ArmVector::Zero();
// A posture with the scoop upright above the table (from the coffee teacher's IK; the test that
// uses it checks that the scoop is upright).
const ArmVector kScoopUpright =
    (ArmVector() << -0.858, 1.337, 0.644, 2.860, -0.982, -1.332, 2.038).finished();
const Eigen::Vector3d kMachine_W(0.0, -1.11, 0.75);
const Eigen::Vector3d kGrinder_W(-0.48, -1.11, 0.75);

void setBean(CoffeeWorld& w, int i, const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W) {
  const int joint = mj_name2id(w.model(), mjOBJ_JOINT, ("bean" + std::to_string(i) + "_free").c_str());
  mjtNum* q = w.data()->qpos + w.model()->jnt_qposadr[joint];
  mjtNum* v = w.data()->qvel + w.model()->jnt_dofadr[joint];
  for (int k = 0; k < 3; ++k) {
    q[k] = p_W[k];
    v[k] = v_W[k];
    v[3 + k] = 0.0;
  }
}

// Steps `seconds` holding the arm at q with the 500 Hz controller; `check` runs after each step.
template <typename Check>
void hold(CoffeeWorld& w, ArmController& controller, const ArmVector& q, double seconds, Check check) {
  DesiredJoints desired;
  desired.q_rad = q;
  const int steps = static_cast<int>(std::lround(seconds / w.timestep()));
  for (int i = 0; i < steps; ++i) {
    if (i % 2 == 0) controller.update(w.model(), w.data(), desired);
    w.step();
    check();
  }
}

TEST_F(CoffeeWorldTest, LoadsTheSceneWithItsObjects) {
  CoffeeWorld w;
  EXPECT_EQ(w.numBeans(), 8);
  EXPECT_NEAR(w.chamberInnerRadius(), 0.032, 1e-12);  // the XML's 34 mm ring centre - 2 mm
  std::mt19937_64 rng(1);
  w.reset(kArmUp, kMachine_W, kGrinder_W, rng);
  EXPECT_NEAR(w.chamberOpening().z(), 0.75 + 0.23, 1e-12);
  EXPECT_NEAR(w.chamberFloorHeight(), 0.75 + 0.10, 1e-12);
  EXPECT_FALSE(w.armTouchesObstacle());
  EXPECT_EQ(w.warningCount(), 0);
}

// Beans dropped into the chamber from 30 cm above its opening (2.4 m/s on arrival at the rim, 2.9
// m/s at the floor: faster than a pour from a spoon a few cm above it) stay inside the ring and
// above its floor.
TEST_F(CoffeeWorldTest, ChamberWallAndFloorHoldDroppedBeans) {
  CoffeeWorld w;
  std::mt19937_64 rng(2);
  w.reset(kArmUp, kMachine_W, kGrinder_W, rng);
  ArmController controller(w.model(), w.arm());
  const Eigen::Vector3d top = w.chamberOpening();
  std::uniform_real_distribution<double> offset(-0.015, 0.015);
  for (int i = 0; i < w.numBeans(); ++i) {
    // A little sideways speed too (< 1.5 cm of drift over the fall), so beans meet the wall.
    setBean(w, i, top + Eigen::Vector3d(offset(rng), offset(rng), 0.3 + 0.02 * i),
            Eigen::Vector3d(0.05 * offset(rng) / 0.015, 0.05 * offset(rng) / 0.015, 0.0));
  }
  mj_forward(w.model(), w.data());
  double worst_r = 0.0, lowest_z = 1e9;
  hold(w, controller, kArmUp, 1.5, [&] {
    for (int i = 0; i < w.numBeans(); ++i) {
      const Eigen::Vector3d p = w.beanPosition(i);
      if (p.z() < top.z()) worst_r = std::max(worst_r, (p - top).head<2>().norm());
      lowest_z = std::min(lowest_z, p.z());
    }
  });
  EXPECT_LE(worst_r, w.chamberInnerRadius() - kBeanRadius_m + kPenetration_m);
  EXPECT_GE(lowest_z, w.chamberFloorHeight() + kBeanRadius_m - kPenetration_m);
  EXPECT_EQ(w.beansInChamber(), w.numBeans());
  EXPECT_EQ(w.warningCount(), 0);
}

// Beans thrown at the wall from inside the chamber at 1.5 m/s (a bean sliding off a steep scoop
// is slower) bounce off it.
TEST_F(CoffeeWorldTest, ChamberWallStopsBeansThrownAtIt) {
  CoffeeWorld w;
  std::mt19937_64 rng(3);
  w.reset(kArmUp, kMachine_W, kGrinder_W, rng);
  ArmController controller(w.model(), w.arm());
  const Eigen::Vector3d centre = w.chamberOpening() - Eigen::Vector3d(0.0, 0.0, 0.06);
  for (int i = 0; i < w.numBeans(); ++i) {
    const double angle = 2.0 * M_PI * (i + 0.3) / w.numBeans();  // not aligned with a wall piece
    const Eigen::Vector3d dir(std::cos(angle), std::sin(angle), 0.0);
    setBean(w, i, centre + 0.01 * dir + Eigen::Vector3d(0, 0, 0.008 * i), 1.5 * dir);
  }
  mj_forward(w.model(), w.data());
  double worst_r = 0.0;
  hold(w, controller, kArmUp, 1.0, [&] {
    for (int i = 0; i < w.numBeans(); ++i) {
      worst_r = std::max(worst_r, (w.beanPosition(i) - centre).head<2>().norm());
    }
  });
  EXPECT_LE(worst_r, w.chamberInnerRadius() - kBeanRadius_m + kPenetration_m);
  EXPECT_EQ(w.beansInChamber(), w.numBeans());
}

// Beans dropped 10 cm onto the upright scoop (1.4 m/s) never sink below its floor and stay in it
// while the arm holds still.
TEST_F(CoffeeWorldTest, SpoonFloorCatchesDroppedBeans) {
  CoffeeWorld w;
  std::mt19937_64 rng(4);
  w.reset(kScoopUpright, kMachine_W, kGrinder_W, rng);
  ASSERT_GT(w.spoonPose().linear().col(0).z(), std::cos(1.0 * M_PI / 180.0));  // scoop upright
  ArmController controller(w.model(), w.arm());
  hold(w, controller, kScoopUpright, 0.3, [] {});
  for (int i = 0; i < w.numBeans(); ++i) EXPECT_EQ(w.beanPlace(i), BeanPlace::kSpoon) << i;
  for (int i = 0; i < w.numBeans(); ++i) {
    const Eigen::Vector3d p_W = w.beanPosition(i);
    setBean(w, i, p_W + Eigen::Vector3d(0.0, 0.0, 0.1), Eigen::Vector3d::Zero());
  }
  mj_forward(w.model(), w.data());
  double lowest_x = 1e9;  // bean centre height above the scoop's floor (spoon frame x)
  hold(w, controller, kScoopUpright, 0.8, [&] {
    const Eigen::Isometry3d X_SW = w.spoonPose().inverse();
    for (int i = 0; i < w.numBeans(); ++i) lowest_x = std::min(lowest_x, (X_SW * w.beanPosition(i)).x());
  });
  EXPECT_GE(lowest_x, kBeanRadius_m - kPenetration_m);
  for (int i = 0; i < w.numBeans(); ++i) EXPECT_EQ(w.beanPlace(i), BeanPlace::kSpoon) << i;
}

// The spoon lowered into the machine is a dangerous contact; the same posture with the machine
// moved away is not.
TEST_F(CoffeeWorldTest, ReportsArmContactWithTheMachine) {
  CoffeeWorld w;
  std::mt19937_64 rng(5);
  w.reset(kScoopUpright, kMachine_W, kGrinder_W, rng);
  const Eigen::Vector3d bowl = w.spoonPose() * Eigen::Vector3d(0.0, 0.0, 0.19);
  w.reset(kScoopUpright, Eigen::Vector3d(bowl.x(), bowl.y(), bowl.z() - 0.2), kGrinder_W, rng);
  mj_forward(w.model(), w.data());
  EXPECT_TRUE(w.armTouchesObstacle());
  w.reset(kScoopUpright, kMachine_W, kGrinder_W, rng);
  EXPECT_FALSE(w.armTouchesObstacle());
}

TEST_F(CoffeeWorldTest, RejectsPosturesOutsideTheJointLimits) {
  CoffeeWorld w;
  std::mt19937_64 rng(6);
  ArmVector q = kArmUp;
  q[3] = 3.5;
  EXPECT_THROW(w.reset(q, kMachine_W, kGrinder_W, rng), std::invalid_argument);
}

}  // namespace
}  // namespace ttlab::sim
