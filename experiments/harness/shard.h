// Sharded runs: one sweep's work split over N independent processes (Slurm array tasks, or any
// machines sharing a folder), each writing only its own folder, merged afterwards into the files
// a single-machine run writes, byte for byte.
//
// The work of a run is the cell-major sequence of its (cell, trial) pairs, cells * trials long.
// Shard I of N takes the contiguous slice [floor(I*T/N), floor((I+1)*T/N)) of it, cut at cell
// boundaries into pieces (cell, [first_trial, end_trial)). Slices differ by at most one trial, a
// one-cell config spreads over every shard, and a shard touches at most ceil(cells/N) + 1 cells,
// so few shards repeat a cell's prepare(). Every trial still draws from makeRng(seed, {cell,
// trial}) and every prepare() from makeRng(seed, {cell, kPrepareStream}), so the merged trials
// are the single-machine ones whatever N and whichever order shards finish in.
//
// Layout under the run's --out DIR (or a recording's --out DATASET):
//   shards/I-of-N/plan.json        what the shard ran: config path and text, overrides, seed, I, N
//   shards/I-of-N/cells/...        finished pieces (a rerun of the shard reuses them)
//   shards/I-of-N/provenance.json  written last: host, times, pieces run and reused
//   provenance.json                written by the merge: the shards' provenance, kept apart from
//                                  the compared result files
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace ttlab::experiments {

struct ShardSpec {
  int index = 0;  // 0 <= index < count
  int count = 1;
};

// "I/N" with 0 <= I < N <= 100000; std::nullopt for anything else.
std::optional<ShardSpec> parseShardSpec(const std::string& text);
// "I-of-N", the shard's folder name under shards/.
std::string shardFolderName(const ShardSpec& shard);
// "I/N", as written on the command line.
std::string shardLabel(const ShardSpec& shard);

// Trials [first_trial, end_trial) of one cell.
struct WorkPiece {
  int cell = 0;
  std::int64_t first_trial = 0;
  std::int64_t end_trial = 0;
};

// The pieces of shard `shard` for `cells` cells of `trials` trials each, in cell order.
std::vector<WorkPiece> shardPieces(int cells, std::int64_t trials, const ShardSpec& shard);
// The slice [first, end) of `items` items that shard `shard` takes (used by `ttlab record`).
std::pair<std::int64_t, std::int64_t> shardSlice(std::int64_t items, const ShardSpec& shard);

// What a shard was started with; all shards of one run have the same plan but for `shard`.
struct ShardPlan {
  std::string kind;         // "run" or "record"
  std::string config_path;  // as given on the command line
  std::string config_text;  // the config's text when the shard started
  std::vector<std::string> overrides;
  std::optional<std::uint64_t> seed;
  ShardSpec shard;
};

nlohmann::json planToJson(const ShardPlan& plan);
// Throws std::runtime_error naming `source` if the JSON is not a plan.
ShardPlan planFromJson(const nlohmann::json& j, const std::string& source);
// True if the plans describe the same run (everything but the shard index).
bool samePlan(const ShardPlan& a, const ShardPlan& b);

// The shards found under DIR/shards, all of one split. Throws std::runtime_error naming what is
// wrong: no shards, shards of different splits (4-of-8 beside 1-of-4), damaged plan.json or
// plans of different runs, and every missing shard ("shard 3/8: no DIR/shards/3-of-8/plan.json").
// Returns the plans indexed by shard.
std::vector<ShardPlan> readShardPlans(const std::string& dir);

// Host, times and counts of one shard, for provenance.json.
struct ShardClock {
  std::string host;
  std::string started_utc;
  double wall_s = 0.0;
  double cpu_s = 0.0;
  static ShardClock start();
  void stop();
  nlohmann::json toJson() const;

 private:
  double wall_start_ = 0.0;
  double cpu_start_ = 0.0;
};

// DIR/provenance.json: every shard's provenance.json ("missing" for a shard without one) and the
// merging host.
void writeMergedProvenance(const std::string& dir, int shards);

// Merges a `ttlab record --shard` dataset: DATASET/shards/I-of-N/{trajectories,launches}.csv
// concatenated in shard order under one header, metadata.json with its `trajectories` and
// `frames` counts summed (every other entry must agree). Shards hold consecutive trajectory ids,
// so the rows are those of an unsharded recording. Throws std::runtime_error naming each missing
// or mismatched shard file.
void mergeRecordedDataset(const std::string& dir, const std::vector<ShardPlan>& plans);

// Removes leftovers of writes cut short by a crash ("<name>.tmp.<pid>") directly in `dir`.
void removeStaleTemporaries(const std::string& dir);

}  // namespace ttlab::experiments
