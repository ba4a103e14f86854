// Tests for experiments/runners/coffee_task.cc (`experiment: coffee_task`, the whole coffee task
// of thesis fig. 2.8): configs/coffee_task.yaml at a reduced size on its development seed runs the
// learned sequence end to end, step by step, without touching the grinder, the machine or the
// table.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "experiments/harness/harness.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

RunSummary runCoffeeTask(const std::string& out_dir, const std::vector<std::string>& overrides) {
  RunOptions options;
  options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/coffee_task.yaml";
  options.out_dir = out_dir;
  options.overrides = {"seed=11"};  // the config's development seed
  options.overrides.insert(options.overrides.end(), overrides.begin(), overrides.end());
  options.jobs = 1;
  options.progress = false;
  return runExperimentConfig(options);
}

// Six episodes of the learned sequence (12 demonstrations learned by MAP, as the config; ~50 s on
// one core, most of it MAP's EM). Each step must succeed in at least 5 of 6 episodes and the whole
// task in at least 4 of 6; no step may touch an obstacle. Measured on this seed: every step 6/6,
// nothing touched (least squares instead: step a 5/6, one bean of 48 off the hopper). A primitive
// broken by a regression (a missed hopper, scoop or chamber, a path through
// the grinder) fails most episodes at its step; one episode of slack per bound because a single
// bean off the lip fails a whole step. The run is deterministic, so the bounds do not flicker.
TEST(CoffeeTask, LearnedSequenceSucceedsStepByStepWithoutTouching) {
  testing::TempDir dir;
  const RunSummary s = runCoffeeTask(dir.str(), {"trials=6", "sweep={policy: [promp]}"});
  ASSERT_EQ(s.rows.size(), 1u);
  const ResultRow& row = s.rows.front();
  for (const std::string step : {"a", "b", "c"}) {
    EXPECT_GE(testing::columnNumber(row, step + "_success"), 5.0 / 6.0 - 1e-9) << step;
    EXPECT_EQ(testing::columnNumber(row, step + "_dangerous"), 0.0) << step;
  }
  EXPECT_GE(testing::columnNumber(row, "task_success"), 4.0 / 6.0 - 1e-9);
  EXPECT_EQ(testing::columnNumber(row, "no_plan"), 0.0);
  EXPECT_EQ(testing::columnNumber(row, "unstable"), 0.0);
  EXPECT_EQ(testing::columnNumber(row, "demos_used"), 12.0);
}

}  // namespace
}  // namespace ttlab::experiments
