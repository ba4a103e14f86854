// The experiment harness: config -> validated sweep -> trials on a thread pool -> result files.
//
// Config (YAML):
//   experiment: NAME          # a registered runner (ExperimentRegistry)
//   description: "..."        # optional
//   seed: 1                   # integer >= 0
//   trials: 200               # trials per sweep cell, >= 1
//   sweep:                    # optional; lists whose cartesian product forms the cells, in order
//     cameras: [4, 8]         #   keys are paths into params ("gun.speed" -> params.gun.speed)
//   params: {...}             # runner-specific, validated strictly by the runner
//   reference:                # optional: published numbers shown beside ours in REPORT.md
//     source: "Thesis, table 3.1"
//     rows:                   #   each row matches result rows on the keys they share
//       - {cameras: 4, outlier_prob: 0.01, error_cm: 0.71}
//   plots:                    # optional: PNGs via gnuplot from results.csv
//     - {file: error.png, x: outlier_prob, y: error_cm, series: [cameras], title: "...",
//        logx: false, logy: false, style: linespoints}
//
// Output folder: results.csv (one row per cell and runner row, sweep values first), trials.csv,
// summary.json, config.yaml (resolved, with seed and git commit), REPORT.md, plots, and cells/ with
// one file per finished cell, which is what --resume reuses. Every file is written atomically;
// a crash (even SIGKILL) leaves only complete files and --resume continues from the finished
// cells. A read-only or full --out is an error naming it before any trial runs.
// With RunOptions::shard (experiments/harness/shard.h) a run computes only its shard's share and
// writes only DIR/shards/I-of-N/; mergeShardedRun() then writes the files above.
// Trial (cell c, trial i) draws from makeRng(seed, {c, i}); prepare() of cell c from
// makeRng(seed, {c, kPrepareStream}). Results are therefore identical for any number of jobs.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "experiments/harness/config_tree.h"
#include "experiments/harness/experiment.h"
#include "experiments/harness/shard.h"

namespace ttlab::experiments {

inline constexpr std::uint64_t kPrepareStream = 0xFFFFFFFFull;

struct RunOptions {
  std::string config_path;                 // file to read, or the source name of config_text
  std::optional<std::string> config_text;  // if set, parsed instead of reading config_path
  std::string out_dir;                     // required for runs; ignored by validation
  std::vector<std::string> overrides;      // "key.path=value" (value parsed as YAML)
  int jobs = 1;
  std::optional<std::uint64_t> seed;  // overrides the config's seed
  bool resume = false;
  bool progress = true;                 // progress on stderr
  // Once set, no trial starts; trials in flight end, and a prepare() that polls the stop flag
  // (cancel.h) ends early. Finished cells stay saved; the summary says `cancelled`.
  std::atomic<bool>* cancel = nullptr;
  std::optional<ShardSpec> shard;       // run only this shard's share (shard.h)
};

struct SweepCell {
  int index = 0;
  std::vector<std::pair<std::string, ConfigValue>> sweep_values;  // key -> value, sweep order
  ConfigValue params;                                             // resolved params of this cell
};

struct ResolvedConfig {
  ConfigValue root;  // after --set overrides
  std::string source;
  std::string experiment;
  std::string description;
  std::uint64_t seed = 0;
  std::int64_t trials = 0;
  std::vector<std::string> sweep_keys;
  std::vector<SweepCell> cells;
  const ExperimentInfo* runner = nullptr;
};

// Parses, applies overrides and validates every cell with the runner's factory (no trial runs).
// Throws ConfigError on any problem.
ResolvedConfig resolveConfig(const RunOptions& options);

// Counts are of cells, or of a shard's pieces in a shard run.
struct RunSummary {
  std::string out_dir;
  int cells_total = 0;
  int cells_run = 0;      // computed in this run
  int cells_resumed = 0;  // reused from an earlier run
  bool cancelled = false;
  std::vector<ResultRow> rows;  // results.csv, in memory (empty for a shard run)
};

// Validates, runs and writes all result files. Throws ConfigError on config problems,
// std::runtime_error on I/O problems or a runner failure (naming the cell and trial).
RunSummary runExperimentConfig(const RunOptions& options);

// Assembles DIR/shards/*/ into DIR's result files, byte-identical to an unsharded run of the same
// config, seed and binary. Merging again rewrites the same bytes. Throws std::runtime_error naming
// every missing or damaged shard piece, ConfigError if the shards' config no longer validates.
RunSummary mergeShardedRun(const std::string& out_dir);

}  // namespace ttlab::experiments
