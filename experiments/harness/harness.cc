#include "experiments/harness/harness.h"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "core/random.h"
#include "experiments/harness/atomic_file.h"
#include "experiments/harness/cell_file.h"
#include "experiments/harness/progress.h"
#include "experiments/harness/result_files.h"
#include "experiments/harness/shard.h"

namespace ttlab::experiments {

namespace {

void resetLocations(ConfigValue* v, const Location& where) {
  v->setLocation(where);
  for (ConfigValue& item : v->items()) resetLocations(&item, where);
  ConfigValue copy = *v;
  for (const auto& [k, child] : copy.entries()) {
    ConfigValue c = child;
    resetLocations(&c, where);
    v->set(k, std::move(c), where);
  }
}

void applyOverride(ConfigValue* root, const std::string& assignment) {
  const Location where{"--set " + assignment, 0, 0};
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError(where, "", "expected key.path=value");
  }
  const std::string key = assignment.substr(0, eq);
  ConfigValue value;
  try {
    value = parseYaml(assignment.substr(eq + 1), where.source);
  } catch (const ConfigError&) {
    throw ConfigError(where, key, "the value is not valid YAML");
  }
  resetLocations(&value, where);
  // A sweep entry's key is itself a params path ("vision.latency_s"), so everything after
  // "sweep." names one entry of the sweep map, not maps nested below it.
  constexpr std::string_view kSweepPrefix = "sweep.";
  if (key.rfind(kSweepPrefix, 0) != 0) {
    root->setPath(key, std::move(value), where);
    return;
  }
  const std::string entry = key.substr(kSweepPrefix.size());
  if (entry.empty()) throw ConfigError(where, key, "expected sweep.<params key>=[values]");
  ConfigValue* sweep = root->find("sweep");
  if (sweep == nullptr) {
    root->set("sweep", ConfigValue::map(where), where);
    sweep = root->find("sweep");
  } else if (!sweep->isMap()) {
    throw ConfigError(where, key, "cannot set a sweep entry: sweep is not a map");
  }
  sweep->set(entry, std::move(value), where);
}

std::string describe(const ConfigValue& v) {
  if (v.isScalar()) return "\"" + v.text() + "\"";
  if (v.isSequence()) return "a list";
  if (v.isMap()) return "a map";
  return "nothing";
}

void validatePlots(const ConfigValue& plots) {
  if (!plots.isSequence()) {
    throw ConfigError(plots.where(), "plots", "expected a list of plots, got " + describe(plots));
  }
  int i = 0;
  for (const ConfigValue& plot : plots.items()) {
    const std::string path = "plots[" + std::to_string(i++) + "]";
    Params p(plot, path);
    if (!plot.isMap()) throw ConfigError(plot.where(), path, "expected a map with file, x and y");
    const std::string file = p.string("file");
    if (file.find('/') != std::string::npos || file.size() < 5 ||
        file.substr(file.size() - 4) != ".png") {
      p.fail("file", "expected a file name ending in .png, got \"" + file + "\"");
    }
    p.string("x");
    p.string("y");
    if (const ConfigValue* series = p.raw("series"); series != nullptr) {
      if (series->isMap()) p.fail("series", "expected a column name or a list of them");
    }
    p.string("title", "");
    p.string("xlabel", "");
    p.string("ylabel", "");
    p.boolean("logx", false);
    p.boolean("logy", false);
    p.boolean("errorbars", true);
    p.boolean("reference", true);
    p.choice("style", {"linespoints", "lines", "points", "boxes"}, "linespoints");
    rejectUnreadKeys(plot, path);
  }
}

void validateReference(const ConfigValue& reference) {
  if (!reference.isMap()) {
    throw ConfigError(reference.where(), "reference", "expected a map with source and rows");
  }
  Params p(reference, "reference");
  p.string("source", "");
  if (const ConfigValue* match = p.raw("match"); match != nullptr && !match->isSequence()) {
    p.fail("match", "expected a list of column names");
  }
  if (const ConfigValue* rows = p.raw("rows"); rows != nullptr) {
    if (!rows->isSequence()) p.fail("rows", "expected a list of maps");
    for (const ConfigValue& row : rows->items()) {
      if (!row.isMap()) {
        throw ConfigError(row.where(), "reference.rows", "expected a map, got " + describe(row));
      }
    }
  }
  p.raw("notes");
  rejectUnreadKeys(reference, "reference");
}

using SweepLists = std::vector<std::pair<std::string, const ConfigValue*>>;

ConfigValue loadRoot(const RunOptions& options) {
  ConfigValue root = options.config_text ? parseYaml(*options.config_text, options.config_path)
                                         : loadYamlFile(options.config_path);
  if (root.isNull()) {
    throw ConfigError(Location{options.config_path, 0, 0}, "", "empty config (expected a map)");
  }
  if (!root.isMap()) throw ConfigError(root.where(), "", "expected a map at the top level");
  for (const std::string& assignment : options.overrides) applyOverride(&root, assignment);
  if (options.seed) {
    root.set("seed", ConfigValue::scalar(std::to_string(*options.seed), Location{"--seed", 0, 0}));
  }
  return root;
}

// experiment, description, seed, trials, reference and plots.
void readTopLevel(const Params& top, ResolvedConfig* config) {
  auto& registry = ExperimentRegistry::instance();
  std::string known;
  for (const std::string& n : registry.names()) known += (known.empty() ? "" : ", ") + n;
  config->experiment = top.string("experiment");
  config->runner = registry.find(config->experiment);
  if (config->runner == nullptr) {
    top.fail("experiment",
             "unknown experiment \"" + config->experiment + "\" (expected one of " + known + ")");
  }
  // Refused here rather than by the old name's factory, so that the error is located at the
  // `experiment:` value and not at `params:`.
  if (!config->runner->renamed_to.empty()) {
    const std::string& because = config->runner->replaced_because;
    top.fail("experiment", "experiment \"" + config->experiment + "\" was " +
                               (because.empty() ? "renamed: " : "replaced: " + because + "; ") +
                               "use experiment: " + config->runner->renamed_to);
  }
  config->description = top.string("description", config->runner->description);
  config->seed = static_cast<std::uint64_t>(top.integer("seed", 1, 0));
  config->trials = top.integer("trials", 1, 1, 100000000);
  top.raw("provenance");  // written by us into config.yaml; ignored on input
  if (const ConfigValue* reference = top.raw("reference")) validateReference(*reference);
  if (const ConfigValue* plots = top.raw("plots")) validatePlots(*plots);
}

SweepLists readSweep(const Params& top, ResolvedConfig* config) {
  SweepLists sweep;
  const ConfigValue* s = top.raw("sweep");
  if (s == nullptr) return sweep;
  if (!s->isMap()) top.fail("sweep", "expected a map of key: [values], got " + describe(*s));
  for (const auto& [k, values] : s->entries()) {
    s->markRead(k);
    const std::string path = "sweep." + k;
    if (!values.isSequence()) {
      throw ConfigError(values.where(), path, "expected a list of values, got " + describe(values));
    }
    if (values.items().empty()) {
      throw ConfigError(values.where(), path, "empty sweep list (expected at least one value)");
    }
    config->sweep_keys.push_back(k);
    sweep.emplace_back(k, &values);
  }
  return sweep;
}

SweepCell makeCell(const ResolvedConfig& config, const SweepLists& sweep,
                   const ConfigValue& base_params, std::size_t index) {
  SweepCell cell;
  cell.index = static_cast<int>(index);
  cell.params = base_params;
  // The first sweep key varies slowest, like nested loops in file order.
  std::size_t rest = index;
  std::vector<std::size_t> picks(sweep.size());
  for (std::size_t s = sweep.size(); s-- > 0;) {
    const std::size_t n = sweep[s].second->items().size();
    picks[s] = rest % n;
    rest /= n;
  }
  for (std::size_t s = 0; s < sweep.size(); ++s) {
    const ConfigValue& value = sweep[s].second->items()[picks[s]];
    cell.sweep_values.emplace_back(sweep[s].first, value);
    cell.params.setPath(sweep[s].first, value, value.where());
  }
  cell.params.clearReadMarks();
  Params cell_params(cell.params, "params");
  try {
    config.runner->factory(cell_params);
  } catch (const std::invalid_argument& e) {
    // A runner's own argument check: still a config mistake, located at its params.
    throw ConfigError(cell.params.where(), "params", e.what());
  }
  rejectUnreadKeys(cell.params, "params");
  cell.params.clearReadMarks();
  return cell;
}

std::string cellLabel(const SweepCell& cell) {
  std::string out;
  for (const auto& [k, v] : cell.sweep_values) {
    out += (out.empty() ? "" : ", ") + k + "=" + v.toFlowString();
  }
  return out;
}

}  // namespace

