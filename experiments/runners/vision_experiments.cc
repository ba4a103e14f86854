// Experiments of thesis chapter 3 (ball tracking).
//
// `vision_consensus` (configs/table_3_1.yaml): per trial a ball position uniform in the robot's
// workspace, the detections of a c-camera rig (vision/detection_sim.h: 1.3 px noise, outliers
// uniform over the image with probability p_o), one call of the consensus method. Metrics: the
// 3D error of a reported position, whether it is gross (> gross_error_cm), whether no position
// was reported (failure), and whether fewer than two detections were the ball.
// `mode: rendered` (configs/table_3_1_rendered.yaml) does the same through rendered images: the
// ball at a position uniform in the workspace, arms at home, the world's generated rig of c
// cameras rendered off-screen (experiments/lab/vision_rendered.h), the trained 5x5 unit + Algorithm 6
// per image (vision/ball_detector.h), each camera's report replaced by a uniformly random pixel
// with probability p_o (as in the geometric mode, also for a camera that found nothing), then
// both consensus methods. Rendering is the cost, so one rendered frame serves every p_o of
// `outlier_probs` and both methods: per camera one uniform u and one random pixel are drawn, and
// the report is replaced iff u < p_o (common random numbers: the outliers at a higher p_o are a
// superset of those at a lower one). A cell is a camera count; its rows are (method, p_o) pairs
// with the geometric mode's columns, plus the detector's own hit and false-detection counts.
// The detector is trained in prepare() on `train_frames` rendered frames of the scene's cameras
// (the same data as fig_3_4 and `ttlab train detector --source rendered`), drawn from
// makeRng(train_seed) so every cell gets the same classifier; or loaded from `classifier`.
//
// `vision_racket_tracking` (configs/fig_3_4.yaml): thesis figure 3.4 in the simulated lab. A ball
// sits on robot A's racket while the arm moves (kinematically: sinusoids about the home posture);
// each trial is one frame at t = trial * frame_period_s rendered by the scene's 4 ceiling cameras.
// Ours: the trained 5x5 unit + Algorithm 6 per image, then consensus (alg7 and robust); baseline:
// colour blob per image and fixed camera pairs (vision/rtblob.h). The 3D error against MuJoCo's
// ball position is histogrammed per method; summary rows carry mean/std/median/max error, the
// gross-error and the failure rate.
//
// `vision_consensus_timing` (configs/table_3_2.yaml): the thread CPU time of one consensus call,
// the mean over `repeats` pre-generated frames with 10% outliers (table 3.2); vision_bench
// BM_Consensus measures the same.
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "experiments/harness/experiment.h"
#include "experiments/harness/renamed_keys.h"
#include "experiments/harness/stats.h"
#include "sim/camera_rig.h"
#include "vision/camera.h"
#include "vision/consensus.h"
#include "vision/detection_sim.h"
#include "vision/rig_yaml.h"
#include "vision/ball_detector.h"
#include "vision/rtblob.h"
#include "vision/triangulation.h"
#include "core/random.h"
#include "experiments/harness/csv.h"
#include "experiments/lab/vision_rendered.h"
#include "sim/world.h"

namespace ttlab::experiments {
namespace {

using vision::CameraRig;
using vision::ConsensusMethod;

Eigen::Vector3d vector3(const Params& p, std::string_view key, const Eigen::Vector3d& fallback) {
  const std::vector<double> v =
      p.numbers(key, std::vector<double>{fallback.x(), fallback.y(), fallback.z()});
  if (v.size() != 3) p.fail(key, "expected a list of 3 numbers [x, y, z] in metres");
  return {v[0], v[1], v[2]};
}

Eigen::AlignedBox3d box(const Params& p, std::string_view key, const Eigen::AlignedBox3d& fallback) {
  const Params s = p.section(key);
  const Eigen::AlignedBox3d b(vector3(s, "min", fallback.min()), vector3(s, "max", fallback.max()));
  if (b.isEmpty() || (b.max() - b.min()).minCoeff() <= 0.0) {
    p.fail(key, "expected min < max in every axis");
  }
  return b;
}

// The rig of a cell, `rig.source`:
//   world: the world's generated ceiling rig with `cameras` cameras (sim/camera_rig.h, the rigs
//          `ttlab rig --cameras N` writes), converted through its exact projection matrices;
//   ring:  `cameras` on a circle of radius_m at height_m aimed at target_m, fovy_deg;
//   file:  a rig YAML (vision/rig_yaml.h); "{cameras}" in the path becomes the camera count.
struct RigSpec {
  int cameras = 4;
  std::string source = "world";
  std::string file;
  double radius_m = 2.5;
  double height_m = 3.0;
  Eigen::Vector3d target_W{0.0, -1.35, 1.15};
  double fovy_deg = 45.0;
  int width_px = 640;
  int height_px = 480;

