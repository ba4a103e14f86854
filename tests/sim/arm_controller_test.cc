// Tests for sim/arm_controller.h.
#include "sim/arm_controller.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/sim/mujoco_fixture.h"

namespace ttlab::sim {
namespace {

class ArmControllerTest : public MujocoTest {};

// Runs `seconds` of control at 500 Hz on 1 kHz physics; returns the largest joint error after
// `settle_s`. desired(t) gives the trajectory.
template <typename Desired>
double track(World& world, ArmController& controller, double seconds, double settle_s, Desired desired,
             bool* clipped = nullptr) {
  double worst = 0.0;
  const int steps = static_cast<int>(seconds / world.timestep());
  for (int i = 0; i < steps; ++i) {
    if (i % 2 == 0) {
      const ControlOutput out = controller.update(world, desired(world.time()));
      if (clipped && out.clipped) *clipped = true;
      EXPECT_TRUE((out.tau_nm.array().abs() <= world.arm(controller.arm()).torque_limit_nm.array() + 1e-12).all());
    }
    world.step();
    if (world.time() >= settle_s) {
      worst = std::max(worst, (world.armQ(controller.arm()) - desired(world.time()).q_rad).cwiseAbs().maxCoeff());
    }
  }
  return worst;
}

TEST_F(ArmControllerTest, HoldsHomeAndTracksASwing) {
  World world;
  for (int a = 0; a < 2; ++a) {
    world.resetHome();
    ArmController controller(world, a);
    ArmController other(world, 1 - a);
    const ArmVector home = world.homeQ(a);
    // The other arm is left to its own (un-powered) devices; park it by holding it too.
    auto hold = [&](double) {
      DesiredJoints d;
      d.q_rad = home;
      return d;
    };
    // Exact inverse dynamics at rest: the arm does not drift (1e-6 rad).
    EXPECT_LT(track(world, controller, 0.5, 0.0, hold), 1e-6);
    // A 1 Hz swing of every joint with amplitude 0.2 rad (0.1 rad for the wrist), within the
    // torque limits.
    const ArmVector amp = (ArmVector() << 0.2, 0.2, 0.2, 0.2, 0.1, 0.1, 0.1).finished();
    const double w = 2.0 * M_PI * 1.0;
    auto swing = [&](double t) {
      DesiredJoints d;
      d.q_rad = home + amp * std::sin(w * t);
      d.qd_radps = amp * w * std::cos(w * t);
      d.qdd_radps2 = -amp * w * w * std::sin(w * t);
      return d;
    };
    const double t0 = world.time();
    auto swing_from_now = [&](double t) { return swing(t - t0); };
    // Feedforward from the model makes tracking tight; the residual comes from the 500 Hz zero-order
    // hold of the torque and the explicit step: 5 mrad leaves margin.
    // The swing starts at full speed from rest: judge after the PD has absorbed that (0.3 s).
    bool clipped = false;
    EXPECT_LT(track(world, controller, 1.3, t0 + 0.3, swing_from_now, &clipped), 5e-3) << "arm " << a;
    EXPECT_FALSE(clipped);
  }
  EXPECT_EQ(world.warningCount(), 0);
}

TEST_F(ArmControllerTest, ClipsTorquesAtTheLimitsAndSaysSo) {
  World world;
  ArmController controller(world, 0);
  bool clipped = false;
  auto violent = [&](double) {
    DesiredJoints d;
    d.q_rad = world.homeQ(0);
    d.qdd_radps2.setConstant(500.0);
    return d;
  };
  track(world, controller, 0.01, 1.0, violent, &clipped);
  EXPECT_TRUE(clipped);
}

}  // namespace
}  // namespace ttlab::sim
