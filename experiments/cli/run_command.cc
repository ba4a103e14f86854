// `ttlab run`, `ttlab merge` and `ttlab validate`: configs through the experiment harness.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>

#include "default_config.h"
#include "experiments/cli/interrupt.h"
#include "experiments/cli/subcommand.h"
#include "experiments/harness/atomic_file.h"
#include "experiments/harness/cancel.h"
#include "experiments/harness/experiment.h"
#include "experiments/harness/harness.h"
#include "experiments/harness/provenance.h"
#include "experiments/harness/shard.h"

namespace ttlab::experiments {
namespace {

struct RunArgs {
  std::string config;
  std::string out;
  std::vector<std::string> overrides;
  int jobs = 1;
  std::int64_t seed = -1;
  bool resume = false;
  bool quiet = false;
  std::string shard;  // "I/N" or empty
};

RunOptions toOptions(const RunArgs& args) {
  RunOptions options;
  if (args.config.empty()) {
    options.config_path = kDefaultConfigName;
    options.config_text = kDefaultConfigText;
  } else {
    options.config_path = args.config;
  }
  options.out_dir = args.out;
  options.overrides = args.overrides;
  options.jobs = args.jobs;
  if (args.seed >= 0) options.seed = static_cast<std::uint64_t>(args.seed);
  options.resume = args.resume;
  options.progress = !args.quiet;
  if (!args.shard.empty()) options.shard = parseShardSpec(args.shard);
  return options;
}

// llvmpipe (OSMesa) gives every GL context rasterizer threads, one per core by default, read from
// LP_NUM_THREADS when the first context is made. Once the run's own workers fill the cores those
// threads only contend: at --jobs 2 on 2 cores, rendered table tennis took 14% less wall time and
// 6% less CPU without them, with identical results. A value the user set is kept.
void rasterizeInWorkersIfTheyFillTheCores(int jobs) {
  if (jobs < static_cast<int>(std::thread::hardware_concurrency())) return;
  ::setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);
}

// CLI11 check of --shard: "" if valid, else the message.
std::string checkShard(const std::string& text) {
  return parseShardSpec(text) ? "" : "expected I/N with 0 <= I < N <= 100000, got " + text;
}

int reportRun(const RunArgs& args, const RunSummary& summary) {
  if (summary.cancelled) {
    std::fprintf(stderr,
                 "ttlab: interrupted: %d of %d %s finished and kept in %s; rerun with --resume "
                 "to continue\n",
                 summary.cells_resumed + summary.cells_run, summary.cells_total,
                 args.shard.empty() ? "cells" : "pieces", summary.out_dir.c_str());
    return interruptedExitCode();
  }
  if (!args.shard.empty()) {
    if (!args.quiet) {
      std::printf(
          "Shard %s in %s/shards (%d pieces: %d run, %d resumed); `ttlab merge %s` when "
          "all shards are done\n",
          args.shard.c_str(), summary.out_dir.c_str(), summary.cells_total, summary.cells_run,
          summary.cells_resumed, summary.out_dir.c_str());
    }
    return 0;
  }
  if (!args.quiet) {
    std::printf("%s", readFile(summary.out_dir + "/REPORT.md").c_str());
    std::printf("\nResults in %s (%d cells: %d run, %d resumed)\n", summary.out_dir.c_str(),
                summary.cells_total, summary.cells_run, summary.cells_resumed);
  }
  return 0;
}

void addCommonOptions(CLI::App& app, RunArgs& args) {
  app.add_option("config", args.config,
                 "Experiment config (YAML); without it, the embedded configs/quickstart.yaml");
  app.add_option("--set", args.overrides, "Override a config key: key.path=value (repeatable)")
      ->type_name("KEY=VALUE");
}

TTLAB_REGISTER_SUBCOMMAND(
    "run", "Run an experiment config: sweep cells x trials, results into --out",
    [](CLI::App& app) -> SubcommandAction {
      auto args = std::make_shared<RunArgs>();
      addCommonOptions(app, *args);
      app.add_option("--out", args->out, "Output folder")->required();
      app.add_option("--jobs,-j", args->jobs, "Worker threads (results do not depend on it)")
          ->check(CLI::Range(1, 256));
      app.add_option("--seed", args->seed, "Override the config's seed")
          ->check(CLI::NonNegativeNumber);
      app.add_flag("--resume", args->resume, "Reuse the finished cells of an interrupted run");
      app.add_flag("--quiet,-q", args->quiet, "No progress output and no printed report");
      app.add_option("--shard", args->shard,
                     "Run only shard I of N (0-based) into OUT/shards/I-of-N; `ttlab merge OUT` "
                     "assembles the results")
          ->type_name("I/N")
          ->check(checkShard);
      return [args] {
        RunOptions options = toOptions(*args);
        options.cancel = &stopFlag();
        rasterizeInWorkersIfTheyFillTheCores(options.jobs);
        installInterruptHandlers();
        // A shard writes no summary of its own; provenance belongs to a whole run.
        return reportRun(*args, args->shard.empty() ? runRecordingProvenance(options)
                                                    : runExperimentConfig(options));
      };
    });

SubcommandAction setupMerge(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  auto quiet = std::make_shared<bool>(false);
  app.add_option("dir", *dir, "The --out folder the shards wrote into")->required();
  app.add_flag("--quiet,-q", *quiet, "Do not print the report");
  return [dir, quiet] {
    const std::vector<ShardPlan> plans = readShardPlans(*dir);
    if (plans.front().kind == "record") {
      mergeRecordedDataset(*dir, plans);
      std::printf("Merged %d shards into %s\n", plans.front().shard.count, dir->c_str());
      return 0;
    }
    const RunSummary summary = mergeShardedRun(*dir);
    if (!*quiet) std::printf("%s\n", readFile(*dir + "/REPORT.md").c_str());
    std::printf("Merged %d shards into %s (%d cells)\n", plans.front().shard.count, dir->c_str(),
                summary.cells_total);
    return 0;
  };
}

TTLAB_REGISTER_SUBCOMMAND(
    "merge",
    "Assemble the shards of a `run --shard` or `record --shard` in DIR into the single-run files",
    setupMerge);

TTLAB_REGISTER_SUBCOMMAND(
    "validate", "Check a config (keys, types, ranges, every sweep cell) without running it",
    [](CLI::App& app) -> SubcommandAction {
      auto args = std::make_shared<RunArgs>();
      addCommonOptions(app, *args);
      return [args] {
        const ResolvedConfig config = resolveConfig(toOptions(*args));
        std::printf("%s: ok (experiment %s, %zu cells x %lld trials)\n", config.source.c_str(),
                    config.experiment.c_str(), config.cells.size(),
                    static_cast<long long>(config.trials));
        return 0;
      };
    });

TTLAB_REGISTER_SUBCOMMAND("experiments", "List the registered experiments",
                          [](CLI::App& app) -> SubcommandAction {
                            return [] {
                              auto& registry = ExperimentRegistry::instance();
                              for (const std::string& name : registry.names()) {
                                std::printf("%-24s %s\n", name.c_str(),
                                            registry.find(name)->description.c_str());
                              }
                              return 0;
                            };
                          });

}  // namespace
}  // namespace ttlab::experiments
