// `vision_racket_tracking` (configs/fig_3_4.yaml): thesis figure 3.4 in the simulated lab. A ball
// sits on robot A's racket while the arm moves (kinematically: sinusoids about the home posture);
// each trial is one frame at t = trial * frame_period_s rendered by the scene's 4 ceiling cameras.
// Ours: the trained 5x5 unit + Algorithm 6 per image, then consensus (alg7 and robust); baseline:
// colour blob per image and fixed camera pairs (vision/rtblob.h). The 3D error against MuJoCo's
// ball position is histogrammed per method; summary rows carry mean/std/median/max error, the
// gross-error and the failure rate.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "experiments/harness/experiment.h"
#include "experiments/harness/stats.h"
#include "experiments/lab/consensus_config.h"
#include "experiments/lab/vision_rendered.h"
#include "sim/world.h"
#include "vision/ball_detector.h"
#include "vision/consensus.h"
#include "vision/rtblob.h"
#include "vision/triangulation.h"

namespace ttlab::experiments {
namespace {

using vision::ConsensusMethod;

class RacketTracking final : public Experiment {
 public:
  explicit RacketTracking(const Params& p) {
    classifier_path_ = p.has("classifier") ? p.path("classifier") : "";
    train_frames_ = static_cast<int>(p.integer("train_frames", 40, 1, 100000));
    frame_period_s_ = p.number("frame_period_s", 1.0 / 30.0, 1e-4, 10.0);
    options_.epsilon_px = p.number("epsilon_px", 4.0, 1e-6);
    options_.workspace_W = readBox(p, "gate_m", vision::kTablePlayVolume_W);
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

}  // namespace
}  // namespace ttlab::experiments