  RigSpec(const Params& p, int camera_count) : cameras(camera_count) {
    const Params r = p.section("rig");
    source = r.choice("source", {"world", "ring", "file"}, "world");
    file = r.has("file") ? r.path("file") : "";
    if (source == "file" && file.empty()) p.fail("rig", "source: file needs rig.file");
    radius_m = r.number("radius_m", radius_m, 0.1, 100.0);
    height_m = r.number("height_m", height_m, -100.0, 100.0);
    target_W = vector3(r, "target_m", target_W);
    fovy_deg = r.number("fovy_deg", fovy_deg, 1.0, 179.0);
    width_px = static_cast<int>(r.integer("width_px", width_px, 1, 100000));
    height_px = static_cast<int>(r.integer("height_px", height_px, 1, 100000));
  }

  CameraRig build() const {
    if (source == "world") {
      sim::CeilingRigOptions options;
      options.num_cameras = cameras;
      CameraRig rig;
      for (const sim::CameraModel& cam : sim::makeCeilingRig(options)) {
        rig.cameras.push_back(vision::cameraFromProjection(
            cam.name, sim::projectionMatrix(cam), cam.width_px, cam.height_px));
      }
      return rig;
    }
    if (source == "file") {
      std::string path = file;
      if (const auto at = path.find("{cameras}"); at != std::string::npos) {
        path.replace(at, 9, std::to_string(cameras));
      }
      CameraRig rig = vision::readRigYaml(path);
      if (static_cast<int>(rig.cameras.size()) != cameras) {
        throw std::runtime_error(path + ": has " + std::to_string(rig.cameras.size()) +
                                 " cameras, the cell asks for " + std::to_string(cameras));
      }
      return rig;
    }
    return vision::makeCeilingRing(
        cameras, Eigen::Vector3d::Zero(), radius_m, height_m, target_W,
        vision::Intrinsics::fromFovy(fovy_deg * M_PI / 180.0, width_px, height_px));
  }
};

// Robot A's reach in front of its base (models/: base at y = -1.92 m, racket at z ~ 1.04 m).
const Eigen::AlignedBox3d kWorkspace_W(Eigen::Vector3d(-0.7, -1.8, 0.85),
                                       Eigen::Vector3d(0.7, -0.9, 1.5));

// The thesis's table 3.1 columns first (error over reported positions, its median, gross-error
// rate among reported positions, failure rate), then intervals and diagnostics. One entry per
// trial in each vector; NaN error/gross = no position reported in that trial.
void addTable31Columns(const std::vector<double>& error_cm_all,
                       const std::vector<double>& gross_all, const std::vector<double>& failure,
                       const std::vector<double>& few, const std::vector<double>& visible,
                       ResultRow* row) {
  std::vector<double> error, gross;
  for (double e : error_cm_all) {
    if (std::isfinite(e)) error.push_back(e);
  }
  for (double g : gross_all) {
    if (std::isfinite(g)) gross.push_back(g);
  }
  const double nan = std::nan("");
  auto rate = [](const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x;
    return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
  };
  auto wilson = [](const std::vector<double>& v) {
    std::int64_t s = 0;
    for (double x : v) s += x == 1.0;
    return v.empty() ? Interval{std::nan(""), std::nan("")}
                     : wilsonInterval(s, static_cast<std::int64_t>(v.size()));
  };
  row->add("error_cm", error.empty() ? nan : mean(error));
  row->add("error_std_cm", error.size() >= 2 ? stddev(error) : nan);
  row->add("error_median_cm", error.empty() ? nan : median(error));
  row->add("gross_error_rate", rate(gross));
  row->add("failure_rate", rate(failure));
  const Interval e = error.empty() ? Interval{nan, nan} : meanInterval(error);
  row->add("error_cm_ci95_lo", e.lo);
  row->add("error_cm_ci95_hi", e.hi);
  const Interval g = wilson(gross);
  row->add("gross_error_rate_ci95_lo", g.lo);
  row->add("gross_error_rate_ci95_hi", g.hi);
  const Interval f = wilson(failure);
  row->add("failure_rate_ci95_lo", f.lo);
  row->add("failure_rate_ci95_hi", f.hi);
  row->add("fewer_than_two_inliers_rate", rate(few));
  row->add("visible_cameras", mean(visible));
}

// epsilon_px, gate_m and the robust method's parts (`robust: {cheirality, workspace_gate,
// reverify}`); the method itself is left to the caller.
vision::ConsensusOptions consensusOptions(const Params& p) {
  vision::ConsensusOptions options;
  options.epsilon_px = p.number("epsilon_px", 4.0, 1e-6);
  options.workspace_W = box(p, "gate_m", vision::kTablePlayVolume_W);
  const Params parts = p.section("robust");
  options.cheirality = parts.boolean("cheirality", true);
  options.workspace_gate = parts.boolean("workspace_gate", true);
  options.reverify = parts.boolean("reverify", true);
  return options;
}

class ConsensusAccuracy final : public Experiment {
 public:
  explicit ConsensusAccuracy(const Params& p)
      : rig_spec_(p, static_cast<int>(p.integer("cameras", 4, 2, 1000))) {
    refuseRenamedKeys(p, kRenamedVisionKeys);
    options_ = consensusOptions(p);
    options_.method = vision::parseConsensusMethod(p.choice("consensus", {"alg7", "robust"}));
    sim_.noise_px = p.number("pixel_noise_px", 1.3, 0.0);
    sim_.outlier_prob = p.number("detection_outlier_prob", 0.0, 0.0, 1.0);
    gross_error_cm_ = p.number("gross_error_cm", 10.0, 0.0);
    workspace_W_ = box(p, "workspace_m", kWorkspace_W);
  }

