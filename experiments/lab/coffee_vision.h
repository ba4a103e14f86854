// What the cameras report of the coffee machine's tracking ball (thesis 2.4.2: a table tennis ball
// attached to the machine, seen by the table tennis lab's vision system): its centre in the world
// frame W (m), from the consensus triangulation (vision/consensus.h) of the scene's cameras
// (models/cameras.xml, read back from the compiled model), by `mode`:
//   geometric  the ball's centre projected into every camera that sees it with Gaussian pixel
//              noise, over `frames` frames (60 Hz in the thesis); the found points averaged.
//   rendered   one off-screen frame per camera (OSMesa, experiments/lab/media.h) of the world as it
//              stands, the trained 5x5 unit + Algorithm 6 per image (vision/ball_detector.h), then
//              the consensus. The machine stands still and rendering is exact, so more frames
//              would show the same pixels: one frame is the whole observation.
//   truth      the centre itself.
// Every mode then adds isotropic Gaussian noise report_noise_m. Shared by the table 2.2 runner
// (coffee_pouring.cc) and the whole task (coffee_task.h).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <random>

#include "sim/coffee_world.h"
#include "vision/ball_classifier.h"
#include "vision/ball_detector.h"
#include "vision/camera.h"

namespace ttlab::experiments {

enum class CoffeeVision { kGeometric, kRendered, kTruth };

struct CoffeeVisionConfig {
  CoffeeVision mode = CoffeeVision::kGeometric;
  double pixel_noise_px = 1.3;  // geometric
  int frames = 30;              // geometric
  double report_noise_m = 0.0;
  vision::DetectorOptions detector;  // rendered
};

// The scene's camera rig as vision sees it. `world` must have been reset (camera poses are
// computed there); the rig is the same for every world of the scene.
vision::CameraRig coffeeCameraRig(const sim::CoffeeWorld& world);

// One report of the ball for `world` as it stands (as after CoffeeWorld::reset); nullopt if no
// consensus was found. `rendered` needs `classifier`, renders with a renderer kept per thread
// (rebound to each new world of the scene) and leaves the world's state as it was.
std::optional<Eigen::Vector3d> observeMachineBall(const CoffeeVisionConfig& c,
                                                  sim::CoffeeWorld& world, std::mt19937_64& rng,
                                                  const vision::BallClassifier* classifier = nullptr);

// The scene a coffee detector learns from: the machine uniform on the target area (its centre and
// W x, y sizes, m) widened by margin_m per side, the grinder and the arm where the trials have them.
struct CoffeeDetectorTraining {
  int frames = 40;
  Eigen::Vector3d p_WAreaCentre = Eigen::Vector3d::Zero();
  double width_m = 0.0;
  double height_m = 0.0;
  double margin_m = 0.1;
  Eigen::Vector3d p_WGrinder = Eigen::Vector3d::Zero();
  sim::ArmVector q_arm_rad = sim::ArmVector::Zero();
};

// The 5x5 unit trained (default options) on `frames` rendered frames of models/coffee.xml's
// cameras, a new machine position per frame; labels are the ball's projections (centre, radius
// f r / depth). Deterministic given `rng`.
vision::BallClassifier trainCoffeeDetector(const CoffeeDetectorTraining& scene,
                                           std::mt19937_64& rng);

}  // namespace ttlab::experiments
