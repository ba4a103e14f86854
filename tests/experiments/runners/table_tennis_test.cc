// Tests for experiments/runners/table_tennis.cc: a CI-sized run of configs/table_2_3.yaml.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <variant>

#include "experiments/harness/harness.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

// 32 trials per cell, sized from the cells' measured rates (configs/table_2_3.yaml at 500 resp.
// 100 trials per cell with the default latencies and whole-motion judging; README): hit
// 0.58 / 0.85 / 1.00 / 1.00 and success 0.18 / 0.67 / 0.56 / 0.87 for no re-planning uniform /
// gaussian, re-planning uniform / gaussian. The point-estimate checks below then fail by chance
// with probability about 1% in all: re-planning's hit gain with the Gaussian prior (a run fails
// if all 32 no-re-planning balls are hit, 0.85^32 = 0.6%), the best cell's success >= 0.70
// (binomial(32, 0.87) < 22.4: 0.3%), the Gaussian prior's success gain with re-planning (gap
// 0.31, sd of the difference 0.106: 0.2%); the rest are further from chance. A real regression
// (a cell losing its ordering or the best cell falling below its targets) fails them.
TEST(PolicyTable23, CiSizedRunKeepsTheThesisOrderingAndTargets) {
  testing::TempDir dir;
  RunOptions options;
  options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/table_2_3.yaml";
  options.out_dir = dir.str();
  options.overrides = {"trials=32"};
  options.jobs = 2;
  options.progress = false;
  const RunSummary summary = runExperimentConfig(options);
  ASSERT_EQ(summary.rows.size(), 4u);
  std::map<std::string, const ResultRow*> cells;
  for (const ResultRow& row : summary.rows) {
    const std::string name = testing::columnText(row, "replanning") + "/" + testing::columnText(row, "hit_prior");
    cells[name] = &row;
    EXPECT_EQ(testing::columnNumber(row, "trials"), 32.0);
    // The claim, exactly: no executed stroke is dangerous anywhere in its motion (return
    // included), no trial timed out with the arm still moving, no double hit (issue #3).
    EXPECT_EQ(testing::columnNumber(row, "dangerous"), 0.0) << name;
    EXPECT_EQ(testing::columnNumber(row, "timed_out"), 0.0) << name;
    EXPECT_EQ(testing::columnNumber(row, "double_hits"), 0.0) << name;
    // Judging outlived every stroke: the mean judged time is past the mean stroke end.
    EXPECT_GT(testing::columnNumber(row, "judged_until_s"), testing::columnNumber(row, "stroke_end_s")) << name;
  }
  ASSERT_EQ(cells.size(), 4u) << "cells are named replanning/hit_prior";
  auto rate = [&](const std::string& cell, const char* metric) {
    return testing::columnNumber(*cells.at(cell), metric);
  };
  // The issue-7 targets for the best cell, as point estimates.
  EXPECT_GE(rate("true/gaussian", "hit_rate"), 0.95);
  EXPECT_GE(rate("true/gaussian", "success_rate"), 0.70);
  // The thesis's orderings: re-planning raises the hit rate (with either prior), the Gaussian
  // prior the success rate (with or without re-planning), and the best cell beats the worst.
  for (const char* prior : {"uniform", "gaussian"}) {
    EXPECT_GT(rate(std::string("true/") + prior, "hit_rate"), rate(std::string("false/") + prior, "hit_rate")) << prior;
  }
  for (const char* replanning : {"false", "true"}) {
    EXPECT_GT(rate(std::string(replanning) + "/gaussian", "success_rate"),
              rate(std::string(replanning) + "/uniform", "success_rate"))
        << replanning;
  }
  EXPECT_GT(rate("true/gaussian", "success_rate"), rate("false/uniform", "success_rate"));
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
