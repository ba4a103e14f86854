// What the cameras report of the coffee machine's tracking ball (thesis 2.4.2: a table tennis ball
// attached to the machine, seen by the table tennis lab's vision system). Geometric vision: the
// ball's centre projected into the scene's cameras (models/cameras.xml) with Gaussian pixel noise,
// consensus triangulation (vision/consensus.h) over `frames` frames (60 Hz in the thesis), the
// found points averaged, plus isotropic noise report_noise_m on the result; `truth` skips the
// cameras. Shared by the table 2.2 runner (coffee_pouring.cc) and the whole task (coffee_task.h).
// Frames and units: world W, m; pixels.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <random>

#include "sim/coffee_world.h"

namespace ttlab::experiments {

enum class CoffeeVision { kGeometric, kTruth };

struct CoffeeVisionConfig {
  CoffeeVision mode = CoffeeVision::kGeometric;
  double pixel_noise_px = 1.3;
  int frames = 30;
  double report_noise_m = 0.0;
};

// The mean consensus point of the ball; nullopt if no frame found it.
std::optional<Eigen::Vector3d> observeMachineBall(const CoffeeVisionConfig& c,
                                                  const sim::CoffeeWorld& world,
                                                  std::mt19937_64& rng);

}  // namespace ttlab::experiments
