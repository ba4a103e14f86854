// Tests for experiments/runners/table_tennis.cc: a CI-sized run of configs/table_2_3.yaml.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <variant>

#include "experiments/harness/harness.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

// 32 trials per cell, sized from the cells' measured rates (configs/table_2_3.yaml, seed 23, 100
// trials per cell with the default latencies and whole-motion judging): hit 0.61 / 0.92 / 1.00 /
// 1.00 and success 0.23 / 0.75 / 0.51 / 0.89 for no re-planning uniform / gaussian, re-planning
// uniform / gaussian (0 dangerous in 400). At these rates the point-estimate checks below fail by
// chance with probability under 1% in all: the best cell's hit >= 0.95 (two misses in 32 at the
// 500-trial miss rate 0.002: 0.2%), re-planning not lowering the Gaussian cell's hit rate (all 32
// no-re-planning balls hit, 0.92^32 = 7%, and a re-planning miss, 6%: 0.4%), the best cell's
// success >= 0.70 (binomial(32, 0.89) <= 22: 0.03%), the Gaussian prior's success gain with
// re-planning (gap 0.38, sd of the difference 0.10: 0.02%); the rest are further from chance.
// Re-planning's hit gain with the Gaussian prior is too small to be checked strictly at this size
// (1.00 vs 0.92 needs ~64 trials per cell for a 0.5% false alarm); it is checked pooled over both
// priors instead. A real regression (a cell losing its ordering, the best cell falling below its
// targets, any dangerous stroke) fails these.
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
  EXPECT_GT(rate("true/uniform", "hit_rate"), rate("false/uniform", "hit_rate"));
  EXPECT_GE(rate("true/gaussian", "hit_rate"), rate("false/gaussian", "hit_rate"));
  EXPECT_GT(rate("true/uniform", "hit_rate") + rate("true/gaussian", "hit_rate"),
            rate("false/uniform", "hit_rate") + rate("false/gaussian", "hit_rate"));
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