  std::vector<MetricSpec> metrics() const override {
    return {{"error_cm", MetricSpec::Kind::kMean},
            {"gross_error", MetricSpec::Kind::kRate},
            {"failure", MetricSpec::Kind::kRate},
            {"fewer_than_two_inliers", MetricSpec::Kind::kRate},
            {"visible_cameras", MetricSpec::Kind::kMean}};
  }

  void prepare(std::mt19937_64&) override {
    rig_ = rig_spec_.build();
    model_ = std::make_unique<vision::ConsensusModel>(rig_);
  }

  TrialRecord runTrial(std::int64_t, std::mt19937_64& rng) const override {
    thread_local vision::ConsensusWorkspace workspace;
    thread_local vision::ConsensusResult result;
    thread_local vision::SimulatedDetections detections;
    const Eigen::Vector3d p_W = vision::uniformInBox(workspace_W_, rng);
    vision::simulateDetections(rig_, p_W, sim_, rng, &detections);
    vision::consensusTriangulate(*model_, detections.observations, options_, &workspace, &result);
    const double nan = std::nan("");
    const double error_cm = result.found ? 100.0 * (result.p_W - p_W).norm() : nan;
    return {error_cm, result.found ? (error_cm > gross_error_cm_ ? 1.0 : 0.0) : nan,
            result.found ? 0.0 : 1.0, detections.inliers < 2 ? 1.0 : 0.0,
            static_cast<double>(detections.visible)};
  }

  std::vector<ResultRow> aggregate(const std::vector<TrialRecord>& trials) const override {
    std::vector<double> error, gross, failure, few, visible;
    for (const TrialRecord& t : trials) {
      error.push_back(t[0]);
      gross.push_back(t[1]);
      failure.push_back(t[2]);
      few.push_back(t[3]);
      visible.push_back(t[4]);
    }
    ResultRow row;
    addTable31Columns(error, gross, failure, few, visible, &row);
    return {row};
  }

 private:
  RigSpec rig_spec_;
  vision::ConsensusOptions options_;
  vision::DetectionSimOptions sim_;
  double gross_error_cm_ = 10.0;
  Eigen::AlignedBox3d workspace_W_;
  CameraRig rig_;
  std::unique_ptr<vision::ConsensusModel> model_;
};

// The rendered mode serves both consensus methods from one frame, so it has no `consensus` key.
constexpr RenamedKey kRenamedRenderedKeys[] = {{"outlier_probs", "detection_outlier_probs"}};

class RenderedConsensusAccuracy final : public Experiment {
 public:
  static constexpr int kMethods = 2;  // alg7, robust
  static constexpr int kPerPair = 3;  // error_cm, gross_error, failure

  explicit RenderedConsensusAccuracy(const Params& p) {
    cameras_ = static_cast<int>(p.integer("cameras", 4, 2, 1000));
    options_ = consensusOptions(p);
    refuseRenamedKeys(p, kRenamedRenderedKeys);
    outlier_probs_ = p.numbers("detection_outlier_probs",
                               std::vector<double>{0.01, 0.05, 0.1, 0.25, 0.5}, 0.0, 1.0);
    if (outlier_probs_.empty()) {
      p.fail("detection_outlier_probs", "expected at least one probability");
    }
    gross_error_cm_ = p.number("gross_error_cm", 10.0, 0.0);
    workspace_W_ = box(p, "workspace_m", kWorkspace_W);
    classifier_path_ = p.has("classifier") ? p.path("classifier") : "";
    train_frames_ = static_cast<int>(p.integer("train_frames", 40, 1, 100000));
    train_seed_ = static_cast<std::uint64_t>(p.integer("train_seed", 1, 0));
    detector_options_ = readDetectorOptions(p.section("detector"));
  }

