// Tests for experiments/runners/gun_landing.cc (`experiment: gun_landing`).
#include <gtest/gtest.h>

#include <string>
#include <variant>

#include "experiments/harness/harness.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

RunSummary runGunLanding(const std::string& out_dir, int jobs) {
  RunOptions options;
  options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/gun_landing.yaml";
  options.out_dir = out_dir;
  options.overrides = {"trials=12", "sweep.topspin_radps=[0, 60]"};
  options.jobs = jobs;
  options.progress = false;
  return runExperimentConfig(options);
}

TEST(GunLanding, DefaultGunServesTheRobotsHalfAndIsDeterministic) {
  testing::TempDir a, b;
  const RunSummary first = runGunLanding(a.str(), 1);
  const RunSummary second = runGunLanding(b.str(), 2);
  ASSERT_EQ(first.rows.size(), 2u);
  for (const ResultRow& row : first.rows) {
    // Every default launch lands on the served half (also shown for 200 draws in ball_gun_test).
    EXPECT_EQ(testing::columnNumber(row, "landed_rate"), 1.0);
    EXPECT_EQ(testing::columnNumber(row, "net_rate"), 0.0);
    EXPECT_LT(testing::columnNumber(row, "first_bounce_y_m"), -0.3);
  }
  // Same seed, any number of jobs: the same results file.
  EXPECT_EQ(testing::slurp(a / "results.csv"), testing::slurp(b / "results.csv"));
}

}  // namespace
}  // namespace ttlab::experiments
