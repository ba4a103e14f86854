#include "experiments/harness/harness.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "core/random.h"
#include "experiments/harness/atomic_file.h"
#include "experiments/harness/csv.h"
#include "experiments/harness/progress.h"
#include "experiments/harness/report.h"

namespace ttlab::experiments {

namespace {

constexpr int kCellFormatVersion = 1;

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
  root->setPath(key, std::move(value), where);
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

std::string gitCommit() {
  std::string out;
  const std::string cmd = std::string("git -C '") + TTLAB_SOURCE_DIR +
                          "' rev-parse HEAD 2>/dev/null";
  if (FILE* pipe = ::popen(cmd.c_str(), "r")) {
    char buffer[128];
    while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) out += buffer;
    ::pclose(pipe);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out.empty() ? "unknown" : out;
}

std::string cellFingerprint(const ResolvedConfig& config, const SweepCell& cell) {
  std::ostringstream text;
  text << "v" << kCellFormatVersion << "|" << config.experiment << "|" << config.seed << "|"
       << config.trials << "|" << cell.index << "|" << cell.params.toYaml();
  const std::string s = text.str();
  std::uint64_t h = 0xCBF29CE484222325ull;  // FNV-1a, then mixed
  for (unsigned char c : s) h = (h ^ c) * 0x100000001B3ull;
  char buffer[17];
  std::snprintf(buffer, sizeof(buffer), "%016llx", static_cast<unsigned long long>(mixSeed(h)));
  return buffer;
}

std::string cellPath(const std::string& out_dir, int index) {
  char name[32];
  std::snprintf(name, sizeof(name), "cell_%05d.json", index);
  return out_dir + "/cells/" + name;
}

nlohmann::json recordsToJson(const std::vector<TrialRecord>& records) {
  nlohmann::json out = nlohmann::json::array();
  for (const TrialRecord& r : records) {
    nlohmann::json row = nlohmann::json::array();
    for (double v : r) {
      if (std::isfinite(v)) {
        row.push_back(v);
      } else {
        row.push_back(nullptr);
      }
    }
    out.push_back(std::move(row));
  }
  return out;
}

bool loadCell(const std::string& path, const std::string& fingerprint, std::size_t metrics,
              std::vector<TrialRecord>* records) {
  if (!std::filesystem::exists(path)) return false;
  try {
    const nlohmann::json j = nlohmann::json::parse(readFile(path));
    if (j.at("fingerprint").get<std::string>() != fingerprint) return false;
    records->clear();
    for (const auto& row : j.at("trials")) {
      TrialRecord r;
      for (const auto& v : row) r.push_back(v.is_null() ? std::nan("") : v.get<double>());
      if (r.size() != metrics) return false;
      records->push_back(std::move(r));
    }
    return true;
  } catch (const std::exception&) {
    return false;  // A damaged cell file is simply recomputed.
  }
}

std::string cellLabel(const SweepCell& cell) {
  std::string out;
  for (const auto& [k, v] : cell.sweep_values) {
    out += (out.empty() ? "" : ", ") + k + "=" + v.toFlowString();
  }
  return out;
}

std::string fieldText(const CellValue& v) {
  if (const double* d = std::get_if<double>(&v)) return formatNumber(*d);
  return std::get<std::string>(v);
}

}  // namespace

ResolvedConfig resolveConfig(const RunOptions& options) {
  ResolvedConfig config;
  config.source = options.config_path;
  config.root = options.config_text ? parseYaml(*options.config_text, options.config_path)
                                     : loadYamlFile(options.config_path);
  if (config.root.isNull()) {
    throw ConfigError(Location{config.source, 0, 0}, "", "empty config (expected a map)");
  }
  if (!config.root.isMap()) {
    throw ConfigError(config.root.where(), "", "expected a map at the top level");
  }
  for (const std::string& assignment : options.overrides) applyOverride(&config.root, assignment);
  if (options.seed) {
    config.root.set("seed", ConfigValue::scalar(std::to_string(*options.seed),
                                                Location{"--seed", 0, 0}));
  }

  const ConfigValue& root = config.root;
  root.clearReadMarks();
  Params top(root, "");
  auto& registry = ExperimentRegistry::instance();
  std::vector<std::string> names = registry.names();
  std::string known;
  for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
  config.experiment = top.string("experiment");
  config.runner = registry.find(config.experiment);
  if (config.runner == nullptr) {
    top.fail("experiment", "unknown experiment \"" + config.experiment + "\" (expected one of " +
                               known + ")");
  }
  config.description = top.string("description", config.runner->description);
  config.seed = static_cast<std::uint64_t>(top.integer("seed", 1, 0));
  config.trials = top.integer("trials", 1, 1, 100000000);
  top.raw("provenance");  // written by us into config.yaml; ignored on input
  if (const ConfigValue* reference = top.raw("reference")) validateReference(*reference);
  if (const ConfigValue* plots = top.raw("plots")) validatePlots(*plots);

  const ConfigValue* params = top.raw("params");
  if (params != nullptr && !params->isMap()) {
    top.fail("params", "expected a map, got " + describe(*params));
  }
  const ConfigValue base_params = params != nullptr ? *params : ConfigValue::map(root.where());

  std::vector<std::pair<std::string, const ConfigValue*>> sweep;
  if (const ConfigValue* s = top.raw("sweep")) {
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
      config.sweep_keys.push_back(k);
      sweep.emplace_back(k, &values);
    }
  }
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
    config.cells.push_back(std::move(cell));
  }
  return config;
}

