// Tests for experiments/lab/policy_forecasters.h: a CI-sized run of configs/ball_models.yaml (the
// learned ball models in the table-tennis runner) at the gun setting they are trained on.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <variant>

#include "experiments/harness/harness.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

TEST(PolicyBallModels, LearnedBallModelsDriveTheBestPolicy) {
  const std::string path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/ball_models.yaml";
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string config = buffer.str();
  // Only the trained gun setting (the sweep key has a dot, so it cannot be --set).
  const std::string sweep = "gun.muzzle_x_m: [0.0, 0.3]";
  const auto at = config.find(sweep);
  ASSERT_NE(at, std::string::npos) << "configs/ball_models.yaml no longer sweeps " << sweep;
  config.replace(at, sweep.size(), "gun.muzzle_x_m: [0.0]");
  testing::TempDir dir;
  RunOptions options;
  options.config_path = path;
  options.config_text = config;
  options.out_dir = dir.str();
  // CI size: 60 recorded flights, a small TVAE trained for a few epochs.
  options.overrides = {"trials=12",
                       "sweep.forecaster=[promp, tvae]",
                       "params.ball_model.flights=60",
                       "params.ball_model.promp.flights=60",
                       "params.ball_model.tvae.hidden_units=32",
                       "params.ball_model.tvae.latent_dim=8",
                       "params.ball_model.training.max_epochs=3"};
  options.jobs = 2;
  options.progress = false;
  const RunSummary summary = runExperimentConfig(options);
  ASSERT_EQ(summary.rows.size(), 2u);
  std::map<std::string, const ResultRow*> cells;
  for (const ResultRow& row : summary.rows) cells[testing::columnText(row, "forecaster")] = &row;
  ASSERT_EQ(cells.count("promp"), 1u);
  ASSERT_EQ(cells.count("tvae"), 1u);
  const ResultRow& promp = *cells.at("promp");
  // The ball ProMP on its own gun: at least 9 of 12 hit (measured 8/8 and 12/12 at this size;
  // fails if the time alignment, the span or the conditioning break: the policy then refuses or
  // misses every ball).
  EXPECT_GE(testing::columnNumber(promp, "hit_rate"), 0.75);
  EXPECT_EQ(testing::columnNumber(promp, "dangerous"), 0.0);
  // The CI-sized TVAE (3 epochs) is far too small to hit reliably, and how many of 12 balls its
  // plans clear the likelihood threshold for is noise (measured 8/12 to 11/12 refused with
  // vision latency 0 or 8 ms and planning time 0 or 2 ms). What is checked is that its forecasts
  // reach the policy at all (lattice interpolation, horizon): the policy moves for some ball,
  // instead of refusing every one, as it did while the grid left the TVAE's horizon.
  EXPECT_LT(testing::columnNumber(*cells.at("tvae"), "refused"), 1.0);
  // Every ball the policy did not move for has exactly one reason (threshold, keep-out, no plan,
  // t0 never came): the reasons' rates add up to the refusal rate (12 trials: exact in binary up to
  // round-off, 1e-9).
  for (const auto& [name, row] : cells) {
    EXPECT_NEAR(testing::columnNumber(*row, "refused_threshold") +
                    testing::columnNumber(*row, "refused_keep_out") +
                    testing::columnNumber(*row, "refused_no_plan") +
                    testing::columnNumber(*row, "refused_waiting"),
                testing::columnNumber(*row, "refused"), 1e-9)
        << name;
  }
}

}  // namespace
}  // namespace ttlab::experiments
