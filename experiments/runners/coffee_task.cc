// experiments/runners/coffee_task.cc (`experiment: coffee_task`): the whole coffee task of thesis
// section 2.4.2 (fig. 2.8) as a sequence of three primitives — beans into the grinder, the scoop
// under the spout, grounds into the brewing chamber — one episode per trial
// (experiments/lab/coffee_task.h: learning, conditioning, execution and judging), with new
// placements of the grinder and the machine and a new start posture each trial.
//
// Metrics, per step a (beans -> hopper), b (scoop under the spout), c (grounds -> chamber):
// <step>_success and <step>_dangerous (an arm or spoon geom touched the table, grinder or
// machine during that step); task_success (all three succeeded and nothing was touched);
// beans_ground (fraction of the beans in the hopper), grounds_caught (fraction of the released
// clumps in the scoop at b's end), grounds_in_chamber (fraction of the released clumps in the
// chamber at the end); report_error_mm (the cameras' machine position error); no_plan (the ball
// was not seen or a plan had no IK solution); unstable (MuJoCo warned).
#include "experiments/lab/coffee_task.h"

#include <cmath>
#include <limits>
#include <memory>

#include "experiments/harness/experiment.h"

namespace ttlab::experiments {
namespace {

class CoffeeTaskExperiment final : public Experiment {
 public:
  explicit CoffeeTaskExperiment(const Params& p) : c_(readCoffeeTaskConfig(p)) {}

  std::vector<MetricSpec> metrics() const override {
    using K = MetricSpec::Kind;
    return {{"a_success", K::kRate},       {"b_success", K::kRate},
            {"c_success", K::kRate},       {"task_success", K::kRate},
            {"a_dangerous", K::kRate},     {"b_dangerous", K::kRate},
            {"c_dangerous", K::kRate},     {"beans_ground", K::kMean},
            {"grounds_caught", K::kMean},  {"grounds_in_chamber", K::kMean},
            {"report_error_mm", K::kMean}, {"no_plan", K::kRate},
            {"unstable", K::kRate}};
  }

  void prepare(std::mt19937_64&) override {
    task_ = std::make_unique<CoffeeTask>(c_);
    demos_used_ = task_->demosUsed();
  }

  PreparedValues preparedValues() const override { return {{"demos_used", demos_used_}}; }
  void restorePrepared(const PreparedValues& values) override {
    for (const auto& [k, v] : values) {
      if (k == "demos_used") demos_used_ = v;
    }
  }

  std::vector<ResultRow> aggregate(const std::vector<TrialRecord>& trials) const override {
    std::vector<ResultRow> rows = Experiment::aggregate(trials);
    for (ResultRow& row : rows) row.add("demos_used", demos_used_);
    return rows;
  }

  TrialRecord runTrial(std::int64_t, std::mt19937_64& rng) const override {
    sim::CoffeeWorld world(task_->worldConfig());
    const CoffeeTaskOutcome o = task_->run(world, rng);
    const auto rate = [](bool b) { return b ? 1.0 : 0.0; };
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double released = o.grounds_released;
    return {rate(o.planned && o.success[0]),
            rate(o.planned && o.success[1]),
            rate(o.planned && o.success[2]),
            rate(o.taskSuccess()),
            rate(o.dangerous[0]),
            rate(o.dangerous[1]),
            rate(o.dangerous[2]),
            static_cast<double>(o.beans_ground) / o.beans,
            released > 0 ? o.grounds_in_spoon / released : nan,
            released > 0 ? o.grounds_in_chamber / released : nan,
            o.report_error_mm,
            rate(!o.planned),
            rate(o.unstable)};
  }

 private:
  CoffeeTaskConfig c_;
  std::unique_ptr<CoffeeTask> task_;
  double demos_used_ = 0.0;
};

TTLAB_REGISTER_EXPERIMENT("coffee_task",
                          "The whole coffee task as three primitives: beans into the grinder, the "
                          "scoop under the spout, grounds into the chamber (thesis fig. 2.8)",
                          [](const Params& p) {
                            return std::make_unique<CoffeeTaskExperiment>(p);
                          });

}  // namespace
}  // namespace ttlab::experiments
