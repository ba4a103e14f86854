// Tests for experiments/lab/coffee_vision.h: the rendered cameras find the machine's ball about as
// well as the geometric model of them, and the report leaves the world's state alone.
#include "experiments/lab/coffee_vision.h"

#include <gtest/gtest.h>

#include "core/random.h"
#include "policies/coffee_teacher.h"

namespace ttlab::experiments {
namespace {

const Eigen::Vector3d kAreaCentre_W(0.0, -1.11, 0.75);
const Eigen::Vector3d kGrinder_W(-0.48, -1.11, 0.75);

// A detector trained on 10 rendered frames reports the ball at 8 new placements within 6 mm: the
// geometric model (1.3 px noise, 30 frames) is off by about 2 mm, the rendered centroid by a
// fraction of a pixel more, and 6 mm is about 1.2 px at the cameras' 3 m (a detector that locks
// onto anything but the ball is off by centimetres). No placement may go unreported.
TEST(CoffeeVision, RenderedCamerasReportTheMachineBall) {
  sim::CoffeeWorld world;
  const policies::CoffeeTeacher teacher(policies::coffeeTeacherArm(world.lipInFlange()));
  CoffeeDetectorTraining scene;
  scene.frames = 10;
  scene.p_WAreaCentre = kAreaCentre_W;
  scene.width_m = 0.594;
  scene.height_m = 0.42;
  scene.p_WGrinder = kGrinder_W;
  scene.q_arm_rad = teacher.startJoints();
  std::mt19937_64 train_rng = makeRng(3, {});
  const vision::BallClassifier classifier = trainCoffeeDetector(scene, train_rng);

  CoffeeVisionConfig config;
  config.mode = CoffeeVision::kRendered;
  std::mt19937_64 rng = makeRng(4, {});
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d p_WMachine =
        kAreaCentre_W + Eigen::Vector3d(0.594 * u(rng), 0.42 * u(rng), 0.0);
    world.reset(teacher.startJoints(), p_WMachine, kGrinder_W, rng);
    const int nq = world.model()->nq;
    const Eigen::VectorXd qpos_before = Eigen::Map<const Eigen::VectorXd>(world.data()->qpos, nq);
    const auto report = observeMachineBall(config, world, rng, &classifier);
    ASSERT_TRUE(report.has_value()) << "placement " << k;
    EXPECT_LT((*report - world.machineBallPosition()).norm(), 0.006) << "placement " << k;
    EXPECT_EQ(qpos_before, Eigen::Map<const Eigen::VectorXd>(world.data()->qpos, nq));
  }
}

TEST(CoffeeVision, RenderedNeedsAClassifier) {
  sim::CoffeeWorld world;
  const policies::CoffeeTeacher teacher(policies::coffeeTeacherArm(world.lipInFlange()));
  std::mt19937_64 rng = makeRng(5, {});
  world.reset(teacher.startJoints(), kAreaCentre_W, kGrinder_W, rng);
  CoffeeVisionConfig config;
  config.mode = CoffeeVision::kRendered;
  EXPECT_THROW(observeMachineBall(config, world, rng), std::invalid_argument);
}

}  // namespace
}  // namespace ttlab::experiments