RunSummary runExperimentConfig(const RunOptions& options) {
  if (options.out_dir.empty()) throw std::invalid_argument("runExperimentConfig: out_dir is empty");
  if (options.jobs < 1) {
    throw std::invalid_argument("runExperimentConfig: jobs must be >= 1, got " +
                                std::to_string(options.jobs));
  }
  ResolvedConfig config = resolveConfig(options);
  const std::string& out = options.out_dir;
  std::filesystem::create_directories(out + "/cells");
  if (!options.resume) {
    for (const auto& entry : std::filesystem::directory_iterator(out + "/cells")) {
      std::filesystem::remove(entry.path());
    }
  }

  struct CellState {
    std::unique_ptr<Experiment> experiment;
    std::vector<MetricSpec> metrics;
    std::vector<TrialRecord> records;
    std::string fingerprint;
    bool resumed = false;
    std::once_flag prepared;
    std::int64_t remaining = 0;
    std::mutex mutex;
  };
  std::vector<std::unique_ptr<CellState>> cells;
  RunSummary summary;
  summary.out_dir = out;
  summary.cells_total = static_cast<int>(config.cells.size());
  for (const SweepCell& cell : config.cells) {
    auto state = std::make_unique<CellState>();
    Params params(cell.params, "params");
    state->experiment = config.runner->factory(params);
    state->experiment->setOutputDirectory(out);
    state->metrics = state->experiment->metrics();
    state->fingerprint = cellFingerprint(config, cell);
    if (options.resume && loadCell(cellPath(out, cell.index), state->fingerprint,
                                   state->metrics.size(), &state->records) &&
        static_cast<std::int64_t>(state->records.size()) == config.trials) {
      state->resumed = true;
      ++summary.cells_resumed;
    } else {
      state->records.assign(static_cast<std::size_t>(config.trials), TrialRecord());
      state->remaining = config.trials;
    }
    cells.push_back(std::move(state));
  }

  // Work queue: (cell, trial) in cell-major order; workers take the next index atomically.
  std::vector<std::pair<int, std::int64_t>> tasks;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if (cells[c]->resumed) continue;
    for (std::int64_t t = 0; t < config.trials; ++t) tasks.emplace_back(static_cast<int>(c), t);
  }
  // A failing trial stops the run, and the error reported is that of the first failing task in
  // queue order, whatever the thread count: tasks are taken in increasing order, so when task f
  // fails every task before it is already taken and runs to the end; only later ones are skipped.
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> first_failed{std::numeric_limits<std::size_t>::max()};
  std::mutex error_mutex;
  std::exception_ptr error;
  std::string error_where;
  Progress progress(static_cast<int>(cells.size()), summary.cells_resumed,
                    static_cast<std::int64_t>(tasks.size()), options.progress);

  auto worker = [&] {
    while (!(options.cancel != nullptr && options.cancel->load())) {
      const std::size_t i = next.fetch_add(1);
      if (i >= tasks.size() || i > first_failed.load()) return;
      const auto [c, t] = tasks[i];
      CellState& state = *cells[static_cast<std::size_t>(c)];
      const SweepCell& cell = config.cells[static_cast<std::size_t>(c)];
      try {
        std::call_once(state.prepared, [&] {
          std::mt19937_64 rng = makeRng(config.seed, {static_cast<std::uint64_t>(cell.index),
                                                      kPrepareStream});
          state.experiment->prepare(rng);
        });
        std::mt19937_64 rng = makeRng(config.seed, {static_cast<std::uint64_t>(cell.index),
                                                    static_cast<std::uint64_t>(t)});
        TrialRecord record = state.experiment->runTrial(t, rng);
        if (record.size() != state.metrics.size()) {
          throw std::runtime_error("trial returned " + std::to_string(record.size()) +
                                   " values, expected " + std::to_string(state.metrics.size()));
        }
        bool done = false;
        {
          std::lock_guard<std::mutex> lock(state.mutex);
          state.records[static_cast<std::size_t>(t)] = std::move(record);
          done = --state.remaining == 0;
        }
        progress.trialDone();
        if (done) {
          nlohmann::json j;
          j["fingerprint"] = state.fingerprint;
          j["cell"] = cell.index;
          j["trials"] = recordsToJson(state.records);
          writeFileAtomically(cellPath(out, cell.index), j.dump() + "\n");
          progress.cellDone(cell.index, cellLabel(cell));
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (i < first_failed.load()) {
          error = std::current_exception();
          error_where = "cell " + std::to_string(cell.index) + " (" + cellLabel(cell) +
                        "), trial " + std::to_string(t);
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
  if (error) {
    try {
      std::rethrow_exception(error);
    } catch (const std::exception& e) {
      throw std::runtime_error(config.experiment + ": " + error_where + ": " + e.what());
    }
  }
  for (const auto& state : cells) {
    if (!state->resumed && state->remaining > 0) summary.cancelled = true;
  }
  summary.cells_run = summary.cells_total - summary.cells_resumed;
  if (summary.cancelled) {
    summary.cells_run = 0;
    for (const auto& state : cells) summary.cells_run += !state->resumed && state->remaining == 0;
    return summary;
  }

  // Tables. Columns: sweep keys, trials, then runner columns in first-appearance order.
  std::vector<std::string> columns = config.sweep_keys;
  columns.push_back("trials");
  std::vector<std::vector<std::pair<std::string, std::string>>> rows;
  CsvWriter trials_csv;
  std::vector<std::string> trial_header = config.sweep_keys;
  trial_header.push_back("trial");
  for (const MetricSpec& m : cells.empty() ? std::vector<MetricSpec>() : cells[0]->metrics) {
    trial_header.push_back(m.name);
  }
  trials_csv.header(trial_header);
  nlohmann::json cells_json = nlohmann::json::array();
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const SweepCell& cell = config.cells[c];
    CellState& state = *cells[c];
    nlohmann::json cell_json;
    cell_json["index"] = cell.index;
    nlohmann::json sweep_json = nlohmann::json::object();
    for (const auto& [k, v] : cell.sweep_values) sweep_json[k] = v.toFlowString();
    cell_json["sweep"] = sweep_json;
    nlohmann::json rows_json = nlohmann::json::array();
    for (ResultRow& row : state.experiment->aggregate(state.records)) {
      std::vector<std::pair<std::string, std::string>> fields;
      for (const auto& [k, v] : cell.sweep_values) fields.emplace_back(k, v.toFlowString());
      fields.emplace_back("trials", std::to_string(config.trials));
      nlohmann::json row_json = nlohmann::json::object();
      for (const auto& [name, value] : row.columns) {
        if (std::find(columns.begin(), columns.end(), name) == columns.end()) {
          columns.push_back(name);
        }
        fields.emplace_back(name, fieldText(value));
        if (const double* d = std::get_if<double>(&value)) {
          row_json[name] = std::isfinite(*d) ? nlohmann::json(*d) : nlohmann::json(nullptr);
        } else {
          row_json[name] = std::get<std::string>(value);
        }
      }
      rows_json.push_back(row_json);
      rows.push_back(std::move(fields));
      ResultRow full;
      for (const auto& [k, v] : cell.sweep_values) full.add(k, v.toFlowString());
      full.add("trials", static_cast<double>(config.trials));
      for (auto& col : row.columns) full.columns.push_back(col);
      summary.rows.push_back(std::move(full));
    }
    cell_json["rows"] = rows_json;
    cells_json.push_back(cell_json);
    if (state.metrics.size() + config.sweep_keys.size() + 1 == trial_header.size()) {
      for (std::size_t t = 0; t < state.records.size(); ++t) {
        std::vector<std::string> fields;
        for (const auto& [k, v] : cell.sweep_values) fields.push_back(v.toFlowString());
        fields.push_back(std::to_string(t));
        for (double v : state.records[t]) fields.push_back(formatNumber(v));
        trials_csv.row(fields);
      }
    }
  }
  CsvWriter results_csv;
  results_csv.header(columns);
  std::vector<std::vector<std::string>> table;
  for (const auto& fields : rows) {
    std::vector<std::string> line(columns.size());
    for (const auto& [name, value] : fields) {
      const auto it = std::find(columns.begin(), columns.end(), name);
      line[static_cast<std::size_t>(it - columns.begin())] = value;
    }
    results_csv.row(line);
    table.push_back(std::move(line));
  }
  const std::string commit = gitCommit();
  writeFileAtomically(out + "/results.csv", results_csv.str());
  writeFileAtomically(out + "/trials.csv", trials_csv.str());

  nlohmann::json summary_json;
  summary_json["experiment"] = config.experiment;
  summary_json["description"] = config.description;
  summary_json["config"] = config.source;
  summary_json["seed"] = config.seed;
  summary_json["trials_per_cell"] = config.trials;
  summary_json["git_commit"] = commit;
  summary_json["sweep_keys"] = config.sweep_keys;
  summary_json["cells"] = cells_json;
  writeFileAtomically(out + "/summary.json", summary_json.dump(2) + "\n");

  ConfigValue resolved = config.root;
  resolved.set("seed", ConfigValue::scalar(std::to_string(config.seed), Location{}));
  resolved.set("trials", ConfigValue::scalar(std::to_string(config.trials), Location{}));
  ConfigValue provenance = ConfigValue::map(Location{});
  provenance.set("git_commit", ConfigValue::scalar(commit, Location{}, true));
  provenance.set("config", ConfigValue::scalar(config.source, Location{}, true));
  resolved.set("provenance", provenance);
  writeFileAtomically(out + "/config.yaml", resolved.toYaml());

  ReportInput report;
  report.title = config.experiment;
  report.description = config.description;
  report.config_source = config.source;
  report.git_commit = commit;
  report.seed = config.seed;
  report.trials = config.trials;
  report.key_columns = config.sweep_keys;
  report.columns = columns;
  report.rows = table;
  report.reference = config.root.find("reference");
  report.plots = config.root.find("plots");
  for (const std::string& problem : writeReport(report, out)) {
    std::fprintf(stderr, "ttlab: warning: %s\n", problem.c_str());
  }
  return summary;
}

}  // namespace ttlab::experiments
