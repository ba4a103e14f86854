// Tests for experiments/runners/table_tennis.cc: a CI-sized run of configs/table_2_3.yaml.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <variant>

#include "experiments/harness/harness.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

TEST(PolicyTable23, CiSizedRunKeepsTheThesisOrderingAndTargets) {
  testing::TempDir dir;
  RunOptions options;
  options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/table_2_3.yaml";
  options.out_dir = dir.str();
  options.overrides = {"trials=16"};
  options.jobs = 2;
  options.progress = false;
  const RunSummary summary = runExperimentConfig(options);
  ASSERT_EQ(summary.rows.size(), 4u);
  std::map<std::string, const ResultRow*> cells;
  for (const ResultRow& row : summary.rows) {
    cells[testing::columnText(row, "replanning") + "/" + testing::columnText(row, "hit_prior")] = &row;
    EXPECT_EQ(testing::columnNumber(row, "trials"), 16.0);
    // Rates are rates, with their Wilson intervals around them.
    for (const char* m : {"hit_rate", "success_rate", "dangerous"}) {
      EXPECT_LE(testing::columnNumber(row, std::string(m) + "_ci95_lo"), testing::columnNumber(row, m));
      EXPECT_GE(testing::columnNumber(row, std::string(m) + "_ci95_hi"), testing::columnNumber(row, m));
    }
    // Executed dangerous trajectories are rare (measured: 0 in 2000 trials at 500 per cell).
    EXPECT_LE(testing::columnNumber(row, "dangerous"), 2.0 / 16.0);
    // Issue #3: no double hit in any stroke (the judge counts every racket contact).
    EXPECT_EQ(testing::columnNumber(row, "double_hits"), 0.0);
  }
  ASSERT_EQ(cells.size(), 4u) << "cells are named replanning/hit_prior";
  const ResultRow& best = *cells.at("true/gaussian");
  const ResultRow& worst = *cells.at("false/uniform");
  // Thesis target for the best cell: hit >= 95%, within the run's 95% interval.
  EXPECT_GE(testing::columnNumber(best, "hit_rate_ci95_hi"), 0.95);
  for (const char* prior : {"uniform", "gaussian"}) {
    // Re-planning raises the hit rate (thesis: +20 points): not lower than without it.
    EXPECT_GE(testing::columnNumber(*cells.at(std::string("true/") + prior), "hit_rate"),
              testing::columnNumber(*cells.at(std::string("false/") + prior), "hit_rate"))
        << prior;
  }
  // The thesis's worst cell (no re-planning, uniform prior) is below its best.
  EXPECT_LT(testing::columnNumber(worst, "hit_rate"), testing::columnNumber(best, "hit_rate_ci95_hi"));
  EXPECT_LT(testing::columnNumber(worst, "hit_rate_ci95_lo"), testing::columnNumber(best, "hit_rate"));
  // Thesis target for the best cell: success >= 70%, within the run's 95% interval.
  EXPECT_GE(testing::columnNumber(best, "success_rate_ci95_hi"), 0.70);
  // The Gaussian prior raises the success rate with re-planning (thesis: 9.1% -> 67.7%): the
  // best cell is not below the uniform-prior cell beyond their intervals.
  const ResultRow& uniform = *cells.at("true/uniform");
  EXPECT_GE(testing::columnNumber(best, "success_rate_ci95_hi"), testing::columnNumber(uniform, "success_rate"));
}

TEST(PolicyTable23, ResultsDependOnlyOnConfigAndSeed) {
  // No wall-clock quantity may reach the results: the same config and seed give byte-identical
  // results.csv and trials.csv, whatever the number of worker threads.
  std::string files[2];
  for (int run = 0; run < 2; ++run) {
    testing::TempDir dir;
    RunOptions options;
    options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/table_2_3.yaml";
    options.out_dir = dir.str();
    options.overrides = {"trials=3", "sweep.replanning=[true]", "sweep.hit_prior=[gaussian]"};
    options.jobs = run + 1;
    options.progress = false;
    runExperimentConfig(options);
    files[run] = testing::slurp(dir / "results.csv") + testing::slurp(dir / "trials.csv");
  }
  EXPECT_FALSE(files[0].empty());
  EXPECT_EQ(files[0], files[1]);
}

}  // namespace
}  // namespace ttlab::experiments
