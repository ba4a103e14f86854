// `vision_consensus_rendered` (configs/table_3_1_rendered.yaml): thesis table 3.1 through
// rendered images: the ball at a position uniform in the workspace, arms at home, the world's
// generated rig of c cameras rendered off-screen (experiments/lab/vision_rendered.h), the trained
// 5x5 unit + Algorithm 6 per image (vision/ball_detector.h), each camera's report replaced by a
// uniformly random pixel with probability p_o (as in vision_consensus, also for a camera that
// found nothing), then both consensus methods. Rendering is the cost, so one rendered frame serves
// every p_o of `detection_outlier_probs` and both methods: per camera one uniform u and one random
// pixel are drawn, and the report is replaced iff u < p_o (common random numbers: the outliers at
// a higher p_o are a superset of those at a lower one). A cell is a camera count; its rows are
// (consensus, p_o) pairs with vision_consensus's columns, plus the detector's own hit and
// false-detection counts. The detector is trained in prepare() on `train_frames` rendered frames
// of the scene's cameras (the same data as fig_3_4 and `ttlab train detector --source rendered`),
// drawn from makeRng(train_seed) so every cell gets the same classifier; or loaded from
// `classifier`.
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "core/random.h"
#include "experiments/harness/csv.h"
#include "experiments/harness/experiment.h"
#include "experiments/harness/renamed_keys.h"
#include "experiments/harness/stats.h"
#include "experiments/lab/consensus_config.h"
#include "experiments/lab/vision_rendered.h"
#include "sim/world.h"
#include "vision/ball_detector.h"
#include "vision/camera.h"
#include "vision/consensus.h"
#include "vision/detection_sim.h"
#include "vision/triangulation.h"

namespace ttlab::experiments {
namespace {

using vision::CameraRig;
using vision::ConsensusMethod;

// One frame serves both consensus methods, so this runner has no `consensus` key.
constexpr RenamedKey kRenamedRenderedKeys[] = {{"outlier_probs", "detection_outlier_probs"}};

class RenderedConsensusAccuracy final : public Experiment {
 public:
  static constexpr int kMethods = 2;  // alg7, robust
  static constexpr int kPerPair = 3;  // error_cm, gross_error, failure

  explicit RenderedConsensusAccuracy(const Params& p) {
    cameras_ = static_cast<int>(p.integer("cameras", 4, 2, 1000));
    options_ = readConsensusOptions(p);
    refuseRenamedKeys(p, kRenamedRenderedKeys);
    outlier_probs_ = p.numbers("detection_outlier_probs",
                               std::vector<double>{0.01, 0.05, 0.1, 0.25, 0.5}, 0.0, 1.0);
    if (outlier_probs_.empty()) {
      p.fail("detection_outlier_probs", "expected at least one probability");
    }
    gross_error_cm_ = p.number("gross_error_cm", 10.0, 0.0);
    workspace_W_ = readBox(p, "workspace_m", kRobotWorkspace_W);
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
        addConsensusAccuracyColumns(column(base), column(base + 1), column(base + 2),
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

TTLAB_REGISTER_EXPERIMENT(
    "vision_consensus_rendered",
    "Consensus triangulation through rendered images: error and failure vs cameras and outliers "
    "(thesis table 3.1)",
    [](const Params& p) { return std::make_unique<RenderedConsensusAccuracy>(p); });
}  // namespace
}  // namespace ttlab::experiments