ResolvedConfig resolveConfig(const RunOptions& options) {
  ResolvedConfig config;
  config.source = options.config_path;
  config.root = loadRoot(options);
  const ConfigValue& root = config.root;
  root.clearReadMarks();
  Params top(root, "");
  readTopLevel(top, &config);
  const ConfigValue* params = top.raw("params");
  if (params != nullptr && !params->isMap()) {
    top.fail("params", "expected a map, got " + describe(*params));
  }
  const ConfigValue base_params = params != nullptr ? *params : ConfigValue::map(root.where());
  const SweepLists sweep = readSweep(top, &config);
  rejectUnreadKeys(root, "");

  // Capped at every factor: the product of many sweep lists would wrap around.
  constexpr std::size_t kMaxCells = 100000;
  std::size_t total = 1;
  for (const auto& [k, values] : sweep) {
    total = std::min(total * values->items().size(), kMaxCells + 1);
  }
  if (total > kMaxCells) {
    throw ConfigError(root.find("sweep")->where(), "sweep",
                      "the sweep has more than 100000 cells (expected <= 100000)");
  }
  for (std::size_t index = 0; index < total; ++index) {
    config.cells.push_back(makeCell(config, sweep, base_params, index));
  }
  return config;
}

namespace {

// One sweep cell in this process: its runner, prepared at most once.
struct CellState {
  std::unique_ptr<Experiment> experiment;
  std::size_t metrics = 0;
  std::once_flag prepared;
};

// One piece of work: trials [first_trial, end_trial) of a cell, saved to `path` when all are done.
struct PieceState {
  WorkPiece piece;
  std::string path;
  std::string fingerprint;
  std::vector<TrialRecord> records;  // record i is trial first_trial + i
  std::int64_t remaining = 0;
  bool resumed = false;
  std::mutex mutex;
};

struct RunState {
  std::string work_dir;                           // DIR, or DIR/shards/I-of-N
  std::vector<std::unique_ptr<CellState>> cells;  // null for the cells of other shards
  std::vector<std::unique_ptr<PieceState>> pieces;
  int resumed = 0;
};

struct Task {
  PieceState* piece;
  CellState* cell;
  std::int64_t trial;
};

std::unique_ptr<CellState> makeCellState(const ResolvedConfig& config, const SweepCell& cell,
                                         const std::string& out_dir) {
  auto state = std::make_unique<CellState>();
  Params params(cell.params, "params");
  state->experiment = config.runner->factory(params);
  state->experiment->setOutputDirectory(out_dir);
  state->metrics = state->experiment->metrics().size();
  return state;
}

// Creates DIR/cells, checks that DIR takes a write (a read-only or full --out fails here, before
// any trial runs and before any earlier file is touched) and removes temporaries of writes a
// crash cut short.
void prepareOutputFolder(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir + "/cells", ec);
  if (ec) throw std::runtime_error("cannot create " + dir + "/cells: " + ec.message());
  const std::string probe = dir + "/.write_probe.tmp." + std::to_string(::getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const bool wrote = fd >= 0 && ::write(fd, "\n", 1) == 1 && ::fsync(fd) == 0;
  const std::string why = std::strerror(errno);
  if (fd >= 0) ::close(fd);
  ::unlink(probe.c_str());
  if (!wrote) throw std::runtime_error("cannot write to " + dir + ": " + why);
  removeStaleTemporaries(dir);
  removeStaleTemporaries(dir + "/cells");
}

// Removes the cell files in DIR/cells that this run did not produce (another config's).
void removeOtherCellFiles(const RunState& run) {
  std::set<std::string> keep;
  for (const auto& piece : run.pieces) keep.insert(std::filesystem::path(piece->path).filename());
  std::vector<std::filesystem::path> other;
  for (const auto& entry : std::filesystem::directory_iterator(run.work_dir + "/cells")) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("cell_", 0) == 0 && entry.is_regular_file() && keep.count(name) == 0) {
      other.push_back(entry.path());
    }
  }
  for (const auto& path : other) std::filesystem::remove(path);
}

