// Tests for experiments/runners/coffee_pouring.cc (`experiment: coffee_pouring`, thesis table
// 2.2): configs/table_2_2.yaml at a reduced size (one placement per position, 20 trials per cell)
// shows the thesis's shape, and a run repeats byte for byte.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "experiments/harness/harness.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

RunSummary runTable22(const std::string& out_dir, const std::vector<std::string>& overrides,
                      int jobs) {
  RunOptions options;
  options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/table_2_2.yaml";
  options.out_dir = out_dir;
  // The config's development seed.
  options.overrides = {"seed=11"};
  options.overrides.insert(options.overrides.end(), overrides.begin(), overrides.end());
  options.jobs = jobs;
  options.progress = false;
  return runExperimentConfig(options);
}

const ResultRow& rowWith(const RunSummary& s, const std::string& column, double value) {
  for (const ResultRow& row : s.rows) {
    if (testing::columnNumber(row, column) == value) return row;
  }
  throw std::runtime_error("no row with " + column);
}

// One demonstration generalizes poorly; six cover the area far better. Each rate is over the 10
// validation positions (one placement each), so an interval spans about +-0.3: the margin below
// is that wide. Least squares (lsm) here: in this simulation MAP's block-diagonal prior (N0 = 2KD
// + 2 pseudo-observations) outweighs ten demonstrations and drops the joint correlations that keep
// the scoop level, and MAP does worse than lsm (the thesis found MAP at least as good), so the
// thesis's MAP >= LSM claim is not asserted: see configs/table_2_2.yaml's results.
TEST(CoffeePouring, OneDemonstrationGeneralizesPoorlySixCoverTheArea) {
  testing::TempDir dir;
  const RunSummary s =
      runTable22(dir.str(), {"trials=20", "sweep={demos: [1, 6]}", "params.learning=lsm"}, 2);
  const ResultRow& one = rowWith(s, "demos", 1);
  const ResultRow& six = rowWith(s, "demos", 6);
  EXPECT_LE(testing::columnNumber(one, "validation_success"), 0.2);
  EXPECT_GE(testing::columnNumber(six, "validation_success"),
            testing::columnNumber(one, "validation_success") + 0.3);
}

TEST(CoffeePouring, SameSeedSameResults) {
  testing::TempDir a, b;
  const std::vector<std::string> small = {"trials=2", "sweep={demos: [2]}"};
  runTable22(a.str(), small, 1);
  runTable22(b.str(), small, 2);
  EXPECT_EQ(testing::slurp(a / "results.csv"), testing::slurp(b / "results.csv"));
  EXPECT_EQ(testing::slurp(a / "trials.csv"), testing::slurp(b / "trials.csv"));
  EXPECT_EQ(testing::slurp(a / "pattern.csv"), testing::slurp(b / "pattern.csv"));
}

}  // namespace
}  // namespace ttlab::experiments
