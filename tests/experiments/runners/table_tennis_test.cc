// Tests for experiments/runners/table_tennis.cc: a CI-sized run of configs/table_2_3.yaml.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <variant>

#include "experiments/harness/harness.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

// 40 trials per cell of the default config (rendered vision), sized from the cells' measured rates
// (experiments/results/table_2_3: seed 23, 500 trials per cell): hit 0.60 / 0.90 / 1.00 / 1.00 and
// success 0.12 / 0.82 / 0.53 / 0.87 for no re-planning uniform / gaussian, re-planning uniform /
// gaussian (0 dangerous in 2000). At these rates the point-estimate checks below fail by chance
// with probability under 0.3% in all (union bound over the checks, exact binomials): the best
// cell's success >= 0.70 (binomial(40, 0.87) <= 27: 0.12%), re-planning not lowering the Gaussian
// cell's hit rate (0.12%), the Gaussian prior's success gain with re-planning (0.04%), the best
// cell's hit >= 0.95 (3 misses in 40 at the miss rate 0.002: 0.007%); the rest are further from
// chance. Re-planning's hit gain with the Gaussian prior (1.00 vs 0.90) is checked pooled over both
// priors rather than strictly per prior. A real regression (a cell losing its ordering, the best
// cell falling below its targets, any dangerous stroke) fails these.
TEST(PolicyTable23, CiSizedRunKeepsTheThesisOrderingAndTargets) {
  testing::TempDir dir;
  RunOptions options;
  options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/table_2_3.yaml";
  options.out_dir = dir.str();
  options.overrides = {"trials=40"};
  options.jobs = 2;
  options.progress = false;
  const RunSummary summary = runExperimentConfig(options);
  ASSERT_EQ(summary.rows.size(), 4u);
  std::map<std::string, const ResultRow*> cells;
  for (const ResultRow& row : summary.rows) {
    const std::string name = testing::columnText(row, "replanning") + "/" + testing::columnText(row, "hit_prior");
    cells[name] = &row;
    EXPECT_EQ(testing::columnNumber(row, "trials"), 40.0);
    EXPECT_EQ(testing::columnText(row, "vision_mode"), "rendered");  // the default, through the cameras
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