RunState setUpRun(const ResolvedConfig& config, const RunOptions& options) {
  RunState run;
  std::vector<WorkPiece> pieces;
  if (options.shard) {
    run.work_dir = options.out_dir + "/shards/" + shardFolderName(*options.shard);
    pieces = shardPieces(static_cast<int>(config.cells.size()), config.trials, *options.shard);
  } else {
    run.work_dir = options.out_dir;
    for (const SweepCell& cell : config.cells) pieces.push_back({cell.index, 0, config.trials});
  }
  run.cells.resize(config.cells.size());
  for (const WorkPiece& piece : pieces) {
    std::unique_ptr<CellState>& cell = run.cells[static_cast<std::size_t>(piece.cell)];
    if (!cell) cell = makeCellState(config, config.cells[piece.cell], options.out_dir);
    auto state = std::make_unique<PieceState>();
    state->piece = piece;
    state->path = cellFilePath(run.work_dir, piece, config.trials);
    state->fingerprint = pieceFingerprint(config, piece);
    std::optional<CellFile> saved;
    if (options.resume) saved = loadCellFile(state->path, state->fingerprint, piece, cell->metrics);
    if (saved) {
      state->records = std::move(saved->trials);
      state->resumed = true;
      cell->experiment->restorePrepared(saved->prepared);
      ++run.resumed;
    } else {
      state->remaining = piece.end_trial - piece.first_trial;
      state->records.assign(static_cast<std::size_t>(state->remaining), TrialRecord());
    }
    run.pieces.push_back(std::move(state));
  }
  return run;
}

