// Tests for sim/coffee_grinder.h in models/coffee_task.xml: a bean dropped into the open hopper is
// ground and its grounds come out at the spout, only while the crank turns; parked bodies stay
// where they are parked; and coffee.xml (table 2.2's scene) has no grinder mechanism.
#include "sim/coffee_grinder.h"

#include <gtest/gtest.h>

#include "sim/arm_controller.h"
#include "sim/coffee_world.h"
#include "tests/sim/mujoco_fixture.h"

namespace ttlab::sim {
namespace {

class CoffeeGrinderTest : public MujocoTest {};

const ArmVector kArmUp = ArmVector::Zero();  // far from the grinder and the machine
const Eigen::Vector3d kMachine_W(0.0, -1.11, 0.75);
const Eigen::Vector3d kGrinder_W(-0.40, -1.25, 0.75);

CoffeeWorldConfig taskScene() {
  CoffeeWorldConfig c;
  c.scene_file = "coffee_task.xml";
  return c;
}

void placeBean(CoffeeWorld& w, int i, const Eigen::Vector3d& p_W) {
  const int joint =
      mj_name2id(w.model(), mjOBJ_JOINT, ("bean" + std::to_string(i) + "_free").c_str());
  mjtNum* q = w.data()->qpos + w.model()->jnt_qposadr[joint];
  mjtNum* v = w.data()->qvel + w.model()->jnt_dofadr[joint];
  for (int k = 0; k < 3; ++k) q[k] = p_W[k];
  for (int k = 0; k < 6; ++k) v[k] = 0.0;
}

// Steps `seconds` with the arm held at kArmUp; `each` runs after every step.
template <typename Each>
void run(CoffeeWorld& w, ArmController& controller, double seconds, Each each) {
  DesiredJoints desired;
  desired.q_rad = kArmUp;
  const int steps = static_cast<int>(std::lround(seconds / w.timestep()));
  for (int i = 0; i < steps; ++i) {
    if (i % 2 == 0) controller.update(w.model(), w.data(), desired);
    w.step();
    each();
  }
}

TEST_F(CoffeeGrinderTest, TableTwoTwoSceneHasNoMechanism) {
  CoffeeWorld w;
  EXPECT_EQ(w.grinder(), nullptr);
}

// A bean dropped 10 cm above the hopper's opening falls in and is parked; nothing leaves the spout
// until the crank turns; then both of its clumps appear at the spout exit at rest, one after the
// other, and fall from there.
TEST_F(CoffeeGrinderTest, BeanInTheHopperIsGroundAndItsGroundsLeaveTheSpout) {
  CoffeeWorld w(taskScene());
  ASSERT_NE(w.grinder(), nullptr);
  CoffeeGrinder& g = *w.grinder();
  std::mt19937_64 rng(1);
  w.reset(kArmUp, kMachine_W, kGrinder_W, rng);
  ArmController controller(w.model(), w.arm());
  placeBean(w, 0, g.hopperTop(w.data()) + Eigen::Vector3d(0.01, -0.005, 0.10));
  mj_forward(w.model(), w.data());
  run(w, controller, 0.5, [] {});
  EXPECT_TRUE(g.beanGround(0));
  EXPECT_EQ(g.beansGround(), 1);
  EXPECT_EQ(g.groundsReleased(), 0);  // the crank has not turned
  g.setCranking(true);
  const Eigen::Vector3d exit = g.spoutExit(w.data());
  int seen = 0;
  double lowest_z = exit.z();
  run(w, controller, 0.5, [&] {
    // A clump just released has moved at most one step's free fall (g dt^2 = 10 um) from the exit.
    if (g.groundsReleased() > seen) {
      EXPECT_LT((g.groundsPosition(w.data(), seen) - exit).norm(), 1e-4) << seen;
      ++seen;
    }
    if (seen > 0) lowest_z = std::min(lowest_z, g.groundsPosition(w.data(), 0).z());
  });
  EXPECT_EQ(g.groundsReleased(), 2);  // grounds_per_bean of one bean, no more
  EXPECT_EQ(seen, 2);
  EXPECT_LT(lowest_z, exit.z() - 0.1);  // it fell (towards the table, 17 cm below the exit)
  EXPECT_EQ(w.warningCount(), 0);
}

// Parked clumps and ground beans stay at their parking points (no drift accumulates over 2000
// steps: each step starts from the parked state, so at most one step's fall, 10 um, is seen).
TEST_F(CoffeeGrinderTest, ParkedBodiesDoNotMove) {
  CoffeeWorld w(taskScene());
  CoffeeGrinder& g = *w.grinder();
  std::mt19937_64 rng(2);
  w.reset(kArmUp, kMachine_W, kGrinder_W, rng);
  ArmController controller(w.model(), w.arm());
  placeBean(w, 3, g.hopperTop(w.data()) + Eigen::Vector3d(0.0, 0.0, -0.03));  // inside the cup
  mj_forward(w.model(), w.data());
  w.step();
  ASSERT_TRUE(g.beanGround(3));
  std::vector<Eigen::Vector3d> start;
  for (int k = 0; k < g.numGrounds(); ++k) start.push_back(g.groundsPosition(w.data(), k));
  const Eigen::Vector3d bean_start = w.beanPosition(3);
  double worst = 0.0;
  run(w, controller, 2.0, [&] {
    for (int k = 0; k < g.numGrounds(); ++k) {
      worst = std::max(worst, (g.groundsPosition(w.data(), k) - start[k]).norm());
    }
    worst = std::max(worst, (w.beanPosition(3) - bean_start).norm());
  });
  EXPECT_LT(worst, 2e-5);
  EXPECT_GT(bean_start.z(), 5.0);  // parked out of sight, above the cameras
  EXPECT_EQ(g.groundsReleased(), 0);
}

// Beans still in the scoop are not ground: only the hopper's inside counts.
TEST_F(CoffeeGrinderTest, BeansOutsideTheHopperAreNotGround) {
  CoffeeWorld w(taskScene());
  std::mt19937_64 rng(3);
  w.reset(kArmUp, kMachine_W, kGrinder_W, rng);
  const CoffeeGrinder& g = *w.grinder();
  EXPECT_FALSE(g.insideHopper(w.data(), g.hopperTop(w.data()) + Eigen::Vector3d(0, 0, 0.01)));
  EXPECT_FALSE(g.insideHopper(
      w.data(), g.hopperTop(w.data()) + Eigen::Vector3d(g.hopperInnerRadius() + 0.001, 0, -0.03)));
  EXPECT_TRUE(g.insideHopper(w.data(), g.hopperTop(w.data()) + Eigen::Vector3d(0, 0, -0.03)));
  for (int s = 0; s < 100; ++s) w.step();
  EXPECT_EQ(g.beansGround(), 0);
}

}  // namespace
}  // namespace ttlab::sim