  std::vector<MetricSpec> metrics() const override {
    std::vector<MetricSpec> m;
    for (double p_o : outlier_probs_) {
      for (const char* method : {"alg7", "robust"}) {
        std::string prefix = method;  // appended, not `+`: GCC 12 warns falsely (-Wrestrict)
        prefix.append("_p").append(formatNumber(p_o)).append("_");
        m.push_back({prefix + "error_cm", MetricSpec::Kind::kMean});
        m.push_back({prefix + "gross_error", MetricSpec::Kind::kRate});
        m.push_back({prefix + "failure", MetricSpec::Kind::kRate});
      }
      std::string few = "p";
      few.append(formatNumber(p_o)).append("_fewer_than_two_inliers");
      m.push_back({few, MetricSpec::Kind::kRate});
    }
    m.push_back({"visible_cameras", MetricSpec::Kind::kMean});
    m.push_back({"hidden_cameras", MetricSpec::Kind::kMean});
    m.push_back({"ball_detections", MetricSpec::Kind::kMean});
    m.push_back({"false_detections", MetricSpec::Kind::kMean});
    m.push_back({"centroid_error_px", MetricSpec::Kind::kMean});
    for (const char* axis : {"x", "y", "z"}) {
      std::string name = "detector_error_";
      name.append(axis).append("_cm");
      m.push_back({name, MetricSpec::Kind::kMean});
    }
    return m;
  }

  void prepare(std::mt19937_64&) override {
    if (!classifier_path_.empty()) {
      classifier_ = vision::BallClassifier::loadText(classifier_path_);
    } else {
      std::mt19937_64 rng = makeRng(train_seed_, {0});
      classifier_ = trainOnRenderedFrames(train_frames_, rng);
    }
    // The rig as the renderer sees it (read back from the compiled MJCF).
    rig_ = RenderedLab(cameras_).rig();
    model_ = std::make_unique<vision::ConsensusModel>(rig_);
  }

  // A rendered frame's detections per camera, each marked whether it is the ball: within two
  // projected radii of the true centre (the criterion of `ttlab train detector`).
  struct FrameDetections {
    std::vector<std::optional<Eigen::Vector2d>> found;
    std::vector<bool> is_ball;
    int visible = 0, hidden = 0, ball_detections = 0, false_detections = 0;
    double centroid_px = 0.0;  // summed over the ball detections
    std::vector<vision::Matrix34d> ball_P;  // the cameras of the ball detections
    std::vector<Eigen::Vector2d> ball_uv;
  };

  FrameDetections detectInImages(RenderedLab& lab, const std::vector<cv::Mat>& images,
                                 const Eigen::Vector3d& p_W) const {
    FrameDetections d;
    d.found.resize(cameras_);
    d.is_ball.assign(cameras_, false);
    vision::BallDetector detector(classifier_, detector_options_);
    // A camera's line of sight to the ball centre may be blocked by a drawn geom (geom groups
    // 0-2, what the renderer shows): the resting arm, mostly. Counted to explain misses.
    const mjModel* m = lab.world().model();
    const mjtByte drawn_groups[mjNGROUP] = {1, 1, 1, 0, 0, 0};
    const int ball_body = m->geom_bodyid[lab.world().ballGeom()];
    for (int i = 0; i < cameras_; ++i) {
      const vision::BallLabel label = lab.label(i, p_W);
      d.visible += label.radius_px > 0;
      if (label.radius_px > 0) {
        const Eigen::Vector3d c_W = rig_.cameras[i].centre_W();
        const Eigen::Vector3d ray_W = p_W - c_W;
        int geom = -1;
        mj_ray(m, lab.world().data(), c_W.data(), ray_W.data(), drawn_groups, 1, -1, &geom);
        d.hidden += geom >= 0 && m->geom_bodyid[geom] != ball_body;
      }
      if (const auto r = detector.detect(images[i])) {
        d.found[i] = Eigen::Vector2d(r->u_px, r->v_px);
        d.is_ball[i] = label.radius_px > 0 && std::hypot(r->u_px - label.u_px, r->v_px - label.v_px) <=
                                                2.0 * label.radius_px;
        d.ball_detections += d.is_ball[i];
        d.false_detections += !d.is_ball[i];
        if (d.is_ball[i]) {
          d.centroid_px += std::hypot(r->u_px - label.u_px, r->v_px - label.v_px);
          d.ball_P.push_back(rig_.cameras[i].P());
          d.ball_uv.push_back(*d.found[i]);
        }
      }
    }
    return d;
  }

