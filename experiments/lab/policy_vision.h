// The ball observer of the table-tennis runner: what the policy sees of the ball, frame by frame,
// from the world's ceiling cameras (thesis sections 1.1, 3.2 and 4.4.4). Three modes:
//
//   truth_noise  the true ball centre at each camera frame + isotropic Gaussian noise noise_m,
//                missing with probability miss_prob, replaced by a uniformly random point over
//                the table (x +-0.8, y +-2, z 0.76-1.56 m) with probability outlier_prob (no cameras; the runner's original
//                stand-in, kept for comparison and for recording demonstrations).
//   geometric    at each 180 Hz frame the true ball centre is projected into every camera of the
//                world's rig (sim/camera_rig.h); each camera that sees it reports the pixel +
//                N(0, pixel_noise_px^2) noise, replaced by a uniformly random pixel with
//                probability detection_outlier_prob (a camera that does not see it reports such a
//                pixel with the same probability: vision/detection_sim.h), and each report is then
//                dropped with probability detection_miss_prob. Consensus (vision/consensus.h)
//                gives one 3D point or none.
//   rendered     every camera is rendered (sim/renderer.h) at the frame, as tracked regions while
//                the tracker holds the ball (below) and whole otherwise; the trained
//                5x5 unit + Algorithm 6 (vision/ball_detector.h) report at most one ball pixel per
//                image; the same consensus.
// Tracked regions (rendered mode, `region.enabled`): while the tracker holds a flight, each camera
// renders and searches only the rectangle where a position its gate would accept can appear: the
// bounding box of the gate ellipse (z - m)^T S^-1 (z - m) <= gate_chi2, S = forecast covariance +
// noise_std_m^2 I, projected through the camera's Jacobian at the forecast mean m, widened by the
// ball's image radius and margin_px (the detector's 5x5 window and the up-to-one-step lag of the
// rendered state), at least min_px wide and high. A camera whose rectangle misses its image
// renders nothing. Full frames at acquisition (bootstrap) and after a loss.
// In geometric and rendered mode the consensus points then pass core/ball/ball_tracker.h (gating by a
// physics forecaster; `track: false` switches it off). The tracker holds frames while it
// bootstraps a flight and releases them, in time order, when the track starts (positions it
// accepted, NaN for the rest), so a released frame is never older than one released before it.
// Every frame is released to the policy at (processing time + latency_s): the policy's
// observation for a frame is the tracker's position or NaN (dropped, rejected or not seen).
//
// Rendered frames show the state at the end of the physics step that contains the frame time
// (sim/camera_clock.h): up to one 1 ms step later than the frame's timestamp, i.e. up to ~1 cm
// along the flight at 10 m/s. That offset is part of what the policy sees.
//
// Units SI, world frame W, pixels as in vision/camera.h. Optionally an observer writes an MP4 of
// every camera, tiled at half resolution, with its detections circled (OpenCV VideoWriter, mp4v).
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/forecast/ball_forecaster.h"
#include "core/ball/ball_tracker.h"
#include "core/forecast/physics_forecaster.h"
#include "policies/ball_observer.h"
#include "sim/camera_clock.h"
#include "sim/renderer.h"
#include "vision/ball_classifier.h"
#include "vision/ball_detector.h"
#include "vision/camera.h"
#include "vision/consensus.h"

namespace ttlab::sim {
class World;
}

namespace ttlab::experiments {

class Params;

enum class VisionMode { kTruthNoise, kGeometric, kRendered };

struct PolicyVisionConfig {
  VisionMode mode = VisionMode::kTruthNoise;
  // Capture-to-observation latency. The thesis states none for its lab, so this is ours: a VGA
  // frame's transfer from a GigE camera (640 x 480 x 8-bit Bayer = 307 kB at 1 Gbit/s: 2.5 ms;
  // each camera on its own link, so the four transfer in parallel) plus the pipeline's CPU cost on
  // one core: 4 x BM_DetectBallVGA/threads:1 (1.26 ms CPU median) + BM_Consensus/4 (2.2 us) + the
  // tracker's gate (microseconds), `nice build/bin/vision_bench --benchmark_repetitions=5
  // --benchmark_filter='DetectBallVGA|Consensus/4$'`. 2.5 + 5.04 + 0.002 = 7.6 ms, rounded up.
  double latency_s = 0.008;
  // truth_noise
  double noise_m = 0.005;
  double miss_prob = 0.05;
  double outlier_prob = 0.0;
  // geometric (thesis 3.3.1: 1.3 px)
  double pixel_noise_px = 1.3;
  double detection_miss_prob = 0.0;
  double detection_outlier_prob = 0.0;
  // geometric and rendered
  vision::ConsensusOptions consensus;
  bool track = true;
  BallTrackerConfig tracker;
  // rendered: a detector file (vision/ball_classifier.h), or trained in prepare() from
  // `train_frames` rendered frames of balls in the play volume (as configs/fig_3_4.yaml does)
  std::string classifier_path;
  int train_frames = 40;
  vision::DetectorOptions detector;
  // rendered: tracked regions (see the top of this file)
  bool regions = true;
  double region_margin_px = 6.0;
  int region_min_px = 24;
  // an MP4 of trial `video_trial` (-1: none) into the run's output directory
  std::string video_file = "episode.mp4";
  std::int64_t video_trial = -1;
  double video_fps = 30.0;
};

// Reads the runner's `vision:` section. Every key is read in every mode (a key of another mode is
// ignored, not an error), so that `--set params.vision.mode=...` works on any config.
PolicyVisionConfig readPolicyVision(const Params& vision);
const char* visionModeName(VisionMode mode);

// The rectangle of `camera`'s image (pixels, row 0 on top) where the gate ellipse of a forecast
// N(mean_W, cov_W) (cov_W already including the measurement noise) can appear, widened by the
// image radius of a ball of `ball_radius_m` and `margin_px`, at least `min_px` wide and high;
// empty if the mean is not in front of the camera. Not clipped to the image.
sim::PixelRect gateRegion(const vision::Camera& camera, const Eigen::Vector3d& mean_W,
                          const Eigen::Matrix3d& cov_W, double gate_chi2, double ball_radius_m,
                          double margin_px, int min_px);

class FrameRenderer;

// What all observers of one cell share: the configuration, in rendered mode the detector, and the
// renderers of finished episodes, lent to the next observers (thread-safe): making one costs
// more than a tracked trial's rendering.
class PolicyVision {
 public:
  explicit PolicyVision(PolicyVisionConfig config);
  ~PolicyVision();
  // Rendered mode: loads or trains the detector (renders `train_frames` frames). Otherwise nothing.
  void prepare(std::mt19937_64& rng);
  const PolicyVisionConfig& config() const { return config_; }
  const vision::BallClassifier& classifier() const { return classifier_; }
  bool prepared() const { return prepared_; }

