// Tests for experiments/runners/promp_parameter_convergence.cc: configs/fig_2_7.yaml at a reduced
// size.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "experiments/harness/harness.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

RunSummary runConfig(const std::string& name, const testing::TempDir& dir,
                     std::vector<std::string> overrides) {
  RunOptions options;
  options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/" + name;
  options.out_dir = dir.str();
  options.overrides = std::move(overrides);
  options.jobs = 2;
  options.progress = false;
  return runExperimentConfig(options);
}

TEST(PrompParameterConvergenceTest, ParameterErrorsShrinkWithDemonstrationsAndAreDeterministic) {
  testing::TempDir a, b;
  const std::vector<std::string> o = {"trials=2", "sweep.demos=[5, 200]",
                                      "params.samples_per_demo=30", "params.iterations=30"};
  const RunSummary first = runConfig("fig_2_7.yaml", a, o);
  const RunSummary second = runConfig("fig_2_7.yaml", b, o);
  ASSERT_EQ(first.rows.size(), 2u);
  for (const char* metric : {"mean_error", "variability_error", "correlation_error"}) {
    EXPECT_LT(testing::columnNumber(first.rows[1], metric), testing::columnNumber(first.rows[0], metric)) << metric;
    EXPECT_EQ(testing::columnNumber(first.rows[0], metric), testing::columnNumber(second.rows[0], metric)) << metric;
  }
}

}  // namespace
}  // namespace ttlab::experiments