  TrialRecord runTrial(std::int64_t, std::mt19937_64& rng) const override {
    // One lab per thread (it owns an OSMesa context), rebuilt when a cell with another camera
    // count comes to this thread.
    thread_local std::unique_ptr<RenderedLab> lab;
    thread_local std::vector<cv::Mat> images;
    if (!lab || static_cast<int>(lab->rig().cameras.size()) != cameras_) {
      lab.reset();
      lab = std::make_unique<RenderedLab>(cameras_);
    }
    const Eigen::Vector3d p_W = vision::uniformInBox(workspace_W_, rng);
    lab->renderBallAt(p_W, &images);

    const FrameDetections det = detectInImages(*lab, images, p_W);
    const std::vector<std::optional<Eigen::Vector2d>>& found = det.found;
    const std::vector<bool>& is_ball = det.is_ball;
    const std::vector<vision::Matrix34d>& ball_P = det.ball_P;
    const std::vector<Eigen::Vector2d>& ball_uv = det.ball_uv;
    // The detector alone: every true detection triangulated together. Its signed error is the
    // part of the error that more cameras cannot average away if it is common to all views.
    const auto p_det = ball_P.size() >= 2 ? vision::triangulate(ball_P, ball_uv) : std::nullopt;
    const Eigen::Vector3d bias_cm =
        p_det ? Eigen::Vector3d(100.0 * (*p_det - p_W)) : Eigen::Vector3d::Constant(std::nan(""));
    // Outlier draws in a fixed order, shared by every p_o (see the top of this file).
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<double> u(cameras_);
    std::vector<Eigen::Vector2d> random_px(cameras_);
    for (int i = 0; i < cameras_; ++i) {
      const vision::Intrinsics& k = rig_.cameras[i].intrinsics();
      u[i] = unit(rng);
      random_px[i].x() = unit(rng) * k.width_px - 0.5;
      random_px[i].y() = unit(rng) * k.height_px - 0.5;
    }

    thread_local vision::ConsensusWorkspace workspace;
    thread_local vision::ConsensusResult result;
    std::vector<vision::Observation> obs;
    const double nan = std::nan("");
    TrialRecord record;
    for (double p_o : outlier_probs_) {
      obs.clear();
      int inliers = 0;
      for (int i = 0; i < cameras_; ++i) {
        if (u[i] < p_o) {
          obs.push_back({i, random_px[i].x(), random_px[i].y()});
        } else if (found[i]) {
          obs.push_back({i, found[i]->x(), found[i]->y()});
          inliers += is_ball[i];
        }
      }
      for (ConsensusMethod method : {ConsensusMethod::kAlg7, ConsensusMethod::kRobust}) {
        vision::ConsensusOptions o = options_;
        o.method = method;
        vision::consensusTriangulate(*model_, obs, o, &workspace, &result);
        const double error_cm = result.found ? 100.0 * (result.p_W - p_W).norm() : nan;
        record.push_back(error_cm);
        record.push_back(result.found ? (error_cm > gross_error_cm_ ? 1.0 : 0.0) : nan);
        record.push_back(result.found ? 0.0 : 1.0);
      }
      record.push_back(inliers < 2 ? 1.0 : 0.0);
    }
    record.push_back(det.visible);
    record.push_back(det.hidden);
    record.push_back(det.ball_detections);
    record.push_back(det.false_detections);
    record.push_back(det.ball_detections > 0 ? det.centroid_px / det.ball_detections : nan);
    for (int k = 0; k < 3; ++k) record.push_back(bias_cm(k));
    return record;
  }

