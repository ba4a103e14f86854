// Tests for experiments/runners/promp_ball_em.cc: configs/fig_2_5.yaml at a reduced size.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "experiments/harness/harness.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

TEST(PrompBallEmTest, BallEmReportsLikelihoodCurvesAndErrors) {
  testing::TempDir dir;
  const RunSummary s = testing::runSourceConfig(
      "fig_2_5.yaml", dir,
      {"trials=1", "params.iterations=3", "params.train_flights=12", "params.test_flights=3"});
  ASSERT_EQ(s.rows.size(), 8u);  // 2 methods x iterations 0..3
  for (const auto& row : s.rows) {
    EXPECT_TRUE(std::isfinite(testing::columnNumber(row, "log_likelihood")));
    EXPECT_TRUE(std::isfinite(testing::columnNumber(row, "prediction_error_cm")));
  }
  // Algorithm 1 starts from the same data and initial values as Algorithm 2 and improves the
  // likelihood.
  EXPECT_EQ(testing::columnText(s.rows[0], "method"), "map");
  EXPECT_GT(testing::columnNumber(s.rows[3], "log_likelihood"), testing::columnNumber(s.rows[0], "log_likelihood"));
  EXPECT_DOUBLE_EQ(testing::columnNumber(s.rows[0], "log_likelihood"), testing::columnNumber(s.rows[4], "log_likelihood"));
}

}  // namespace
}  // namespace ttlab::experiments