void runTask(const ResolvedConfig& config, const Task& task, Progress& progress) {
  PieceState& piece = *task.piece;
  CellState& cell = *task.cell;
  const auto index = static_cast<std::uint64_t>(piece.piece.cell);
  std::call_once(cell.prepared, [&] {
    std::mt19937_64 rng = makeRng(config.seed, {index, kPrepareStream});
    cell.experiment->prepare(rng);
  });
  std::mt19937_64 rng = makeRng(config.seed, {index, static_cast<std::uint64_t>(task.trial)});
  TrialRecord record = cell.experiment->runTrial(task.trial, rng);
  if (record.size() != cell.metrics) {
    throw std::runtime_error("trial returned " + std::to_string(record.size()) +
                             " values, expected " + std::to_string(cell.metrics));
  }
  bool done = false;
  {
    std::lock_guard<std::mutex> lock(piece.mutex);
    piece.records[static_cast<std::size_t>(task.trial - piece.piece.first_trial)] =
        std::move(record);
    done = --piece.remaining == 0;
  }
  progress.trialDone();
  if (done) {
    saveCellFile(piece.path, CellFile{piece.fingerprint, piece.piece,
                                      cell.experiment->preparedValues(), piece.records});
    progress.cellDone(piece.piece.cell, cellLabel(config.cells[index]));
  }
}