  // One row per (consensus, p_o): consensus, detection_outlier_prob, the geometric mode's columns, then per
  // frame the cameras whose view of the ball centre is blocked, and the detector's reports that
  // are the ball (ball_detections) or are not (false_detections), before outliers; the mean
  // distance of a true detection to the projected centre (centroid_error_px) and the mean signed
  // error of triangulating all true detections together (detector_error_{x,y,z}_cm: a bias).
  std::vector<ResultRow> aggregate(const std::vector<TrialRecord>& trials) const override {
    const int per_prob = kMethods * kPerPair + 1;
    const int tail = static_cast<int>(outlier_probs_.size()) * per_prob;
    auto column = [&](int index) {
      std::vector<double> v;
      for (const TrialRecord& t : trials) v.push_back(t[index]);
      return v;
    };
    std::vector<ResultRow> rows;
    for (int m = 0; m < kMethods; ++m) {
      for (int k = 0; k < static_cast<int>(outlier_probs_.size()); ++k) {
        const int base = k * per_prob + m * kPerPair;
        ResultRow row;
        row.add("consensus", std::string(m == 0 ? "alg7" : "robust"));
        row.add("detection_outlier_prob", outlier_probs_[k]);
        addTable31Columns(column(base), column(base + 1), column(base + 2),
                          column(k * per_prob + kMethods * kPerPair), column(tail), &row);
        row.add("hidden_cameras", mean(column(tail + 1)));
        row.add("ball_detections", mean(column(tail + 2)));
        row.add("false_detections", mean(column(tail + 3)));
        auto finite_mean = [&](int index) {
          std::vector<double> v;
          for (double x : column(index)) {
            if (std::isfinite(x)) v.push_back(x);
          }
          return v.empty() ? std::nan("") : mean(v);
        };
        row.add("centroid_error_px", finite_mean(tail + 4));
        row.add("detector_error_x_cm", finite_mean(tail + 5));
        row.add("detector_error_y_cm", finite_mean(tail + 6));
        row.add("detector_error_z_cm", finite_mean(tail + 7));
        rows.push_back(row);
      }
    }
    return rows;
  }

 private:
  int cameras_ = 4;
  vision::ConsensusOptions options_;
  std::vector<double> outlier_probs_;
  double gross_error_cm_ = 10.0;
  Eigen::AlignedBox3d workspace_W_;
  std::string classifier_path_;
  int train_frames_ = 40;
  std::uint64_t train_seed_ = 1;
  vision::DetectorOptions detector_options_;
  vision::BallClassifier classifier_;
  CameraRig rig_;
  std::unique_ptr<vision::ConsensusModel> model_;
};

// Table 3.2's frames (10% outliers) and what one consensus call keeps of them: its supporters
// against the observations that are the ball. Its run time is build/bin/vision_bench's
// (BM_Consensus, BM_ConsensusRobust): clock readings differ from run to run, so they stay out of
// the results, which are byte-identical for a config and seed.
class ConsensusSupport final : public Experiment {
 public:
  explicit ConsensusSupport(const Params& p)
      : rig_spec_(p, static_cast<int>(p.integer("cameras", 4, 2, 1000))) {
    refuseRenamedKeys(p, kRenamedVisionKeys);
    if (p.has("repeats")) {
      p.fail("repeats", "timing repeats are build/bin/vision_bench's (BM_Consensus); one trial is "
                        "one frame");
    }
    options_ = consensusOptions(p);
    options_.method = vision::parseConsensusMethod(p.choice("consensus", {"alg7", "robust"}));
    sim_.noise_px = p.number("pixel_noise_px", 1.3, 0.0);
    sim_.outlier_prob = p.number("detection_outlier_prob", 0.1, 0.0, 1.0);
    workspace_W_ = box(p, "workspace_m", kWorkspace_W);
  }

  std::vector<MetricSpec> metrics() const override {
    return {{"found", MetricSpec::Kind::kRate},
            {"support", MetricSpec::Kind::kMean},
            {"outliers", MetricSpec::Kind::kMean},
            {"outliers_kept", MetricSpec::Kind::kMean},
            {"inliers_dropped", MetricSpec::Kind::kMean}};
  }

  void prepare(std::mt19937_64&) override {
    rig_ = rig_spec_.build();
    model_ = std::make_unique<vision::ConsensusModel>(rig_);
  }

  // outliers: the frame's random-pixel reports; outliers_kept: those among the supporters;
  // inliers_dropped: reports of the ball that are not supporters (all of them when nothing is
  // found).
  TrialRecord runTrial(std::int64_t, std::mt19937_64& rng) const override {
    thread_local vision::ConsensusWorkspace workspace;
    thread_local vision::ConsensusResult result;
    thread_local vision::SimulatedDetections detections;
    vision::simulateDetections(rig_, vision::uniformInBox(workspace_W_, rng), sim_, rng,
                               &detections);
    vision::consensusTriangulate(*model_, detections.observations, options_, &workspace, &result);
    const int observations = static_cast<int>(detections.observations.size());
    int outliers_kept = 0, inliers_kept = 0;
    if (result.found) {
      for (int i : result.inliers) {
        outliers_kept += !detections.is_inlier[i];
        inliers_kept += detections.is_inlier[i];
      }
    }
    return {result.found ? 1.0 : 0.0, static_cast<double>(result.found ? result.support : 0),
            static_cast<double>(observations - detections.inliers),
            static_cast<double>(outliers_kept),
            static_cast<double>(detections.inliers - inliers_kept)};
  }

