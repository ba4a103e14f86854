// Tests for experiments/runners/ as a whole: every registered runner, at a tiny size, writes
// byte-identical results.csv, trials.csv and summary.json (its git_commit aside) for the same
// config and seed, with --jobs 1 and with --jobs 2. A runner without a tiny run below fails
// EveryRegisteredRunnerHasATinyRun by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <mutex>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "experiments/harness/experiment.h"
#include "experiments/harness/harness.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

const std::string kSource = TTLAB_TEST_SOURCE_DIR;

struct TinyRun {
  std::string runner;
  std::string config;  // under configs/
  std::vector<std::string> overrides;
  bool needs_spin_flights = false;  // params.recorded= a freshly recorded spin flight
};

// Sized to run in seconds, each still through every code path of its runner's config.
const std::vector<TinyRun>& tinyRuns() {
  static const std::vector<std::string> kForecast = {
      "trials=2", "params.train_flights=12", "params.test_flights=2", "params.samples=3",
      "params.training.max_epochs=1", "params.training.patience=1", "params.training.threads=1",
      "params.lstm.hidden_units=4", "params.tvae.hidden_units=8", "params.tvae.latent_dim=4",
      "params.tvae_training.max_epochs=1", "params.tvae_training.patience=1"};
  static const std::vector<TinyRun> runs = {
      {"coffee_pouring", "table_2_2.yaml", {"trials=2", "sweep={demos: [2]}"}},
      {"coffee_task", "coffee_task.yaml",
       {"trials=2", "sweep={policy: [promp]}", "params.demos=2"}},
      {"forecast_error_vs_horizon", "fig_4_3.yaml", kForecast},
      {"forecast_error_vs_observations", "fig_4_4.yaml", kForecast},
      {"gun_landing", "gun_landing.yaml", {"trials=3", "sweep.topspin_radps=[0, 60]"}},
      {"interval_coverage", "interval_coverage.yaml", {"trials=4", "sweep.samples=[5]"}},
      {"promp_ball_em", "fig_2_5.yaml",
       {"trials=2", "params.iterations=2", "params.train_flights=6", "params.test_flights=2"}},
      {"promp_condition_number", "fig_2_4.yaml",
       {"trials=2", "sweep.demos=[4]", "params.iterations=3", "params.min_samples=20",
        "params.max_samples=30"}},
      {"promp_conditioning_accuracy", "table_2_1.yaml", {"trials=4", "sweep.kd=[35, 70]"}},
      {"promp_parameter_convergence", "fig_2_7.yaml",
       {"trials=2", "sweep.demos=[5]", "params.samples_per_demo=20", "params.iterations=5"}},
      // Rendered vision's determinism: table_tennis_test.cc, ResultsDependOnlyOnConfigAndSeed.
      {"table_tennis", "table_2_3.yaml",
       {"trials=2", "sweep.replanning=[true]", "sweep.hit_prior=[gaussian]",
        "params.vision.mode=geometric"}},
      {"tracker_reliability", "tracker_reliability.yaml",
       {"trials=2", "sweep.detection_outlier_prob=[0.25]", "params.flights.source=physics"}},
      {"vision_agreement", "vision_agreement.yaml",
       {"trials=6", "params.frame_stride=20", "sweep.pipeline=[geometric]"},
       true},
      {"vision_consensus", "table_3_1.yaml", {"trials=4", "sweep.cameras=[4, 8]"}},
      {"vision_consensus_rendered", "table_3_1_rendered.yaml",
       {"trials=2", "sweep.cameras=[4]", "params.train_frames=2"}},
      {"vision_consensus_support", "table_3_2.yaml", {"trials=6", "sweep.cameras=[4, 8]"}},
      {"vision_racket_tracking", "fig_3_4.yaml", {"trials=2", "params.train_frames=2"}},
  };
  return runs;
}

// One spin flight recorded with `ttlab record` (configs/record_spin.yaml's gun), once per process.
const std::string& spinFlights() {
  static testing::TempDir dir;
  static std::string dataset;
  static std::once_flag once;
  std::call_once(once, [] {
    const std::string text =
        std::regex_replace(testing::slurp(kSource + "/configs/record_spin.yaml"),
                           std::regex("trajectories: [0-9]+"), "trajectories: 1");
    testing::writeText(dir / "record.yaml", text);
    const testing::CommandResult r =
        testing::runTtlab("record " + (dir / "record.yaml") + " --out " + (dir / "ds"));
    EXPECT_EQ(r.code, 0) << r.output;
    dataset = dir / "ds";
  });
  return dataset;
}

RunOptions runOptions(const TinyRun& tiny) {
  RunOptions options;
  options.config_path = kSource + "/configs/" + tiny.config;
  options.overrides = tiny.overrides;
  if (tiny.needs_spin_flights) options.overrides.push_back("params.recorded=" + spinFlights());
  return options;
}

// The run's result files as text; summary.json without its git_commit, which names the checkout
// rather than the results.
std::vector<std::string> resultFiles(const TinyRun& tiny, int jobs) {
  testing::TempDir dir;
  RunOptions options = runOptions(tiny);
  options.out_dir = dir.str();
  options.jobs = jobs;
  options.progress = false;
  runExperimentConfig(options);
  nlohmann::json summary = nlohmann::json::parse(testing::slurp(dir / "summary.json"));
  summary.erase("git_commit");
  return {testing::slurp(dir / "results.csv"), testing::slurp(dir / "trials.csv"),
          summary.dump(2)};
}

TEST(RunnerDeterminismTest, EveryRegisteredRunnerHasATinyRun) {
  for (const std::string& name : ExperimentRegistry::instance().names()) {
    // The harness tests register toy runners of their own.
    if (name.rfind("test_", 0) == 0) continue;
    const bool listed = std::any_of(tinyRuns().begin(), tinyRuns().end(),
                                    [&](const TinyRun& t) { return t.runner == name; });
    EXPECT_TRUE(listed) << "runner \"" << name << "\" has no tiny run in tinyRuns() of " << __FILE__
                        << ": add its config with overrides that make it run in seconds";
  }
}

class SameSeedTest : public ::testing::TestWithParam<TinyRun> {};

TEST_P(SameSeedTest, IdenticalResultFilesWithOneOrTwoJobs) {
  const TinyRun& tiny = GetParam();
  ASSERT_EQ(resolveConfig(runOptions(tiny)).experiment, tiny.runner) << tiny.config;
  const std::vector<std::string> one = resultFiles(tiny, 1);
  const std::vector<std::string> two = resultFiles(tiny, 2);
  const char* names[] = {"results.csv", "trials.csv", "summary.json"};
  for (std::size_t i = 0; i < one.size(); ++i) {
    // A header and at least one row: an empty file would pass the comparison trivially.
    EXPECT_GE(std::count(one[i].begin(), one[i].end(), '\n'), 2) << names[i] << ":\n" << one[i];
    EXPECT_EQ(one[i], two[i]) << names[i] << " differs between --jobs 1 and --jobs 2";
  }
}

std::string tinyRunName(const ::testing::TestParamInfo<TinyRun>& info) {
  std::string config = info.param.config.substr(0, info.param.config.find('.'));
  return info.param.runner + "_" + config;
}

INSTANTIATE_TEST_SUITE_P(AllRunners, SameSeedTest, ::testing::ValuesIn(tinyRuns()), tinyRunName);

}  // namespace
}  // namespace ttlab::experiments
