// Tests for experiments/runners/promp_condition_number.cc: configs/fig_2_4.yaml at a reduced size.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "experiments/harness/harness.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

TEST(PrompConditionNumberTest, ConditionNumberFavoursMapWithFewDemonstrations) {
  testing::TempDir dir;
  const RunSummary s = testing::runSourceConfig(
      "fig_2_4.yaml", dir,
      {"trials=1", "sweep.demos=[10]", "params.iterations=20", "params.min_samples=50",
       "params.max_samples=60"});
  ASSERT_EQ(s.rows.size(), 3u);  // map, mle, lsm
  double map = 0, mle = 0;
  for (const auto& row : s.rows) {
    const std::string method = testing::columnText(row, "method");
    if (method == "map") map = testing::columnNumber(row, "cond_number");
    if (method == "mle") mle = testing::columnNumber(row, "cond_number");
    // 10 demonstrations < KD = 35: the least-squares covariance is singular (empty = infinite).
    if (method == "lsm") {
      EXPECT_TRUE(std::isnan(testing::columnNumber(row, "cond_number")));
    }
  }
  EXPECT_GT(map, 1.0);
  EXPECT_GT(mle, 10.0 * map);
}

}  // namespace
}  // namespace ttlab::experiments
