// Tests for experiments/harness/harness.h: result files, determinism across --jobs, resume after an
// interruption, and runner failures.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>

#include "experiments/harness/atomic_file.h"
#include "experiments/harness/csv.h"
#include "experiments/harness/experiment.h"
#include "experiments/harness/harness.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

using testing::slurp;
using testing::TempDir;

// A runner for these tests only: each trial sums `draws` uniform numbers; a trial index equal to
// `fail_at` throws; and once `cancel_after` trials have finished it raises the cancel flag that
// the test passed to the harness, like a Ctrl-C in the middle of a sweep.
std::atomic<bool> g_cancel{false};
std::atomic<int> g_trials_run{0};
std::atomic<int> g_cancel_after{-1};

class SumOfUniforms final : public Experiment {
 public:
  explicit SumOfUniforms(const Params& p)
      : draws_(p.integer("draws", 3, 1)), fail_at_(p.integer("fail_at", -1)),
        offset_(p.number("offset", 0.0)) {}
  std::vector<MetricSpec> metrics() const override {
    return {{"sum", MetricSpec::Kind::kMean}, {"above_half", MetricSpec::Kind::kRate}};
  }
  TrialRecord runTrial(std::int64_t trial, std::mt19937_64& rng) const override {
    if (trial == fail_at_) throw std::runtime_error("deliberate failure");
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double sum = offset_;
    for (std::int64_t i = 0; i < draws_; ++i) sum += u(rng);
    const int done = ++g_trials_run;
    if (g_cancel_after >= 0 && done >= g_cancel_after) g_cancel = true;
    return {sum, sum / static_cast<double>(draws_) > 0.5 ? 1.0 : 0.0};
  }

 private:
  std::int64_t draws_;
  std::int64_t fail_at_;
  double offset_;
};

TTLAB_REGISTER_EXPERIMENT("test_sum_of_uniforms", "Harness test runner",
                          [](const Params& p) { return std::make_unique<SumOfUniforms>(p); });

const char kConfig[] = R"(experiment: test_sum_of_uniforms
seed: 42
trials: 40
sweep:
  draws: [1, 4, 16]
  offset: [0, 10]
params:
  fail_at: -1
reference:
  source: "made up"
  rows:
    - {draws: 4, sum: 2.0}
plots:
  - {file: sum.png, x: draws, y: sum, series: offset}
)";

RunOptions options(const std::string& out, int jobs) {
  RunOptions o;
  o.config_path = "harness_test.yaml";
  o.config_text = kConfig;
  o.out_dir = out;
  o.jobs = jobs;
  o.progress = false;
  return o;
}

const std::vector<std::string> kResultFiles = {"results.csv", "trials.csv", "summary.json",
                                               "config.yaml", "REPORT.md"};

TEST(HarnessTest, WritesEveryResultFileWithSweepColumnsFirst) {
  TempDir dir;
  const RunSummary summary = runExperimentConfig(options(dir.str(), 1));
  EXPECT_EQ(summary.cells_total, 6);
  EXPECT_EQ(summary.cells_run, 6);
  EXPECT_FALSE(summary.cancelled);
  for (const std::string& f : kResultFiles) EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  const CsvTable results = readCsvFile(dir / "results.csv");
  EXPECT_EQ(results.header,
            (std::vector<std::string>{"draws", "offset", "trials", "sum", "sum_std", "sum_ci95_lo",
                                      "sum_ci95_hi", "above_half", "above_half_ci95_lo",
                                      "above_half_ci95_hi"}));
  ASSERT_EQ(results.rows.size(), 6u);
  // Sum of n uniforms has mean n/2: the 95% intervals should contain it (fails 5% of the time
  // per row for a correct harness with a random seed; the seed is fixed, so this is a regression
  // check on the statistics plumbing, not a flaky test).
  for (std::size_t r = 0; r < results.rows.size(); ++r) {
    const double draws = csvNumber(results, r, 0);
    const double offset = csvNumber(results, r, 1);
    EXPECT_LT(csvNumber(results, r, 5), offset + draws / 2);
    EXPECT_GT(csvNumber(results, r, 6), offset + draws / 2);
  }
  const CsvTable trials = readCsvFile(dir / "trials.csv");
  EXPECT_EQ(trials.rows.size(), 6u * 40u);
  const std::string report = slurp(dir / "REPORT.md");
  EXPECT_NE(report.find("| draws | offset | trials | sum | thesis sum |"), std::string::npos)
      << report;
  EXPECT_NE(slurp(dir / "config.yaml").find("git_commit"), std::string::npos);
  // No temporary files are left behind.
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir.str())) {
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  }
}

