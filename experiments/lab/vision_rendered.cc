#include "experiments/lab/vision_rendered.h"

#include <cmath>

#include "experiments/harness/params.h"
#include "sim/camera_rig.h"
#include "experiments/lab/media.h"
#include "sim/renderer.h"
#include "sim/world.h"
#include "vision/detection_sim.h"
#include "vision/rig_yaml.h"

namespace ttlab::experiments {

RenderedLab::RenderedLab(int cameras) {
  sim::WorldConfig config;
  if (cameras > 0) {
    sim::CeilingRigOptions rig;
    rig.num_cameras = cameras;
    config.cameras_mjcf = sim::rigToMjcf(sim::makeCeilingRig(rig));
  }
  world_ = std::make_unique<sim::World>(config);
  world_->resetHome();
  world_->forward();
  const sim::RenderOptions options;
  renderer_ = media().makeRenderer(world_->model(), options);
  for (const sim::CameraModel& cam : sim::camerasFromModel(*world_->model(), *world_->data(),
                                                          options.width_px, options.height_px)) {
    rig_.cameras.push_back(vision::cameraFromProjection(cam.name, sim::projectionMatrix(cam),
                                                        cam.width_px, cam.height_px));
  }
}

RenderedLab::~RenderedLab() = default;

void RenderedLab::renderCurrent(std::vector<cv::Mat>* images) {
  thread_local std::vector<sim::CameraImage> frames;
  renderer_->render(world_->data(), frames);
  images->resize(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const sim::RgbImage& im = frames[i].image;
    cv::Mat view(im.height_px, im.width_px, CV_8UC3, const_cast<std::uint8_t*>(im.rgb.data()));
    view.copyTo((*images)[i]);
  }
}

void RenderedLab::renderBallAt(const Eigen::Vector3d& p_W, std::vector<cv::Mat>* images) {
  world_->resetHome();
  BallState ball;
  ball.p_W = p_W;
  world_->setBall(ball);
  world_->forward();
  renderCurrent(images);
}

vision::BallLabel RenderedLab::label(int camera, const Eigen::Vector3d& p_W) const {
  const vision::Camera& cam = rig_.cameras[camera];
  vision::BallLabel label;
  const auto uv = cam.project(p_W);
  if (!uv || !cam.isInImage(*uv)) return label;
  label.u_px = uv->x();
  label.v_px = uv->y();
  label.radius_px = cam.intrinsics().fy_px * world_->ballParams().radius_m / cam.depth(p_W);
  return label;
}

std::vector<vision::LabelledImage> renderLabelledImages(RenderedLab& lab, int frames,
                                                        const Eigen::AlignedBox3d& region_W,
                                                        std::mt19937_64& rng) {
  std::vector<vision::LabelledImage> out;
  std::vector<cv::Mat> images;
  for (int f = 0; f < frames; ++f) {
    const Eigen::Vector3d p = vision::uniformInBox(region_W, rng);
    lab.renderBallAt(p, &images);
    for (int i = 0; i < static_cast<int>(images.size()); ++i) {
      vision::LabelledImage im;
      im.rgb = images[i].clone();
      const vision::BallLabel l = lab.label(i, p);
      if (l.radius_px > 0) im.balls.push_back(l);
      out.push_back(std::move(im));
    }
  }
  return out;
}

vision::BallClassifier trainOnRenderedFrames(int frames, std::mt19937_64& rng) {
  RenderedLab lab;
  return vision::trainBallClassifier(
      renderLabelledImages(lab, frames, kDetectorTrainingRegion_W, rng), vision::TrainingOptions{},
      rng, nullptr);
}

vision::DetectorOptions readDetectorOptions(const Params& detector) {
  vision::DetectorOptions options;
  options.high_probability = detector.number("high_probability", 0.5, 1e-6, 1 - 1e-6);
  options.low_probability = detector.number("low_probability", 0.2, 1e-6, 1 - 1e-6);
  return options;
}

}  // namespace ttlab::experiments
