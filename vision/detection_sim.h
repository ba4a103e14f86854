// The table-3.1 simulation of a detector: what each camera of a rig reports for a ball at p_W.
//
// A camera that sees the ball (in front, projection inside the image) reports its projection plus
// isotropic Gaussian pixel noise; with probability `detection_outlier_prob` the report is replaced by a
// uniformly random pixel of the image (thesis section 3.3.1). A camera that does not see the ball
// reports such a random pixel with the same probability and nothing otherwise. Units: metres,
// pixels; world frame W.
#pragma once

#include <random>
#include <vector>

#include <Eigen/Core>

#include "vision/camera.h"
#include "vision/consensus.h"

namespace ttlab::vision {

struct DetectionSimOptions {
  // The names of the config keys that set them (configs/table_3_1.yaml and every vision section).
  double pixel_noise_px = 1.3;        // standard deviation per image axis
  double detection_outlier_prob = 0.0;
};

struct SimulatedDetections {
  std::vector<Observation> observations;  // capacity kept across calls
  std::vector<bool> is_inlier;            // per observation: the ball (not a random pixel)
  int visible = 0;  // cameras that see the ball
  int inliers = 0;  // observations that are the ball (not replaced)
};

// Replaces `out`'s contents; allocates only if `out` has never held a frame of this rig.
void simulateDetections(const CameraRig& rig, const Eigen::Vector3d& p_W,
                        const DetectionSimOptions& options, std::mt19937_64& rng,
                        SimulatedDetections* out);

// A uniformly random point of `box` (all sides finite).
Eigen::Vector3d uniformInBox(const Eigen::AlignedBox3d& box, std::mt19937_64& rng);

}  // namespace ttlab::vision
