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

// The thesis's shape (table 2.2): one demonstration generalizes poorly; five cover the area; MAP
// is at least as good as least squares. Each rate is over the 10 validation positions (one
// placement each), so a rate's 95% interval spans about +-0.3; the bounds leave two failures of
// ten for "covers" and compare MAP with least squares with no margin, as the thesis claims.
TEST(CoffeePouring, OneDemonstrationGeneralizesPoorlyFiveCoverTheAreaMapAtLeastLsm) {
  testing::TempDir dir;
  const RunSummary s =
      runTable22(dir.str(), {"trials=20", "sweep={demos: [1, 5], learning: [map, lsm]}"}, 2);
  auto validation = [&](double demos, const std::string& learning) {
    for (const ResultRow& row : s.rows) {
      if (testing::columnNumber(row, "demos") == demos &&
          testing::columnText(row, "learning") == learning) {
        return testing::columnNumber(row, "validation_success");
      }
    }
    throw std::runtime_error("no row for demos " + std::to_string(demos) + ", " + learning);
  };
  EXPECT_LE(validation(1, "map"), 0.2);
  EXPECT_GE(validation(5, "map"), 0.8);
  EXPECT_GE(validation(5, "map"), validation(5, "lsm"));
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