 private:
  RigSpec rig_spec_;
  vision::ConsensusOptions options_;
  vision::DetectionSimOptions sim_;
  Eigen::AlignedBox3d workspace_W_;
  CameraRig rig_;
  std::unique_ptr<vision::ConsensusModel> model_;
};

class RacketTracking final : public Experiment {
 public:
  explicit RacketTracking(const Params& p) {
    classifier_path_ = p.has("classifier") ? p.path("classifier") : "";
    train_frames_ = static_cast<int>(p.integer("train_frames", 40, 1, 100000));
    frame_period_s_ = p.number("frame_period_s", 1.0 / 30.0, 1e-4, 10.0);
    options_.epsilon_px = p.number("epsilon_px", 4.0, 1e-6);
    options_.workspace_W = box(p, "gate_m", vision::kTablePlayVolume_W);
    gross_error_cm_ = p.number("gross_error_cm", 10.0, 0.0);
    bin_cm_ = p.number("bin_cm", 1.0, 1e-3);
    max_cm_ = p.number("histogram_max_cm", 40.0, 1e-3);
    amplitude_rad_ = p.number("amplitude_rad", 0.5, 0.0, 2.0);
    const Params blob = p.section("rtblob");
    blob_options_.sigma = blob.number("sigma", blob_options_.sigma, 1e-3);
    blob_options_.min_score = blob.number("min_score", blob_options_.min_score, 0.0, 1.0);
    blob_options_.disc_radius_px =
        static_cast<int>(blob.integer("disc_radius_px", blob_options_.disc_radius_px, 1, 100));
    detector_options_ = readDetectorOptions(p.section("detector"));
  }

  std::vector<MetricSpec> metrics() const override {
    return {{"alg7_error_cm", MetricSpec::Kind::kMean},
            {"robust_error_cm", MetricSpec::Kind::kMean},
            {"rtblob_error_cm", MetricSpec::Kind::kMean},
            {"ours_detections", MetricSpec::Kind::kMean},
            {"rtblob_detections", MetricSpec::Kind::kMean}};
  }

  void prepare(std::mt19937_64& rng) override {
    if (!classifier_path_.empty()) {
      classifier_ = vision::BallClassifier::loadText(classifier_path_);
      return;
    }
    classifier_ = trainOnRenderedFrames(train_frames_, rng);
  }

  TrialRecord runTrial(std::int64_t trial, std::mt19937_64&) const override {
    thread_local std::unique_ptr<RenderedLab> lab;
    if (!lab) lab = std::make_unique<RenderedLab>();
    sim::World& world = lab->world();
    world.resetHome();
    // Three joints swing at incommensurate rates so the racket sweeps a volume, not a loop.
    const double t = trial * frame_period_s_;
    sim::ArmVector q = world.homeQ(0);
    q(0) += amplitude_rad_ * std::sin(2 * M_PI * 0.23 * t);
    q(1) += 0.6 * amplitude_rad_ * std::sin(2 * M_PI * 0.37 * t + 1.0);
    q(3) += 0.8 * amplitude_rad_ * std::sin(2 * M_PI * 0.31 * t + 2.0);
    q(5) += amplitude_rad_ * std::sin(2 * M_PI * 0.41 * t + 0.5);
    world.setArmState(0, q, sim::ArmVector::Zero());
    world.forward();
    const Eigen::Isometry3d X_WR = world.racketPose(0);
    Eigen::Vector3d n_W = X_WR.linear().col(2);
    if (n_W.z() < 0) n_W = -n_W;  // the face the ceiling cameras see
    BallState ball;
    ball.p_W = X_WR.translation() + (world.ballParams().radius_m + 0.002) * n_W;
    world.setBall(ball);
    world.forward();
    std::vector<cv::Mat> images;
    lab->renderCurrent(&images);

    vision::BallDetector ours(classifier_, detector_options_);
    vision::ColourBlobDetector blob(blob_options_);
    std::vector<vision::Observation> ours_obs, blob_obs;
    for (int i = 0; i < static_cast<int>(images.size()); ++i) {
      if (const auto r = ours.detect(images[i])) ours_obs.push_back({i, r->u_px, r->v_px});
      if (const auto b = blob.detect(images[i])) blob_obs.push_back({i, b->x(), b->y()});
    }
    const vision::ConsensusModel model(lab->rig());
    vision::ConsensusWorkspace workspace(static_cast<int>(images.size()));
    vision::ConsensusResult result;
    const double nan = std::nan("");
    TrialRecord record(5, nan);
    for (int m = 0; m < 2; ++m) {
      vision::ConsensusOptions o = options_;
      o.method = m == 0 ? ConsensusMethod::kAlg7 : ConsensusMethod::kRobust;
      vision::consensusTriangulate(model, ours_obs, o, &workspace, &result);
      if (result.found) record[m] = 100.0 * (result.p_W - ball.p_W).norm();
    }
    const auto blob_p = vision::fixedPairTriangulate(
        model, blob_obs, vision::consecutiveCameraPairs(static_cast<int>(images.size())));
    if (blob_p) record[2] = 100.0 * (*blob_p - ball.p_W).norm();
    record[3] = static_cast<double>(ours_obs.size());
    record[4] = static_cast<double>(blob_obs.size());
    return record;
  }

