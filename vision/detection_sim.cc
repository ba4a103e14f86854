#include "vision/detection_sim.h"

#include <cmath>

#include "core/check.h"

namespace ttlab::vision {

void simulateDetections(const CameraRig& rig, const Eigen::Vector3d& p_W,
                        const DetectionSimOptions& options, std::mt19937_64& rng,
                        SimulatedDetections* out) {
  TTLAB_CHECK(options.pixel_noise_px >= 0.0, "simulateDetections", "pixel_noise_px is ",
              options.pixel_noise_px, ", expected >= 0");
  TTLAB_CHECK(options.detection_outlier_prob >= 0.0 && options.detection_outlier_prob <= 1.0,
              "simulateDetections", "detection_outlier_prob is ", options.detection_outlier_prob,
              ", expected in [0, 1]");
  out->observations.clear();
  out->is_inlier.clear();
  out->visible = 0;
  out->inliers = 0;
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < static_cast<int>(rig.cameras.size()); ++i) {
    const Camera& cam = rig.cameras[i];
    const std::optional<Eigen::Vector2d> uv = cam.project(p_W);
    const bool sees = uv.has_value() && cam.isInImage(*uv);
    out->visible += sees;
    // Draw in a fixed order whatever the branch, so streams do not shift between methods.
    const double du = options.pixel_noise_px * noise(rng);
    const double dv = options.pixel_noise_px * noise(rng);
    const bool outlier = unit(rng) < options.detection_outlier_prob;
    const double ru = unit(rng) * cam.intrinsics().width_px - 0.5;
    const double rv = unit(rng) * cam.intrinsics().height_px - 0.5;
    if (outlier) {
      out->observations.push_back({i, ru, rv});
      out->is_inlier.push_back(false);
    } else if (sees) {
      out->observations.push_back({i, uv->x() + du, uv->y() + dv});
      out->is_inlier.push_back(true);
      ++out->inliers;
    }
  }
}

Eigen::Vector3d uniformInBox(const Eigen::AlignedBox3d& box, std::mt19937_64& rng) {
  TTLAB_CHECK(box.min().allFinite() && box.max().allFinite() && !box.isEmpty(), "uniformInBox",
              "box must be finite and non-empty");
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::Vector3d p;
  for (int k = 0; k < 3; ++k) p(k) = box.min()(k) + unit(rng) * (box.max()(k) - box.min()(k));
  return p;
}

}  // namespace ttlab::vision
