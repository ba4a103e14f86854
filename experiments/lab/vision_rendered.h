// The ball tracker fed by the MuJoCo world's rendered ceiling cameras (thesis chapter 3 on our
// simulated lab): rendering a ball at a position, labelled images for training the detector, and
// the detections (ours: 5x5 unit + Algorithm 6; baseline: colour blob) of a rendered frame.
//
// Labels are free from the simulator: the projected ball centre and its radius f * r / depth
// (pixels) in every camera that sees the ball. Images are RGB, row 0 on top (sim/renderer.h), so
// pixels follow vision/camera.h. One RenderedLab per thread (it owns an OSMesa context).
#pragma once

#include <memory>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "vision/ball_classifier.h"
#include "vision/ball_detector.h"
#include "vision/camera.h"

namespace ttlab::sim {
class World;
}  // namespace ttlab::sim

namespace ttlab::experiments {

class Params;
class FrameRenderer;

class RenderedLab {
 public:
  // `cameras` = 0: the scene's own cameras (models/cameras.xml); otherwise the world's generated
  // ceiling rig of that many cameras.
  explicit RenderedLab(int cameras = 0);
  ~RenderedLab();

  sim::World& world() { return *world_; }
  FrameRenderer& renderer() { return *renderer_; }
  const vision::CameraRig& rig() const { return rig_; }

  // Arms at home, the ball at rest at p_W; renders every camera into `images` (reused).
  void renderBallAt(const Eigen::Vector3d& p_W, std::vector<cv::Mat>* images);
  // Renders the world's current state (call world().forward() after changing it).
  void renderCurrent(std::vector<cv::Mat>* images);
  // The ball's label in camera i for a ball at p_W, or radius 0 if that camera does not see it.
  vision::BallLabel label(int camera, const Eigen::Vector3d& p_W) const;

 private:
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<FrameRenderer> renderer_;
  vision::CameraRig rig_;
};

// `frames` random ball positions uniform in `region_W`, each rendered by every camera: one
// labelled image per camera and frame (cameras that do not see the ball give ball-free images).
std::vector<vision::LabelledImage> renderLabelledImages(RenderedLab& lab, int frames,
                                                        const Eigen::AlignedBox3d& region_W,
                                                        std::mt19937_64& rng);

// Where the tracker must find the ball: over the table and both robots' reach (m, world frame).
inline const Eigen::AlignedBox3d kDetectorTrainingRegion_W(Eigen::Vector3d(-0.8, -1.8, 0.8),
                                                           Eigen::Vector3d(0.8, 1.8, 1.6));

// The 5x5 unit trained (default options) on `frames` rendered frames of the scene's own cameras,
// a ball uniform in kDetectorTrainingRegion_W per frame: the detector of fig_3_4,
// table_3_1_rendered, vision_agreement and `ttlab train detector --source rendered`.
vision::BallClassifier trainOnRenderedFrames(int frames, std::mt19937_64& rng);

// A config's `detector:` section (Algorithm 6's thresholds): {high_probability, low_probability},
// each in (0, 1), defaults 0.5 and 0.2.
vision::DetectorOptions readDetectorOptions(const Params& detector);

}  // namespace ttlab::experiments
