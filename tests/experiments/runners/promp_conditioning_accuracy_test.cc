// Tests for experiments/runners/promp_conditioning_accuracy.cc: configs/table_2_1.yaml at a
// reduced size, and the refused timing runner.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "experiments/harness/harness.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

TEST(PrompConditioningAccuracyTest, ConditioningReproducesTheJointStateAndApproachesTheTarget) {
  testing::TempDir dir;
  const RunSummary s = testing::runSourceConfig("table_2_1.yaml", dir, {"trials=20", "sweep.kd=[35, 350]"});
  ASSERT_EQ(s.rows.size(), 2u);
  for (const auto& row : s.rows) {
    // Conditioning on a joint state: the conditioned mean is that state but for the pull of the
    // sensor noise Sigma_y = (1e-3 rad)^2 against a prior spread of ~0.1 rad, a relative 1e-4 of
    // the 0.05 rad perturbation (measured: 5e-6 rad). A wrong update is off by ~0.05 rad.
    EXPECT_LT(testing::columnNumber(row, "joint_residual_rad"), 1e-4);
    // The target is 8 cm from the prior racket mean and known to 1 cm: conditioning must pull the
    // racket most of the way there (halfway would leave 4 cm).
    EXPECT_LT(testing::columnNumber(row, "task_residual_m"), 0.04);
    EXPECT_GE(testing::columnNumber(row, "gauss_newton_iterations"), 1.0);
    EXPECT_EQ(testing::columnNumber(row, "gauss_newton_converged"), 1.0);
  }
}

TEST(PrompConditioningAccuracyTest, TheTimingRunnerIsRefusedNamingItsReplacements) {
  RunOptions options;
  options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/table_2_1.yaml";
  options.overrides = {"experiment=promp_latency"};
  EXPECT_THAT([&] { resolveConfig(options); },
              ::testing::ThrowsMessage<ConfigError>(::testing::HasSubstr(
                  "experiment \"promp_latency\" was replaced: its times are build/bin/promp_bench "
                  "(BM_ConditionJointSpace, BM_ConditionTaskSpace); use experiment: "
                  "promp_conditioning_accuracy")));
}

}  // namespace
}  // namespace ttlab::experiments
