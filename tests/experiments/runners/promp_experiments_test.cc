// Tests for experiments/runners/promp_experiments.cc: the thesis chapter 2 runners through their configs,
// with reduced trials and sweeps.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <variant>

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

TEST(PrompExperimentsTest, ConditioningReproducesTheJointStateAndApproachesTheTarget) {
  testing::TempDir dir;
  const RunSummary s = runConfig("table_2_1.yaml", dir, {"trials=20", "sweep.kd=[35, 350]"});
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

TEST(PrompExperimentsTest, TheTimingRunnerIsRefusedNamingItsReplacements) {
  RunOptions options;
  options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/table_2_1.yaml";
  options.overrides = {"experiment=promp_latency"};
  EXPECT_THAT([&] { resolveConfig(options); },
              ::testing::ThrowsMessage<ConfigError>(::testing::HasSubstr(
                  "experiment \"promp_latency\" was replaced: its times are build/bin/promp_bench "
                  "(BM_ConditionJointSpace, BM_ConditionTaskSpace); use experiment: "
                  "promp_conditioning_accuracy")));
}

TEST(PrompExperimentsTest, ConditionNumberFavoursMapWithFewDemonstrations) {
  testing::TempDir dir;
  const RunSummary s = runConfig(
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

TEST(PrompExperimentsTest, BallEmReportsLikelihoodCurvesAndErrors) {
  testing::TempDir dir;
  const RunSummary s = runConfig(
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

TEST(PrompExperimentsTest, ParameterErrorsShrinkWithDemonstrationsAndAreDeterministic) {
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