// Runs every unfinished trial on options.jobs threads. A failing trial stops the run, and the
// error reported is that of the first failing task in queue order, whatever the thread count:
// tasks are taken in increasing order, so when task f fails every task before it is already
// taken and runs to the end; only later ones are skipped.
void runTrials(const ResolvedConfig& config, RunState& run, const RunOptions& options) {
  std::vector<Task> tasks;
  for (const auto& piece : run.pieces) {
    if (piece->resumed) continue;
    CellState* cell = run.cells[static_cast<std::size_t>(piece->piece.cell)].get();
    for (std::int64_t t = piece->piece.first_trial; t < piece->piece.end_trial; ++t) {
      tasks.push_back({piece.get(), cell, t});
    }
  }
  Progress progress(static_cast<int>(run.pieces.size()), run.resumed,
                    static_cast<std::int64_t>(tasks.size()), options.progress);
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> first_failed{std::numeric_limits<std::size_t>::max()};
  std::mutex error_mutex;
  std::exception_ptr error;
  std::string error_where;
  auto cancelled = [&] { return options.cancel != nullptr && options.cancel->load(); };
  auto worker = [&] {
    while (!cancelled()) {
      const std::size_t i = next.fetch_add(1);
      if (i >= tasks.size() || i > first_failed.load()) return;
      try {
        runTask(config, tasks[i], progress);
      } catch (...) {
        // Work cut short by a stop request (a training that polls the flag) is not a failure:
        // its piece stays unfinished and the run reports itself cancelled.
        if (cancelled()) return;
        std::lock_guard<std::mutex> lock(error_mutex);
        if (i < first_failed.load()) {
          const SweepCell& cell = config.cells[tasks[i].piece->piece.cell];
          error = std::current_exception();
          error_where = "cell " + std::to_string(cell.index) + " (" + cellLabel(cell) +
                        "), trial " + std::to_string(tasks[i].trial);
          first_failed = i;
        }
      }
    }
  };
  std::vector<std::thread> threads;
  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(tasks.size())));
  for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& th : threads) th.join();
  progress.finish();
  if (!error) return;
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    throw std::runtime_error(config.experiment + ": " + error_where + ": " + e.what());
  }
}

RunSummary executeRun(const ResolvedConfig& config, RunState& run, const RunOptions& options) {
  runTrials(config, run, options);
  RunSummary summary;
  summary.out_dir = options.out_dir;
  summary.cells_total = static_cast<int>(run.pieces.size());
  summary.cells_resumed = run.resumed;
  for (const auto& piece : run.pieces) {
    if (piece->resumed) continue;
    if (piece->remaining > 0) {
      summary.cancelled = true;
    } else {
      ++summary.cells_run;
    }
  }
  return summary;
}

ShardPlan planOf(const RunOptions& options, const std::string& kind) {
  ShardPlan plan;
  plan.kind = kind;
  plan.config_path = options.config_path;
  plan.config_text = options.config_text ? *options.config_text : readFile(options.config_path);
  plan.overrides = options.overrides;
  plan.seed = options.seed;
  plan.shard = *options.shard;
  return plan;
}

RunSummary runShard(const ResolvedConfig& config, const RunOptions& options) {
  ShardClock clock = ShardClock::start();
  const std::string dir = options.out_dir + "/shards/" + shardFolderName(*options.shard);
  prepareOutputFolder(dir);
  // The done marker goes first: a shard being rerun is not finished.
  std::filesystem::remove(dir + "/provenance.json");
  writeFileAtomically(dir + "/plan.json", planToJson(planOf(options, "run")).dump(2) + "\n");
  RunState run = setUpRun(config, options);
  RunSummary summary = executeRun(config, run, options);
  if (summary.cancelled) return summary;
  removeOtherCellFiles(run);
  clock.stop();
  nlohmann::json provenance = clock.toJson();
  provenance["shard"] = shardLabel(*options.shard);
  provenance["pieces_run"] = summary.cells_run;
  provenance["pieces_reused"] = summary.cells_resumed;
  writeFileAtomically(dir + "/provenance.json", provenance.dump(2) + "\n");
  return summary;
}

}  // namespace

RunSummary runExperimentConfig(const RunOptions& options) {
  if (options.out_dir.empty()) throw std::invalid_argument("runExperimentConfig: out_dir is empty");
  if (options.jobs < 1) {
    throw std::invalid_argument("runExperimentConfig: jobs must be >= 1, got " +
                                std::to_string(options.jobs));
  }
  const ResolvedConfig config = resolveConfig(options);
  if (options.shard) return runShard(config, options);
  prepareOutputFolder(options.out_dir);
  RunState run = setUpRun(config, options);
  RunSummary summary = executeRun(config, run, options);
  if (summary.cancelled) return summary;
  std::vector<FinishedCell> finished;
  for (std::size_t c = 0; c < run.pieces.size(); ++c) {
    finished.push_back({run.cells[c]->experiment.get(), &run.pieces[c]->records});
  }
  summary.rows = writeResultFiles(config, finished, options.out_dir);
  removeOtherCellFiles(run);
  return summary;
}

