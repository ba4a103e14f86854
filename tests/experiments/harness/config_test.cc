// Tests for experiments/harness/config_tree.h, experiments/harness/params.h and the validation in
// experiments/harness/harness.h (resolveConfig): exact error texts, sweeps and --set overrides.
#include <gtest/gtest.h>

#include "experiments/harness/config_tree.h"
#include "experiments/harness/harness.h"
#include "experiments/harness/params.h"

namespace ttlab::experiments {
namespace {

const char kGood[] = R"(experiment: interval_coverage
seed: 3
trials: 10
sweep:
  distribution: [normal, exponential]
  samples: [5, 20, 100]
params:
  mean: 2.0
  sd: 1.0
)";

ResolvedConfig resolve(const std::string& text, std::vector<std::string> overrides = {}) {
  RunOptions options;
  options.config_path = "configs/x.yaml";
  options.config_text = text;
  options.overrides = std::move(overrides);
  return resolveConfig(options);
}

std::string errorOf(const std::string& text, std::vector<std::string> overrides = {}) {
  try {
    resolve(text, std::move(overrides));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ConfigTest, SweepIsCartesianProductInFileOrder) {
  const ResolvedConfig config = resolve(kGood);
  ASSERT_EQ(config.cells.size(), 6u);
  EXPECT_EQ(config.sweep_keys, (std::vector<std::string>{"distribution", "samples"}));
  // The first key varies slowest.
  EXPECT_EQ(config.cells[0].sweep_values[0].second.text(), "normal");
  EXPECT_EQ(config.cells[0].sweep_values[1].second.text(), "5");
  EXPECT_EQ(config.cells[2].sweep_values[1].second.text(), "100");
  EXPECT_EQ(config.cells[3].sweep_values[0].second.text(), "exponential");
  EXPECT_EQ(config.cells[3].sweep_values[1].second.text(), "5");
  // Sweep values land in each cell's params; the rest of params is kept.
  EXPECT_EQ(config.cells[4].params.at("samples")->text(), "20");
  EXPECT_EQ(config.cells[4].params.at("mean")->text(), "2.0");
  EXPECT_EQ(config.seed, 3u);
  EXPECT_EQ(config.trials, 10);
}

TEST(ConfigTest, SetOverridesScalarsListsAndNestedKeys) {
  const ResolvedConfig config =
      resolve(kGood, {"trials=7", "params.sd=0.5", "sweep.samples=[9]", "seed=11"});
  EXPECT_EQ(config.trials, 7);
  EXPECT_EQ(config.seed, 11u);
  ASSERT_EQ(config.cells.size(), 2u);
  EXPECT_EQ(config.cells[1].params.at("samples")->text(), "9");
  EXPECT_EQ(config.cells[1].params.at("sd")->text(), "0.5");
}

TEST(ConfigTest, WrongTypeNamesFileLineColumnKeyAndExpectedForm) {
  EXPECT_EQ(errorOf("experiment: interval_coverage\nparams:\n  samples: abc\n"),
            "configs/x.yaml:3:12: params.samples: expected an integer in [2, 1000000], got \"abc\"");
  EXPECT_EQ(errorOf("experiment: interval_coverage\nparams:\n    sd: -1\n"),
            "configs/x.yaml:3:9: params.sd: expected a number >= 0, got \"-1\"");
  EXPECT_EQ(errorOf("experiment: interval_coverage\nparams:\n  sd: \"1\"\n"),
            "configs/x.yaml:3:7: params.sd: expected a number >= 0, got \"1\"");
  EXPECT_EQ(errorOf("experiment: interval_coverage\ntrials: 0\n"),
            "configs/x.yaml:2:9: trials: expected an integer in [1, 100000000], got \"0\"");
  EXPECT_EQ(errorOf("experiment: interval_coverage\nparams:\n  distribution: cauchy\n"),
            "configs/x.yaml:3:17: params.distribution: expected one of normal, exponential or "
            "bernoulli, got \"cauchy\"");
}

TEST(ConfigTest, UnknownKeysAreErrorsListingTheKnownOnes) {
  EXPECT_EQ(errorOf("experiment: interval_coverage\nparams:\n  smaples: 5\n"),
            "configs/x.yaml:3:3: params.smaples: unknown key (known here: distribution, samples, "
            "mean, sd, probability)");
  EXPECT_EQ(errorOf("experiment: interval_coverage\ntrails: 5\n"),
            "configs/x.yaml:2:1: trails: unknown key (known here: experiment, description, seed, "
            "trials, provenance, reference, plots, params, sweep)");
  // A sweep key the runner never reads is just as unknown.
  EXPECT_EQ(errorOf("experiment: interval_coverage\nsweep:\n  nosuch: [1, 2]\n"),
            "configs/x.yaml:3:12: params.nosuch: unknown key (known here: distribution, samples, "
            "mean, sd, probability)");
}

// Keys may themselves contain dots; an unknown one is reported from what the unread-key search
// recorded, never looked up again as a dotted path (which found nothing and crashed).
TEST(ConfigTest, UnknownKeysContainingDotsAreReportedWhereTheyAre) {
  EXPECT_EQ(errorOf("experiment: interval_coverage\na.b: 5\n"),
            "configs/x.yaml:2:1: a.b: unknown key (known here: experiment, description, seed, "
            "trials, provenance, reference, plots, params, sweep)");
  EXPECT_EQ(errorOf("experiment: interval_coverage\nparams:\n  mean.x: 5\n"),
            "configs/x.yaml:3:3: params.mean.x: unknown key (known here: distribution, samples, "
            "mean, sd, probability)");
  EXPECT_EQ(errorOf("experiment: interval_coverage\nreference:\n  .: 1\n"),
            "configs/x.yaml:3:3: reference..: unknown key (known here: source, match, rows, "
            "notes)");
  EXPECT_EQ(errorOf("experiment: interval_coverage\nplots:\n  - {file: a.png, x: s, y: m, "
                    "t.itle: q}\n"),
            "configs/x.yaml:3:31: plots[0].t.itle: unknown key (known here: file, x, y, series, "
            "title, xlabel, ylabel, logx, logy, errorbars, reference, style)");
}

TEST(ConfigTreeTest, UnreadKeysCarryTheirLocationAndTheirMapsKnownKeys) {
  const ConfigValue root = parseYaml("m:\n  used: 1\n  \"a.b\": 2\n", "t.yaml");
  root.markRead("m");
  root.find("m")->markRead("used");
  const std::vector<UnreadKey> unread = root.unreadKeys();
  ASSERT_EQ(unread.size(), 1u);
  EXPECT_EQ(unread[0].path, "m.a.b");
  EXPECT_EQ(unread[0].where.str(), "t.yaml:3:3");
  EXPECT_EQ(unread[0].known, std::vector<std::string>{"used"});
}

TEST(ConfigTest, StructuralErrors) {
  const std::string unknown = errorOf("experiment: nosuch\n");
  EXPECT_EQ(unknown.rfind("configs/x.yaml:1:13: experiment: unknown experiment \"nosuch\" "
                          "(expected one of ", 0),
            0u)
      << unknown;
  EXPECT_NE(unknown.find("interval_coverage"), std::string::npos) << unknown;
  EXPECT_EQ(errorOf("experiment: interval_coverage\nsweep:\n  samples: []\n"),
            "configs/x.yaml:3:12: sweep.samples: empty sweep list (expected at least one value)");
  EXPECT_EQ(errorOf("experiment: interval_coverage\nsweep:\n  samples: 5\n"),
            "configs/x.yaml:3:12: sweep.samples: expected a list of values, got \"5\"");
  EXPECT_EQ(errorOf("seed: 1\n"),
            "configs/x.yaml:1:1: experiment: missing required key (expected a string)");
  EXPECT_EQ(errorOf(""), "configs/x.yaml: empty config (expected a map)");
  EXPECT_EQ(errorOf("experiment: interval_coverage\nseed: 1\nseed: 2\n"),
            "configs/x.yaml:3:1: seed: duplicate key");
  const std::string yaml_error = errorOf("experiment: [interval_coverage\n");
  EXPECT_EQ(yaml_error.rfind("configs/x.yaml:", 0), 0u) << yaml_error;
  EXPECT_NE(yaml_error.find("invalid YAML"), std::string::npos) << yaml_error;
}

TEST(ConfigTest, OverrideErrorsNameTheAssignment) {
  EXPECT_EQ(errorOf(kGood, {"params.sd=abc"}),
            "--set params.sd=abc: params.sd: expected a number >= 0, got \"abc\"");
  EXPECT_EQ(errorOf(kGood, {"params.sd"}), "--set params.sd: expected key.path=value");
  EXPECT_EQ(errorOf(kGood, {"trials.x=1"}),
            "--set trials.x=1: trials: cannot set a key below a value that is not a map");
}

TEST(ConfigTest, SetAddressesOneSweepEntryWhoseKeyIsAParamsPath) {
  const ResolvedConfig replaced = resolve(kGood, {"sweep.samples=[7]"});
  EXPECT_EQ(replaced.sweep_keys, (std::vector<std::string>{"distribution", "samples"}));
  EXPECT_EQ(replaced.cells.size(), 2u);
  const ResolvedConfig added = resolve(kGood, {"sweep.sd=[0.5, 1, 2]"});
  EXPECT_EQ(added.sweep_keys, (std::vector<std::string>{"distribution", "samples", "sd"}));
  EXPECT_EQ(added.cells.size(), 2u * 3u * 3u);
  // The shipped config whose sweep key is a path: the entry is replaced, not nested below it.
  RunOptions options;
  options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/latency_sweep.yaml";
  options.overrides = {"sweep.vision.latency_s=[0,0.01]", "sweep.planning_time_s=[0,0.005,0.01]"};
  const ResolvedConfig latency = resolveConfig(options);
  EXPECT_EQ(latency.sweep_keys, (std::vector<std::string>{"vision.latency_s", "planning_time_s"}));
  EXPECT_EQ(latency.cells.size(), 2u * 3u);
  EXPECT_EQ(errorOf(kGood, {"sweep.=[1]"}), "--set sweep.=[1]: sweep.: expected sweep.<params key>=[values]");
  EXPECT_EQ(errorOf("experiment: interval_coverage\nsweep: 3\n", {"sweep.samples=[1]"}),
            "--set sweep.samples=[1]: sweep.samples: cannot set a sweep entry: sweep is not a map");
}

TEST(ConfigTest, ARenamedExperimentIsRefusedAtItsExperimentKey) {
  EXPECT_EQ(errorOf("seed: 1\nexperiment: fig_4_3\n"),
            "configs/x.yaml:2:13: experiment: experiment \"fig_4_3\" was renamed: use experiment: "
            "forecast_error_vs_horizon");
}

TEST(ConfigTest, PlotAndReferenceBlocksAreValidated) {
  EXPECT_EQ(errorOf("experiment: interval_coverage\nplots:\n  - {file: a.svg, x: samples, y: covered}\n"),
            "configs/x.yaml:3:12: plots[0].file: expected a file name ending in .png, got \"a.svg\"");
  EXPECT_EQ(errorOf("experiment: interval_coverage\nreference:\n  sourse: x\n"),
            "configs/x.yaml:3:3: reference.sourse: unknown key (known here: source, match, rows, "
            "notes)");
}

TEST(ParamsTest, NumbersRejectNonFiniteAndHexAndAcceptLists) {
  const ConfigValue root = parseYaml("a: nan\nb: 0x10\nc: [1, 2.5]\nd: 3\ne: .inf\n", "p.yaml");
  Params p(root, "params");
  EXPECT_THROW(p.number("a"), ConfigError);
  EXPECT_THROW(p.number("b"), ConfigError);
  EXPECT_THROW(p.number("e"), ConfigError);
  EXPECT_EQ(p.numbers("c"), (std::vector<double>{1.0, 2.5}));
  EXPECT_EQ(p.numbers("d"), (std::vector<double>{3.0}));
  EXPECT_EQ(p.number("missing", 4.5), 4.5);
  EXPECT_EQ(p.section("absent").number("x", 1.0), 1.0);
}

TEST(ConfigTreeTest, YamlRoundTripKeepsQuotingAndOrder) {
  const ConfigValue root = parseYaml("b: \"4\"\na: [1, 2]\nm: {x: 1}\n", "t.yaml");
  const ConfigValue again = parseYaml(root.toYaml(), "t2.yaml");
  ASSERT_EQ(again.entries().size(), 3u);
  EXPECT_EQ(again.entries()[0].first, "b");
  EXPECT_TRUE(again.at("b")->quoted());
  EXPECT_FALSE(again.at("a")->items()[0].quoted());
  EXPECT_EQ(again.at("m.x")->text(), "1");
}

}  // namespace
}  // namespace ttlab::experiments
