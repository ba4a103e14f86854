// `vision_consensus_support` (configs/table_3_2.yaml): thesis table 3.2's frames (10% outliers,
// 1.3 px noise, one per trial) and what one consensus call keeps of them: its supporters against
// the reports that are the ball. The table's run times are build/bin/vision_bench's
// (BM_Consensus, BM_ConsensusRobust): clock readings differ from run to run, so they stay out of
// the results, which are byte-identical for a config and seed.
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

class ConsensusSupport final : public Experiment {
 public:
  explicit ConsensusSupport(const Params& p) : cell_(p, 0.1) {
    if (p.has("repeats")) {
      p.fail("repeats", "timing repeats are build/bin/vision_bench's (BM_Consensus); one trial is "
                        "one frame");
    }
  }

  std::vector<MetricSpec> metrics() const override {
    return {{"found", MetricSpec::Kind::kRate},
            {"support", MetricSpec::Kind::kMean},
            {"outliers", MetricSpec::Kind::kMean},
            {"outliers_kept", MetricSpec::Kind::kMean},
            {"inliers_dropped", MetricSpec::Kind::kMean}};
  }

  void prepare(std::mt19937_64&) override { cell_.build(); }

  // outliers: the frame's random-pixel reports; outliers_kept: those among the supporters;
  // inliers_dropped: reports of the ball that are not supporters (all of them when nothing is
  // found).
  TrialRecord runTrial(std::int64_t, std::mt19937_64& rng) const override {
    thread_local vision::ConsensusWorkspace workspace;
    thread_local vision::ConsensusResult result;
    thread_local vision::SimulatedDetections detections;
    vision::simulateDetections(cell_.rig, vision::uniformInBox(cell_.workspace_W, rng), cell_.sim,
                               rng, &detections);
    vision::consensusTriangulate(*cell_.model, detections.observations, cell_.options, &workspace,
                                 &result);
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
  SimulatedConsensusCell cell_;
};

TTLAB_REGISTER_EXPERIMENT(
    "vision_consensus_support",
    "Table 3.2's frames: what one consensus call keeps, supporters vs true detections, vs cameras",
    [](const Params& p) { return std::make_unique<ConsensusSupport>(p); });
// The timing runner of table 3.2 is refused with what replaced it.
static const bool kVisionConsensusTimingReplaced = ExperimentRegistry::instance().addReplaced(
    "vision_consensus_timing", "vision_consensus_support",
    "its times are build/bin/vision_bench (BM_Consensus, BM_ConsensusRobust)");

}  // namespace
}  // namespace ttlab::experiments