namespace {

bool samePrepared(const PreparedValues& a, const PreparedValues& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const bool both_nan = std::isnan(a[i].second) && std::isnan(b[i].second);
    if (a[i].first != b[i].first || (!both_nan && a[i].second != b[i].second)) return false;
  }
  return true;
}

// Every cell's trials gathered from the shards' pieces, or std::runtime_error naming each missing
// or damaged piece and its shard.
struct GatheredCells {
  std::vector<std::unique_ptr<Experiment>> experiments;
  std::vector<std::vector<TrialRecord>> trials;
  std::vector<std::optional<PreparedValues>> prepared;
};

GatheredCells gatherPieces(const ResolvedConfig& config, const std::string& out_dir, int shards) {
  GatheredCells g;
  const std::size_t cells = config.cells.size();
  g.trials.assign(cells, std::vector<TrialRecord>(static_cast<std::size_t>(config.trials)));
  g.prepared.resize(cells);
  for (const SweepCell& cell : config.cells) {
    Params params(cell.params, "params");
    g.experiments.push_back(config.runner->factory(params));
  }
  std::string problems;
  for (int s = 0; s < shards; ++s) {
    const ShardSpec shard{s, shards};
    const std::string dir = out_dir + "/shards/" + shardFolderName(shard);
    for (const WorkPiece& piece : shardPieces(static_cast<int>(cells), config.trials, shard)) {
      const std::string path = cellFilePath(dir, piece, config.trials);
      const std::size_t c = static_cast<std::size_t>(piece.cell);
      const std::optional<CellFile> file = loadCellFile(path, pieceFingerprint(config, piece),
                                                        piece, g.experiments[c]->metrics().size());
      if (!file) {
        problems += "\n  shard " + shardLabel(shard) + ": " + path +
                    (std::filesystem::exists(path) ? " is damaged or from another config"
                                                   : " is missing (the shard did not finish)");
        continue;
      }
      if (g.prepared[c] && !samePrepared(*g.prepared[c], file->prepared)) {
        problems += "\n  shard " + shardLabel(shard) + ": " + path + ": prepare() of cell " +
                    std::to_string(c) + " gave other values than on another shard";
      }
      g.prepared[c] = file->prepared;
      std::copy(file->trials.begin(), file->trials.end(), g.trials[c].begin() + piece.first_trial);
    }
  }
  if (!problems.empty()) throw std::runtime_error("cannot merge " + out_dir + ":" + problems);
  return g;
}

}  // namespace

RunSummary mergeShardedRun(const std::string& out_dir) {
  const std::vector<ShardPlan> plans = readShardPlans(out_dir);
  const ShardPlan& plan = plans.front();
  if (plan.kind != "run") {
    throw std::runtime_error(out_dir + "/shards holds a `ttlab " + plan.kind +
                             "` split, not an experiment run");
  }
  RunOptions options;
  options.config_path = plan.config_path;
  options.config_text = plan.config_text;
  options.overrides = plan.overrides;
  options.seed = plan.seed;
  options.out_dir = out_dir;
  const ResolvedConfig config = resolveConfig(options);
  const int shards = plan.shard.count;
  GatheredCells g = gatherPieces(config, out_dir, shards);
  prepareOutputFolder(out_dir);
  std::vector<FinishedCell> finished;
  for (std::size_t c = 0; c < config.cells.size(); ++c) {
    g.experiments[c]->setOutputDirectory(out_dir);
    g.experiments[c]->restorePrepared(g.prepared[c].value_or(PreparedValues()));
    const WorkPiece whole{static_cast<int>(c), 0, config.trials};
    // The whole cells, as a single-machine run leaves them: `ttlab run --resume` reuses them.
    saveCellFile(cellFilePath(out_dir, whole, config.trials),
                 CellFile{pieceFingerprint(config, whole), whole, *g.prepared[c], g.trials[c]});
    finished.push_back({g.experiments[c].get(), &g.trials[c]});
  }
  RunSummary summary;
  summary.out_dir = out_dir;
  summary.cells_total = static_cast<int>(config.cells.size());
  summary.cells_resumed = summary.cells_total;
  summary.rows = writeResultFiles(config, finished, out_dir);
  writeMergedProvenance(out_dir, shards);
  return summary;
}

}  // namespace ttlab::experiments
