#include "experiments/lab/coffee_vision.h"

#include "sim/camera_rig.h"
#include "vision/consensus.h"
#include "vision/detection_sim.h"
#include "vision/rig_yaml.h"

namespace ttlab::experiments {

std::optional<Eigen::Vector3d> observeMachineBall(const CoffeeVisionConfig& c,
                                                  const sim::CoffeeWorld& world,
                                                  std::mt19937_64& rng) {
  const Eigen::Vector3d truth = world.machineBallPosition();
  std::normal_distribution<double> n01(0.0, 1.0);
  const Eigen::Vector3d report_noise(n01(rng), n01(rng), n01(rng));
  if (c.mode == CoffeeVision::kTruth) return truth + c.report_noise_m * report_noise;
  vision::CameraRig rig;
  for (const sim::CameraModel& cam :
       sim::camerasFromModel(*world.model(), *world.data(), 640, 480)) {
    rig.cameras.push_back(vision::cameraFromProjection(cam.name, sim::projectionMatrix(cam),
                                                       cam.width_px, cam.height_px));
  }
  const vision::ConsensusModel model(rig);
  vision::ConsensusWorkspace workspace;
  vision::ConsensusResult result;
  vision::SimulatedDetections detections;
  const vision::DetectionSimOptions options{c.pixel_noise_px, 0.0};
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int found = 0;
  for (int f = 0; f < c.frames; ++f) {
    vision::simulateDetections(rig, truth, options, rng, &detections);
    vision::consensusTriangulate(model, detections.observations, vision::ConsensusOptions{},
                                 &workspace, &result);
    if (!result.found) continue;
    sum += result.p_W;
    ++found;
  }
  if (found == 0) return std::nullopt;
  return Eigen::Vector3d(sum / found + c.report_noise_m * report_noise);
}

}  // namespace ttlab::experiments
