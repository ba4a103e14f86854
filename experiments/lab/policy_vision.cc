#include "experiments/lab/policy_vision.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <optional>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "core/check.h"
#include "core/forecast/physics_forecaster.h"
#include "experiments/harness/params.h"
#include "experiments/lab/vision_rendered.h"
#include "sim/camera_rig.h"
#include "experiments/lab/media.h"
#include "sim/renderer.h"
#include "sim/world.h"
#include "vision/detection_sim.h"
#include "vision/rig_yaml.h"

namespace ttlab::experiments {

namespace {

// Where the policy may see a ball: the table (2.74 m x 1.525 m at z = 0.76 m), the gun and the
// robots' strike zones above it, with margins. kRobust consensus rejects points outside it.
const Eigen::AlignedBox3d kPlayVolume_W(Eigen::Vector3d(-1.5, -3.0, 0.5),
                                        Eigen::Vector3d(1.5, 3.0, 3.0));
constexpr double kGrossErrorM = 0.10;

Eigen::AlignedBox3d readBox(const Params& p, const char* key, const Eigen::AlignedBox3d& fallback) {
  if (!p.has(key)) return fallback;
  const Params box = p.section(key);
  const std::vector<double> lo = box.numbers("min"), hi = box.numbers("max");
  if (lo.size() != 3 || hi.size() != 3 || lo[0] >= hi[0] || lo[1] >= hi[1] || lo[2] >= hi[2]) {
    p.fail(key, "expected {min: [x, y, z], max: [x, y, z]} with min < max");
  }
  return Eigen::AlignedBox3d(Eigen::Vector3d(lo[0], lo[1], lo[2]),
                             Eigen::Vector3d(hi[0], hi[1], hi[2]));
}

}  // namespace

const char* visionModeName(VisionMode mode) {
  switch (mode) {
    case VisionMode::kTruthNoise: return "truth_noise";
    case VisionMode::kGeometric: return "geometric";
    case VisionMode::kRendered: return "rendered";
  }
  return "?";
}

PolicyVisionConfig readPolicyVision(const Params& p) {
  PolicyVisionConfig c;
  const std::string mode = p.choice("mode", {"truth_noise", "geometric", "rendered"}, "truth_noise");
  c.mode = mode == "geometric"  ? VisionMode::kGeometric
           : mode == "rendered" ? VisionMode::kRendered
                                : VisionMode::kTruthNoise;
  c.latency_s = p.number("latency_s", c.latency_s, 0.0, 0.5);
  c.noise_m = p.number("noise_m", 0.005, 0.0);
  c.miss_prob = p.number("miss_prob", 0.05, 0.0, 1.0);
  c.outlier_prob = p.number("outlier_prob", 0.0, 0.0, 1.0);
  c.pixel_noise_px = p.number("pixel_noise_px", 1.3, 0.0);
  c.detection_miss_prob = p.number("detection_miss_prob", 0.0, 0.0, 1.0);
  c.detection_outlier_prob = p.number("detection_outlier_prob", 0.0, 0.0, 1.0);
  c.consensus.method =
      vision::parseConsensusMethod(p.choice("consensus", {"alg7", "robust"}, "robust"));
  c.consensus.epsilon_px = p.number("epsilon_px", 4.0, 1e-6);
  c.consensus.workspace_W = readBox(p, "gate_m", kPlayVolume_W);
  c.track = p.boolean("track", true);
  const Params t = p.section("tracker");
  c.tracker.noise_std_m = t.number("noise_std_m", 0.01, 1e-6);
  c.tracker.gate_chi2 = t.number("gate_chi2", 16.27, 1e-6);
  c.tracker.bootstrap_frames = static_cast<int>(t.integer("bootstrap_frames", 10, 4, 1000));
  c.tracker.bootstrap_max_dropped = static_cast<int>(t.integer("bootstrap_max_dropped", 2, 0, 100));
  c.tracker.bootstrap_max_rms_m = t.number("bootstrap_max_rms_m", 0.02, 1e-6);
  c.tracker.lost_after = static_cast<int>(t.integer("lost_after", 20, 1, 100000));
  if (c.tracker.bootstrap_frames < 4 + c.tracker.bootstrap_max_dropped) {
    t.fail("bootstrap_frames", "expected >= 4 + bootstrap_max_dropped");
  }
  c.classifier_path = p.has("classifier") ? p.path("classifier") : "";
  c.train_frames = static_cast<int>(p.integer("train_frames", 40, 1, 100000));
  c.detector = readDetectorOptions(p.section("detector"));
  const Params region = p.section("region");
  c.regions = region.boolean("enabled", true);
  c.region_margin_px = region.number("margin_px", 6.0, 0.0, 1000.0);
  c.region_min_px = static_cast<int>(region.integer("min_px", 24, 1, 100000));
  const Params video = p.section("video");
  c.video_file = video.string("file", "episode.mp4");
  c.video_trial = video.integer("trial", -1, -1);
  c.video_fps = video.number("fps", 30.0, 1.0, 1000.0);
  return c;
}

sim::PixelRect gateRegion(const vision::Camera& camera, const Eigen::Vector3d& mean_W,
                          const Eigen::Matrix3d& cov_W, double gate_chi2, double ball_radius_m,
                          double margin_px, int min_px) {
  const std::optional<Eigen::Vector2d> uv = camera.project(mean_W);
  if (!uv || !uv->allFinite()) return {};
  const vision::Matrix34d& P = camera.P();
  const Eigen::Vector3d h = P.leftCols<3>() * mean_W + P.col(3);
  // The Jacobian of (u, v) = (h_x / h_z, h_y / h_z) at the mean.
  Eigen::Matrix<double, 2, 3> J;
  J.row(0) = (P.block<1, 3>(0, 0) - uv->x() * P.block<1, 3>(2, 0)) / h.z();
  J.row(1) = (P.block<1, 3>(1, 0) - uv->y() * P.block<1, 3>(2, 0)) / h.z();
  const Eigen::Matrix2d cov_px = J * cov_W * J.transpose();
  const double radius_px = camera.intrinsics().fy_px * ball_radius_m / camera.depth(mean_W);
  // An axis-aligned box holds the ellipse x^T C^-1 x <= chi2 iff its half-sides are
  // sqrt(chi2 C_ii). Capped so that a diverged forecast gives the whole image, not an overflow.
  constexpr double kMaxHalfPx = 1e5;
  auto half = [&](int axis) {
    const double h_px = std::sqrt(gate_chi2 * std::max(0.0, cov_px(axis, axis))) + radius_px + margin_px;
    return std::isfinite(h_px) ? std::clamp(h_px, 0.5 * min_px, kMaxHalfPx) : kMaxHalfPx;
  };
  const double half_u = half(0), half_v = half(1);
  const int left = static_cast<int>(std::floor(uv->x() - half_u));
  const int top = static_cast<int>(std::floor(uv->y() - half_v));
  return sim::PixelRect{left, top, static_cast<int>(std::ceil(uv->x() + half_u)) - left + 1,
                        static_cast<int>(std::ceil(uv->y() + half_v)) - top + 1};
}

struct PolicyVision::IdleRenderers {
  std::mutex mutex;
  std::vector<std::unique_ptr<FrameRenderer>> renderers;
};

PolicyVision::PolicyVision(PolicyVisionConfig config)
    : config_(std::move(config)), idle_renderers_(std::make_unique<IdleRenderers>()) {}

PolicyVision::~PolicyVision() = default;

std::unique_ptr<FrameRenderer> PolicyVision::borrowRenderer(const mjModel* model) const {
  {
    const std::lock_guard<std::mutex> lock(idle_renderers_->mutex);
    auto& idle = idle_renderers_->renderers;
    for (auto it = idle.begin(); it != idle.end(); ++it) {
      if (!(*it)->rebind(model)) continue;
      std::unique_ptr<FrameRenderer> renderer = std::move(*it);
      idle.erase(it);
      return renderer;
    }
  }
  return media().makeRenderer(model, sim::RenderOptions{});
}

void PolicyVision::returnRenderer(std::unique_ptr<FrameRenderer> renderer) const {
  if (!renderer) return;
  const std::lock_guard<std::mutex> lock(idle_renderers_->mutex);
  idle_renderers_->renderers.push_back(std::move(renderer));
}

void PolicyVision::prepare(std::mt19937_64& rng) {
  if (config_.mode == VisionMode::kRendered) {
    if (!config_.classifier_path.empty()) {
      classifier_ = vision::BallClassifier::loadText(config_.classifier_path);
    } else {
      RenderedLab lab;  // the scene's own cameras, as every episode's world has them
      const Eigen::AlignedBox3d region(Eigen::Vector3d(-0.8, -1.8, 0.8),
                                       Eigen::Vector3d(0.8, 1.8, 1.6));
      classifier_ = vision::trainBallClassifier(
          renderLabelledImages(lab, config_.train_frames, region, rng), vision::TrainingOptions{},
          rng, nullptr);
    }
  }
  prepared_ = true;
}

struct VisionObserver::Cameras {
  vision::CameraRig rig;
  std::unique_ptr<vision::ConsensusModel> model;
  vision::ConsensusWorkspace workspace;
  vision::ConsensusResult result;
  vision::SimulatedDetections simulated;
  std::vector<vision::Observation> observations;
  std::unique_ptr<FrameRenderer> renderer;
  std::vector<sim::CameraImage> frames;
  std::vector<sim::PixelRect> regions;
  double ball_radius_m = 0.02;
  std::unique_ptr<vision::BallDetector> detector;
  cv::Mat rgb;
  std::unique_ptr<VideoFile> video;
  cv::Mat mosaic, tile;
  int columns = 1;
};

VisionObserver::VisionObserver(const PolicyVision& vision, std::uint64_t seed,
                               std::string video_path)
    : vision_(vision), rng_(seed), video_path_(std::move(video_path)) {
  const PolicyVisionConfig& c = vision_.config();
  TTLAB_CHECK(c.mode != VisionMode::kRendered || vision_.prepared(), "VisionObserver",
              "rendered vision needs PolicyVision::prepare() (the detector) first");
  if (c.mode != VisionMode::kTruthNoise && c.track) {
    forecaster_ = std::make_shared<const PhysicsForecaster>();
    tracker_ = std::make_unique<BallTracker>(forecaster_, c.tracker);
  }
}

VisionObserver::~VisionObserver() {
  if (!cameras_) return;
  cameras_->video.reset();  // finishes the file
  vision_.returnRenderer(std::move(cameras_->renderer));
}

int VisionObserver::poll(std::vector<BallObservation>* out) {
  int n = 0;
  BallObservation o;
  while (queue_.pop(now_s_, o)) {
    out->push_back(o);
    ++n;
  }
  return n;
}

void VisionObserver::release(const BallObservation& o, const Eigen::Vector3d& truth_W,
                             double available_s) {
  queue_.push(available_s, o);
  all_.push_back(o);
  if (o.valid()) {
    const double e = (o.p_WBall_m - truth_W).norm();
    ++positions_;
    error_sum_m_ += e;
    gross_ += e > kGrossErrorM;
  }
}

// The runner's original stand-in; the draws are in its order so its results are unchanged.
BallObservation VisionObserver::truthNoise(double t_s, const Eigen::Vector3d& truth_W) {
  const PolicyVisionConfig& c = vision_.config();
  BallObservation o;
  o.t_s = t_s;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double miss = unit(rng_), outlier = unit(rng_);
  if (miss >= c.miss_prob) {
    if (outlier < c.outlier_prob) {
      o.p_WBall_m = Eigen::Vector3d(-0.8 + 1.6 * unit(rng_), -2.0 + 4.0 * unit(rng_),
                                    0.76 + 0.8 * unit(rng_));
    } else {
      std::normal_distribution<double> n(0.0, c.noise_m);
      o.p_WBall_m = truth_W + Eigen::Vector3d(n(rng_), n(rng_), n(rng_));
    }
  }
  return o;
}

BallObservation VisionObserver::consensusFrame(const sim::CameraFrame& frame, const sim::World& world,
                                               const Eigen::Vector3d& truth_W) {
  const PolicyVisionConfig& c = vision_.config();
  Cameras& cams = *cameras_;
  cams.observations.clear();
  if (c.mode == VisionMode::kGeometric) {
    const vision::DetectionSimOptions options{c.pixel_noise_px, c.detection_outlier_prob};
    vision::simulateDetections(cams.rig, truth_W, options, rng_, &cams.simulated);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (const vision::Observation& o : cams.simulated.observations) {
      if (unit(rng_) >= c.detection_miss_prob) cams.observations.push_back(o);
    }
  }
  if (cams.renderer) {
    renderFrame(world, frame.t_s);
    for (int i = 0; i < static_cast<int>(cams.frames.size()); ++i) {
      const sim::RgbImage& im = cams.frames[i].image;
      if (c.mode != VisionMode::kRendered || im.rgb.empty()) continue;
      const cv::Mat view(im.height_px, im.width_px, CV_8UC3, const_cast<std::uint8_t*>(im.rgb.data()));
      if (const auto r = cams.detector->detect(view)) {
        const sim::PixelRect& at = cams.frames[i].region;
        cams.observations.push_back({i, r->u_px + at.left_px, r->v_px + at.top_px});
      }
    }
  }
  vision::consensusTriangulate(*cams.model, cams.observations, c.consensus, &cams.workspace,
                               &cams.result);
  if (cams.video) {
    // Tiles at half resolution, detections circled (green: supporters of the consensus point).
    for (int i = 0; i < static_cast<int>(cams.frames.size()); ++i) {
      const sim::RgbImage& im = cams.frames[i].image;
      const cv::Mat rgb(im.height_px, im.width_px, CV_8UC3, const_cast<std::uint8_t*>(im.rgb.data()));
      cv::cvtColor(rgb, cams.rgb, cv::COLOR_RGB2BGR);
      for (int k = 0; k < static_cast<int>(cams.observations.size()); ++k) {
        const vision::Observation& o = cams.observations[k];
        if (o.camera != i) continue;
        const bool inlier = cams.result.found &&
                            std::find(cams.result.inliers.begin(), cams.result.inliers.end(), k) !=
                                cams.result.inliers.end();
        cv::circle(cams.rgb, cv::Point(static_cast<int>(o.u_px), static_cast<int>(o.v_px)), 9,
                   inlier ? cv::Scalar(0, 220, 0) : cv::Scalar(0, 0, 255), 2);
      }
      cv::resize(cams.rgb, cams.tile, cv::Size(im.width_px / 2, im.height_px / 2));
      const int col = i % cams.columns, row = i / cams.columns;
      cams.tile.copyTo(cams.mosaic(cv::Rect(col * cams.tile.cols, row * cams.tile.rows,
                                            cams.tile.cols, cams.tile.rows)));
    }
    char label[96];
    std::snprintf(label, sizeof(label), "t = %.3f s  %s", frame.t_s, visionModeName(c.mode));
    cv::putText(cams.mosaic, label, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.55,
                cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    cams.video->write(cams.mosaic);
  }
  BallObservation o;
  o.t_s = frame.t_s;
  if (cams.result.found) o.p_WBall_m = cams.result.p_W;
  return o;
}

bool VisionObserver::setGateRegions(double t_s) {
  const PolicyVisionConfig& c = vision_.config();
  Cameras& cams = *cameras_;
  if (c.mode != VisionMode::kRendered || !c.regions || !tracker_ || !tracker_->tracking() ||
      cams.video) {
    return false;
  }
  // The tracker's own gate for this frame, which its update() then reuses.
  const BallTracker::Gate& gate = tracker_->gate(t_s);
  cams.regions.resize(cams.rig.cameras.size());
  for (std::size_t i = 0; i < cams.rig.cameras.size(); ++i) {
    cams.regions[i] = gateRegion(cams.rig.cameras[i], gate.mean_W, gate.cov_W, c.tracker.gate_chi2,
                                 cams.ball_radius_m, c.region_margin_px, c.region_min_px);
  }
  return true;
}

void VisionObserver::renderFrame(const sim::World& world, double t_s) {
  Cameras& cams = *cameras_;
  mjData* data = const_cast<mjData*>(world.data());
  if (setGateRegions(t_s)) {
    cams.renderer->renderRegions(data, cams.regions, cams.frames);
    ++region_frames_;
  } else {
    cams.renderer->render(data, cams.frames);
    ++full_frames_;
  }
  for (const sim::CameraImage& f : cams.frames) {
    rendered_pixels_ += static_cast<double>(f.image.width_px) * f.image.height_px;
  }
}

void VisionObserver::track(const BallObservation& z, const Eigen::Vector3d& truth_W,
                           double now_s) {
  const double available_s = now_s + vision_.config().latency_s;
  if (!tracker_) {
    release(z, truth_W, available_s);
    return;
  }
  const BallTracker::Decision d = tracker_->update(z, rng_);
  if (was_tracking_ && !tracker_->tracking()) {
    ++losses_;
    frames_since_loss_ = 0;
  } else if (frames_since_loss_ >= 0) {
    ++frames_since_loss_;
    if (d == BallTracker::Decision::kStarted) {
      ++reacquisitions_;
      reacquire_frames_ += frames_since_loss_;
      frames_since_loss_ = -1;
    }
  }
  was_tracking_ = tracker_->tracking();
  if (d == BallTracker::Decision::kAccepted) {
    release(z, truth_W, available_s);
    return;
  }
  BallObservation none;
  none.t_s = z.t_s;
  if (tracker_->tracking() && d != BallTracker::Decision::kStarted) {
    release(none, truth_W, available_s);  // rejected or missing while tracking
    return;
  }
  // Not tracking (bootstrapping) or just started: hold the frame with the earlier held ones.
  pending_.push_back({z, truth_W});
  if (d == BallTracker::Decision::kStarted) {
    const std::vector<BallObservation>& accepted = tracker_->trajectory();
    for (const Pending& p : pending_) {
      const bool in = std::any_of(accepted.begin(), accepted.end(), [&](const BallObservation& a) {
        return a.t_s == p.observation.t_s;
      });
      BallObservation o = p.observation;
      if (!in) o.p_WBall_m = none.p_WBall_m;
      release(o, p.truth_W, available_s);
    }
    pending_.clear();
    return;
  }
  // The tracker's bootstrap window holds its newest bootstrap_frames valid candidates; release
  // older held frames as missing.
  int valid = 0;
  std::size_t keep_from = pending_.size();
  while (keep_from > 0 && valid < vision_.config().tracker.bootstrap_frames) {
    --keep_from;
    valid += pending_[keep_from].observation.valid();
  }
  for (std::size_t i = 0; i < keep_from; ++i) {
    BallObservation o = pending_[i].observation;
    o.p_WBall_m = none.p_WBall_m;
    release(o, pending_[i].truth_W, available_s);
  }
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(keep_from));
}

void VisionObserver::onFrame(const sim::CameraFrame& frame, const sim::World& world) {
  ++frames_;
  const PolicyVisionConfig& c = vision_.config();
  const Eigen::Vector3d truth_W = world.ballAt(frame.t_s).p_W;
  if (c.mode == VisionMode::kTruthNoise && video_path_.empty()) {
    release(truthNoise(frame.t_s, truth_W), truth_W, frame.t_s + c.latency_s);
    return;
  }
  if (!cameras_) {
    // Built at the first frame: the cameras' poses in mjData are current after a step.
    cameras_ = std::make_unique<Cameras>();
    const sim::RenderOptions render_options;
    for (const sim::CameraModel& cam :
         sim::camerasFromModel(*world.model(), *world.data(), render_options.width_px,
                               render_options.height_px)) {
      cameras_->rig.cameras.push_back(vision::cameraFromProjection(
          cam.name, sim::projectionMatrix(cam), cam.width_px, cam.height_px));
    }
    cameras_->model = std::make_unique<vision::ConsensusModel>(cameras_->rig);
    cameras_->ball_radius_m = world.ballParams().radius_m;
    cameras_->workspace.reserve(2 * static_cast<int>(cameras_->rig.cameras.size()));
    if (c.mode == VisionMode::kRendered || !video_path_.empty()) {
      cameras_->renderer = vision_.borrowRenderer(world.model());
      TTLAB_CHECK(cameras_->renderer->numCameras() == static_cast<int>(cameras_->rig.cameras.size()),
                  "VisionObserver", "renderer has ", cameras_->renderer->numCameras(),
                  " cameras, the rig ", cameras_->rig.cameras.size());
    }
    if (c.mode == VisionMode::kRendered) {
      cameras_->detector = std::make_unique<vision::BallDetector>(vision_.classifier(), c.detector);
    }
    if (!video_path_.empty()) {
      const int n = static_cast<int>(cameras_->rig.cameras.size());
      cameras_->columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
      const int rows = (n + cameras_->columns - 1) / cameras_->columns;
      const cv::Size size(cameras_->columns * (render_options.width_px / 2),
                          rows * (render_options.height_px / 2));
      cameras_->mosaic = cv::Mat::zeros(size, CV_8UC3);
      try {
        cameras_->video = media().openVideo(video_path_, c.video_fps, size);
      } catch (const std::runtime_error& e) {
        throw std::runtime_error(std::string("VisionObserver: ") + e.what());
      }
    }
  }
  if (c.mode == VisionMode::kTruthNoise) {
    consensusFrame(frame, world, truth_W);  // only for the video
    release(truthNoise(frame.t_s, truth_W), truth_W, frame.t_s + c.latency_s);
    return;
  }
  track(consensusFrame(frame, world, truth_W), truth_W, frame.t_s);
}

}  // namespace ttlab::experiments