TEST(HarnessTest, ResultsAreIdenticalWhateverTheNumberOfJobs) {
  TempDir one;
  TempDir two;
  runExperimentConfig(options(one.str(), 1));
  runExperimentConfig(options(two.str(), 2));
  for (const char* f : {"results.csv", "trials.csv", "summary.json", "REPORT.md"}) {
    EXPECT_EQ(slurp(one / f), slurp(two / f)) << f;
  }
  // A different seed must change the numbers (so the comparison above is not vacuous).
  TempDir other;
  RunOptions o = options(other.str(), 2);
  o.seed = 43;
  runExperimentConfig(o);
  EXPECT_NE(slurp(one / "trials.csv"), slurp(other / "trials.csv"));
}

TEST(HarnessTest, ResumeAfterInterruptionGivesTheSameFiles) {
  TempDir full;
  runExperimentConfig(options(full.str(), 2));

  TempDir partial;
  g_cancel = false;
  g_trials_run = 0;
  g_cancel_after = 100;  // stops during the third of six cells
  RunOptions interrupted = options(partial.str(), 2);
  interrupted.cancel = &g_cancel;
  const RunSummary first = runExperimentConfig(interrupted);
  g_cancel_after = -1;
  EXPECT_TRUE(first.cancelled);
  EXPECT_FALSE(std::filesystem::exists(partial / "results.csv"));
  EXPECT_GE(first.cells_run, 2);
  EXPECT_LT(first.cells_run, 6);

  g_trials_run = 0;
  RunOptions resumed = options(partial.str(), 1);
  resumed.resume = true;
  const RunSummary second = runExperimentConfig(resumed);
  EXPECT_FALSE(second.cancelled);
  EXPECT_EQ(second.cells_resumed, first.cells_run);
  EXPECT_EQ(g_trials_run, (6 - first.cells_run) * 40);  // finished cells are not rerun
  for (const char* f : {"results.csv", "trials.csv", "summary.json", "REPORT.md"}) {
    EXPECT_EQ(slurp(full / f), slurp(partial / f)) << f;
  }
}

TEST(HarnessTest, ResumeRecomputesCellsWhoseConfigChangedOrWhoseFileIsDamaged) {
  TempDir dir;
  runExperimentConfig(options(dir.str(), 2));
  testing::writeText(dir / "cells/cell_00001.json", "{\"fingerprint\": \"trunc");
  RunOptions again = options(dir.str(), 2);
  again.resume = true;
  EXPECT_EQ(runExperimentConfig(again).cells_resumed, 5);
  again.overrides = {"trials=41"};
  EXPECT_EQ(runExperimentConfig(again).cells_resumed, 0);
}

TEST(HarnessTest, ARunnerFailureNamesTheCellAndTrial) {
  TempDir dir;
  RunOptions o = options(dir.str(), 2);
  o.overrides = {"params.fail_at=7", "sweep.offset=[0]"};
  try {
    runExperimentConfig(o);
    FAIL() << "expected a failure";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "test_sum_of_uniforms: cell 0 (draws=1, offset=0), trial 7: deliberate failure");
  }
}

}  // namespace
}  // namespace ttlab::experiments
