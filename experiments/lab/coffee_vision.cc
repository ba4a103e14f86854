#include "experiments/lab/coffee_vision.h"

#include <memory>
#include <vector>

#include "core/check.h"
#include "experiments/lab/media.h"
#include "sim/camera_rig.h"
#include "vision/consensus.h"
#include "vision/detection_sim.h"
#include "vision/rig_yaml.h"

namespace ttlab::experiments {
namespace {

double machineBallRadius(const sim::CoffeeWorld& world) {
  const int geom = mj_name2id(world.model(), mjOBJ_GEOM, "machine_ball");
  TTLAB_CHECK(geom >= 0, "coffee vision", "the coffee scene has no geom machine_ball");
  return world.model()->geom_size[3 * geom];
}

// The frames as RGB matrices over the renderer's buffers (valid until its next call).
void viewsOf(const std::vector<sim::CameraImage>& frames, std::vector<cv::Mat>* images) {
  images->resize(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const sim::RgbImage& im = frames[i].image;
    (*images)[i] = cv::Mat(im.height_px, im.width_px, CV_8UC3,
                           const_cast<std::uint8_t*>(im.rgb.data()));
  }
}

// This thread's renderer, drawing `world`'s scene.
FrameRenderer& threadRenderer(const sim::CoffeeWorld& world) {
  thread_local std::unique_ptr<FrameRenderer> renderer;
  if (!renderer || !renderer->rebind(world.model())) {
    renderer.reset();
    renderer = media().makeRenderer(world.model(), sim::RenderOptions{});
  }
  return *renderer;
}

std::optional<Eigen::Vector3d> geometricReport(const CoffeeVisionConfig& c,
                                               const vision::CameraRig& rig,
                                               const Eigen::Vector3d& p_WBall,
                                               std::mt19937_64& rng) {
  const vision::ConsensusModel model(rig);
  vision::ConsensusWorkspace workspace;
  vision::ConsensusResult result;
  vision::SimulatedDetections detections;
  const vision::DetectionSimOptions options{c.pixel_noise_px, 0.0};
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int found = 0;
  for (int f = 0; f < c.frames; ++f) {
    vision::simulateDetections(rig, p_WBall, options, rng, &detections);
    vision::consensusTriangulate(model, detections.observations, vision::ConsensusOptions{},
                                 &workspace, &result);
    if (!result.found) continue;
    sum += result.p_W;
    ++found;
  }
  if (found == 0) return std::nullopt;
  return Eigen::Vector3d(sum / found);
}

std::optional<Eigen::Vector3d> renderedReport(const CoffeeVisionConfig& c,
                                              const vision::CameraRig& rig,
                                              sim::CoffeeWorld& world,
                                              const vision::BallClassifier& classifier) {
  FrameRenderer& renderer = threadRenderer(world);
  thread_local std::vector<sim::CameraImage> frames;
  thread_local std::vector<cv::Mat> images;
  renderer.render(world.data(), frames);
  viewsOf(frames, &images);
  vision::BallDetector detector(classifier, c.detector);
  std::vector<vision::Observation> observations;
  for (std::size_t i = 0; i < images.size(); ++i) {
    if (const auto region = detector.detect(images[i])) {
      observations.push_back({renderer.cameraIds()[i], region->u_px, region->v_px});
    }
  }
  const vision::ConsensusModel model(rig);
  vision::ConsensusWorkspace workspace;
  vision::ConsensusResult result;
  vision::consensusTriangulate(model, observations, vision::ConsensusOptions{}, &workspace,
                               &result);
  if (!result.found) return std::nullopt;
  return result.p_W;
}

}  // namespace

vision::CameraRig coffeeCameraRig(const sim::CoffeeWorld& world) {
  const sim::RenderOptions render;
  vision::CameraRig rig;
  for (const sim::CameraModel& cam : sim::camerasFromModel(*world.model(), *world.data(),
                                                          render.width_px, render.height_px)) {
    rig.cameras.push_back(vision::cameraFromProjection(cam.name, sim::projectionMatrix(cam),
                                                       cam.width_px, cam.height_px));
  }
  return rig;
}

std::optional<Eigen::Vector3d> observeMachineBall(const CoffeeVisionConfig& c,
                                                  sim::CoffeeWorld& world, std::mt19937_64& rng,
                                                  const vision::BallClassifier* classifier) {
  const Eigen::Vector3d truth = world.machineBallPosition();
  std::normal_distribution<double> n01(0.0, 1.0);
  const Eigen::Vector3d report_noise(n01(rng), n01(rng), n01(rng));
  std::optional<Eigen::Vector3d> report = truth;
  if (c.mode == CoffeeVision::kGeometric) {
    report = geometricReport(c, coffeeCameraRig(world), truth, rng);
  } else if (c.mode == CoffeeVision::kRendered) {
    TTLAB_CHECK(classifier != nullptr, "observeMachineBall", "rendered vision needs a classifier");
    report = renderedReport(c, coffeeCameraRig(world), world, *classifier);
  }
  if (!report) return std::nullopt;
  return Eigen::Vector3d(*report + c.report_noise_m * report_noise);
}

vision::BallClassifier trainCoffeeDetector(const CoffeeDetectorTraining& scene,
                                           std::mt19937_64& rng) {
  TTLAB_CHECK(scene.frames >= 1, "trainCoffeeDetector", "frames is ", scene.frames,
              ", expected >= 1");
  sim::CoffeeWorld world;
  world.reset(scene.q_arm_rad, scene.p_WAreaCentre, scene.p_WGrinder, rng);
  const vision::CameraRig rig = coffeeCameraRig(world);
  const double radius_m = machineBallRadius(world);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<sim::CameraImage> rendered;
  std::vector<cv::Mat> views;
  std::vector<vision::LabelledImage> images;
  for (int f = 0; f < scene.frames; ++f) {
    const Eigen::Vector3d p_WMachine =
        scene.p_WAreaCentre + Eigen::Vector3d((scene.width_m + 2 * scene.margin_m) * u(rng),
                                              (scene.height_m + 2 * scene.margin_m) * u(rng), 0.0);
    world.reset(scene.q_arm_rad, p_WMachine, scene.p_WGrinder, rng);
    FrameRenderer& renderer = threadRenderer(world);
    renderer.render(world.data(), rendered);
    viewsOf(rendered, &views);
    const Eigen::Vector3d p_WBall = world.machineBallPosition();
    for (std::size_t i = 0; i < views.size(); ++i) {
      const vision::Camera& cam = rig.cameras[renderer.cameraIds()[i]];
      vision::LabelledImage image;
      views[i].copyTo(image.rgb);
      const auto uv = cam.project(p_WBall);
      if (uv && cam.isInImage(*uv)) {
        image.balls.push_back(
            {uv->x(), uv->y(), cam.intrinsics().fy_px * radius_m / cam.depth(p_WBall)});
      }
      images.push_back(std::move(image));
    }
  }
  return vision::trainBallClassifier(images, vision::TrainingOptions{}, rng, nullptr);
}

}  // namespace ttlab::experiments
