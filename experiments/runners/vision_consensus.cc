// `vision_consensus` (configs/table_3_1.yaml): thesis table 3.1 with simulated detections. Per trial a ball position uniform in the robot's
// workspace, the detections of a c-camera rig (vision/detection_sim.h: 1.3 px noise, outliers
// uniform over the image with probability p_o), one call of the consensus method. Metrics: the
// 3D error of a reported position, whether it is gross (> gross_error_cm), whether no position
// was reported (failure), and whether fewer than two detections were the ball.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "experiments/harness/experiment.h"
#include "experiments/lab/consensus_config.h"
#include "vision/camera.h"
#include "vision/consensus.h"
#include "vision/detection_sim.h"

namespace ttlab::experiments {
namespace {

using vision::CameraRig;

class ConsensusAccuracy final : public Experiment {
 public:
  explicit ConsensusAccuracy(const Params& p)
      : cell_(p, 0.0), gross_error_cm_(p.number("gross_error_cm", 10.0, 0.0)) {}

  std::vector<MetricSpec> metrics() const override {
    return {{"error_cm", MetricSpec::Kind::kMean},
            {"gross_error", MetricSpec::Kind::kRate},
            {"failure", MetricSpec::Kind::kRate},
            {"fewer_than_two_inliers", MetricSpec::Kind::kRate},
            {"visible_cameras", MetricSpec::Kind::kMean}};
  }

  void prepare(std::mt19937_64&) override { cell_.build(); }

  TrialRecord runTrial(std::int64_t, std::mt19937_64& rng) const override {
    thread_local vision::ConsensusWorkspace workspace;
    thread_local vision::ConsensusResult result;
    thread_local vision::SimulatedDetections detections;
    const Eigen::Vector3d p_W = vision::uniformInBox(cell_.workspace_W, rng);
    vision::simulateDetections(cell_.rig, p_W, cell_.sim, rng, &detections);
    vision::consensusTriangulate(*cell_.model, detections.observations, cell_.options, &workspace,
                                 &result);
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
    addConsensusAccuracyColumns(error, gross, failure, few, visible, &row);
    return {row};
  }

 private:
  SimulatedConsensusCell cell_;
  double gross_error_cm_ = 10.0;
};

// Rendered images are their own runner now; `mode: geometric` stays accepted.
TTLAB_REGISTER_EXPERIMENT(
    "vision_consensus",
    "Consensus triangulation under outliers: error and failure vs cameras (thesis table 3.1)",
    [](const Params& p) -> std::unique_ptr<Experiment> {
      if (p.has("mode") && p.choice("mode", {"geometric", "rendered"}) == "rendered") {
        p.fail("mode", "mode: rendered is its own runner now: use experiment: "
                       "vision_consensus_rendered (without mode)");
      }
      return std::make_unique<ConsensusAccuracy>(p);
    });
}  // namespace
}  // namespace ttlab::experiments