  // A renderer of `model`'s cameras with default sim::RenderOptions: an idle one rebound to
  // `model` (FrameRenderer::rebind) if one fits, a new one otherwise. Give it back when done.
  std::unique_ptr<FrameRenderer> borrowRenderer(const mjModel* model) const;
  void returnRenderer(std::unique_ptr<FrameRenderer> renderer) const;

 private:
  struct IdleRenderers;
  PolicyVisionConfig config_;
  vision::BallClassifier classifier_;
  bool prepared_ = false;
  std::unique_ptr<IdleRenderers> idle_renderers_;
};

// One episode's observer; feed it every camera frame (Episode::setFrameCallback) and the clock.
class VisionObserver final : public policies::BallObserver {
 public:
  // `vision` must outlive the observer and, in rendered mode, be prepared. `video_path` empty: no
  // video.
  VisionObserver(const PolicyVision& vision, std::uint64_t seed, std::string video_path = "");
  ~VisionObserver() override;
  VisionObserver(const VisionObserver&) = delete;
  VisionObserver& operator=(const VisionObserver&) = delete;

  // `world` is the episode's world at the end of the step showing `frame`; rendered mode draws its
  // state (mjv_updateScene reads, and for fixed cameras does not change, its mjData).
  void onFrame(const sim::CameraFrame& frame, const sim::World& world);
  void setNow(double now_s) { now_s_ = now_s; }
  int poll(std::vector<BallObservation>* out) override;
  // Every released observation so far, in release (= time) order.
  const std::vector<BallObservation>& all() const { return all_; }

  int frames() const { return frames_; }
  // Released frames with a position, and the mean distance of those positions to the truth [m].
  int positions() const { return positions_; }
  double meanErrorM() const { return positions_ > 0 ? error_sum_m_ / positions_ : 0.0; }
  // Released positions more than 10 cm from the truth (what the tracker must keep out).
  int grossErrors() const { return gross_; }
  // Rendered mode: frames rendered as tracked regions / as full frames, and the pixels rendered
  // (all cameras).
  int regionFrames() const { return region_frames_; }
  int fullFrames() const { return full_frames_; }
  double renderedPixels() const { return rendered_pixels_; }
  // Track losses (the tracker gave a flight up) and, over the losses followed by a new track in
  // this episode, the frames from the loss to the restart (re-acquisition).
  int trackLosses() const { return losses_; }
  int reacquisitions() const { return reacquisitions_; }
  int reacquireFrames() const { return reacquire_frames_; }

 private:
  struct Pending {
    BallObservation observation;
    Eigen::Vector3d truth_W;
  };
  struct Cameras;  // rig, consensus, renderer, detector, video: built at the first frame
  void release(const BallObservation& observation, const Eigen::Vector3d& truth_W,
               double available_s);
  BallObservation truthNoise(double t_s, const Eigen::Vector3d& truth_W);
  BallObservation consensusFrame(const sim::CameraFrame& frame, const sim::World& world,
                                 const Eigen::Vector3d& truth_W);
  void track(const BallObservation& candidate, const Eigen::Vector3d& truth_W, double now_s);
  void renderFrame(const sim::World& world, double t_s);
  bool setGateRegions(double t_s);

  const PolicyVision& vision_;
  std::mt19937_64 rng_;
  std::string video_path_;
  std::unique_ptr<Cameras> cameras_;
  std::unique_ptr<BallTracker> tracker_;
  std::vector<Pending> pending_;
  sim::LatencyQueue<BallObservation> queue_;
  std::vector<BallObservation> all_;
  double now_s_ = 0.0;
  int frames_ = 0;
  int positions_ = 0;
  int gross_ = 0;
  double error_sum_m_ = 0.0;
  std::shared_ptr<const PhysicsForecaster> forecaster_;
  int region_frames_ = 0;
  int full_frames_ = 0;
  double rendered_pixels_ = 0.0;
  bool was_tracking_ = false;
  int losses_ = 0;
  int frames_since_loss_ = -1;  // -1: no loss waiting for a restart
  int reacquisitions_ = 0;
  int reacquire_frames_ = 0;
};

}  // namespace ttlab::experiments
