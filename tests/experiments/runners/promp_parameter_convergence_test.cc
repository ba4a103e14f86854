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

TEST(PrompParameterConvergenceTest, ParameterErrorsShrinkWithDemonstrationsAndAreDeterministic) {
  testing::TempDir a, b;
  const std::vector<std::string> o = {"trials=2", "sweep.demos=[5, 200]",
                                      "params.samples_per_demo=30", "params.iterations=30"};
  const RunSummary first = testing::runSourceConfig("fig_2_7.yaml", a, o);
  const RunSummary second = testing::runSourceConfig("fig_2_7.yaml", b, o);
  ASSERT_EQ(first.rows.size(), 2u);
  for (const char* metric : {"mean_error", "variability_error", "correlation_error"}) {
    EXPECT_LT(testing::columnNumber(first.rows[1], metric), testing::columnNumber(first.rows[0], metric)) << metric;
    EXPECT_EQ(testing::columnNumber(first.rows[0], metric), testing::columnNumber(second.rows[0], metric)) << metric;
  }
}

}  // namespace
}  // namespace ttlab::experiments