  std::vector<ResultRow> aggregate(const std::vector<TrialRecord>& trials) const override {
    const char* methods[3] = {"alg7", "robust", "rtblob"};
    const double nan = std::nan("");
    std::vector<ResultRow> rows;
    const int bins = static_cast<int>(std::ceil(max_cm_ / bin_cm_));
    for (int m = 0; m < 3; ++m) {
      std::vector<double> error;
      for (const TrialRecord& t : trials) {
        if (std::isfinite(t[m])) error.push_back(t[m]);
      }
      const double n = static_cast<double>(error.size());
      double gross = 0.0, max_error = 0.0;
      for (double e : error) {
        gross += e > gross_error_cm_;
        max_error = std::max(max_error, e);
      }
      ResultRow summary;
      summary.add("method", std::string(methods[m]));
      summary.add("bin_lo_cm", nan);
      summary.add("fraction", nan);
      summary.add("error_cm", error.empty() ? nan : mean(error));
      summary.add("error_std_cm", error.size() >= 2 ? stddev(error) : nan);
      summary.add("error_median_cm", error.empty() ? nan : median(error));
      summary.add("error_max_cm", error.empty() ? nan : max_error);
      summary.add("gross_error_rate", error.empty() ? nan : gross / n);
      summary.add("failure_rate", 1.0 - n / static_cast<double>(trials.size()));
      rows.push_back(summary);
      // Histogram of the reported errors; the last bin also holds everything beyond it.
      std::vector<double> counts(bins, 0.0);
      for (double e : error) counts[std::min(bins - 1, static_cast<int>(e / bin_cm_))] += 1.0;
      for (int b = 0; b < bins; ++b) {
        ResultRow row;
        row.add("method", std::string(methods[m]));
        row.add("bin_lo_cm", b * bin_cm_);
        row.add("fraction", error.empty() ? nan : counts[b] / n);
        for (const char* k : {"error_cm", "error_std_cm", "error_median_cm", "error_max_cm",
                              "gross_error_rate", "failure_rate"}) {
          row.add(k, nan);
        }
        rows.push_back(row);
      }
    }
    return rows;
  }

 private:
  std::string classifier_path_;
  int train_frames_ = 40;
  double frame_period_s_ = 1.0 / 30.0;
  vision::ConsensusOptions options_;
  vision::DetectorOptions detector_options_;
  vision::ColourBlobOptions blob_options_;
  double gross_error_cm_ = 10.0;
  double bin_cm_ = 1.0;
  double max_cm_ = 40.0;
  double amplitude_rad_ = 0.5;
  vision::BallClassifier classifier_;
};

TTLAB_REGISTER_EXPERIMENT(
    "vision_racket_tracking",
    "Ball on a moving racket tracked through rendered cameras: ours vs an RTBlob-like baseline "
    "(thesis fig. 3.4)",
    [](const Params& p) { return std::make_unique<RacketTracking>(p); });

TTLAB_REGISTER_EXPERIMENT(
    "vision_consensus",
    "Consensus triangulation under outliers: error and failure vs cameras (thesis table 3.1)",
    [](const Params& p) -> std::unique_ptr<Experiment> {
      if (p.choice("mode", {"geometric", "rendered"}, "geometric") == "rendered") {
        return std::make_unique<RenderedConsensusAccuracy>(p);
      }
      return std::make_unique<ConsensusAccuracy>(p);
    });

TTLAB_REGISTER_EXPERIMENT(
    "vision_consensus_support",
    "Table 3.2's frames: what one consensus call keeps, supporters vs true detections, vs cameras",
    [](const Params& p) { return std::make_unique<ConsensusSupport>(p); });
// The timing runner's times are build/bin/vision_bench's now; its config runs the support runner.
static const bool kTimingReplaced = ExperimentRegistry::instance().add(
    {"vision_consensus_timing", "replaced: vision_consensus_support and build/bin/vision_bench",
     [](const Params& p) -> std::unique_ptr<Experiment> {
       p.fail("", "experiment \"vision_consensus_timing\" was replaced: its times are "
                  "build/bin/vision_bench (BM_Consensus, BM_ConsensusRobust); use experiment: "
                  "vision_consensus_support for its results");
     },
     "vision_consensus_support"});

}  // namespace
}  // namespace ttlab::experiments
