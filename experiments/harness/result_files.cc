#include "experiments/harness/result_files.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "experiments/harness/atomic_file.h"
#include "experiments/harness/csv.h"
#include "experiments/harness/report.h"

namespace ttlab::experiments {

namespace {

using Fields = std::vector<std::pair<std::string, std::string>>;

std::string fieldText(const CellValue& v) {
  if (const double* d = std::get_if<double>(&v)) return formatNumber(*d);
  return std::get<std::string>(v);
}

// The tables in memory: results rows as (column, text) fields and the trials table.
struct Tables {
  std::vector<std::string> columns;  // sweep keys, trials, runner columns in first appearance
  std::vector<Fields> rows;
  CsvWriter trials_csv;
  nlohmann::json cells_json = nlohmann::json::array();
  std::vector<ResultRow> summary_rows;
};

void addResultRows(const ResolvedConfig& config, const SweepCell& cell,
                   const FinishedCell& finished, Tables* t) {
  nlohmann::json cell_json;
  cell_json["index"] = cell.index;
  nlohmann::json sweep_json = nlohmann::json::object();
  for (const auto& [k, v] : cell.sweep_values) sweep_json[k] = v.toFlowString();
  cell_json["sweep"] = sweep_json;
  nlohmann::json rows_json = nlohmann::json::array();
  for (ResultRow& row : finished.experiment->aggregate(*finished.trials)) {
    Fields fields;
    for (const auto& [k, v] : cell.sweep_values) fields.emplace_back(k, v.toFlowString());
    fields.emplace_back("trials", std::to_string(config.trials));
    nlohmann::json row_json = nlohmann::json::object();
    for (const auto& [name, value] : row.columns) {
      if (std::find(t->columns.begin(), t->columns.end(), name) == t->columns.end()) {
        t->columns.push_back(name);
      }
      fields.emplace_back(name, fieldText(value));
      if (const double* d = std::get_if<double>(&value)) {
        row_json[name] = std::isfinite(*d) ? nlohmann::json(*d) : nlohmann::json(nullptr);
      } else {
        row_json[name] = std::get<std::string>(value);
      }
    }
    rows_json.push_back(row_json);
    t->rows.push_back(std::move(fields));
    ResultRow full;
    for (const auto& [k, v] : cell.sweep_values) full.add(k, v.toFlowString());
    full.add("trials", static_cast<double>(config.trials));
    for (auto& col : row.columns) full.columns.push_back(col);
    t->summary_rows.push_back(std::move(full));
  }
  cell_json["rows"] = rows_json;
  t->cells_json.push_back(cell_json);
}

void addTrialRows(const SweepCell& cell, const FinishedCell& finished, std::size_t width,
                  Tables* t) {
  // A cell whose runner has other metrics than cell 0's has no rows in trials.csv.
  if (finished.experiment->metrics().size() + cell.sweep_values.size() + 1 != width) return;
  const std::vector<TrialRecord>& records = *finished.trials;
  for (std::size_t i = 0; i < records.size(); ++i) {
    std::vector<std::string> fields;
    for (const auto& [k, v] : cell.sweep_values) fields.push_back(v.toFlowString());
    fields.push_back(std::to_string(i));
    for (double v : records[i]) fields.push_back(formatNumber(v));
    t->trials_csv.row(fields);
  }
}

Tables buildTables(const ResolvedConfig& config, const std::vector<FinishedCell>& cells) {
  Tables t;
  t.columns = config.sweep_keys;
  t.columns.push_back("trials");
  std::vector<std::string> trial_header = config.sweep_keys;
  trial_header.push_back("trial");
  if (!cells.empty()) {
    for (const MetricSpec& m : cells[0].experiment->metrics()) trial_header.push_back(m.name);
  }
  t.trials_csv.header(trial_header);
  for (std::size_t c = 0; c < cells.size(); ++c) {
    addResultRows(config, config.cells[c], cells[c], &t);
    addTrialRows(config.cells[c], cells[c], trial_header.size(), &t);
  }
  return t;
}

// results.csv lines, every row widened to all columns.
std::vector<std::vector<std::string>> resultTable(const Tables& t) {
  std::vector<std::vector<std::string>> table;
  for (const Fields& fields : t.rows) {
    std::vector<std::string> line(t.columns.size());
    for (const auto& [name, value] : fields) {
      const auto it = std::find(t.columns.begin(), t.columns.end(), name);
      line[static_cast<std::size_t>(it - t.columns.begin())] = value;
    }
    table.push_back(std::move(line));
  }
  return table;
}

void writeSummaryAndConfig(const ResolvedConfig& config, const Tables& t, const std::string& commit,
                           const std::string& out) {
  nlohmann::json summary_json;
  summary_json["experiment"] = config.experiment;
  summary_json["description"] = config.description;
  summary_json["config"] = config.source;
  summary_json["seed"] = config.seed;
  summary_json["trials_per_cell"] = config.trials;
  summary_json["git_commit"] = commit;
  summary_json["sweep_keys"] = config.sweep_keys;
  summary_json["cells"] = t.cells_json;
  writeFileAtomically(out + "/summary.json", summary_json.dump(2) + "\n");

  ConfigValue resolved = config.root;
  resolved.set("seed", ConfigValue::scalar(std::to_string(config.seed), Location{}));
  resolved.set("trials", ConfigValue::scalar(std::to_string(config.trials), Location{}));
  ConfigValue provenance = ConfigValue::map(Location{});
  provenance.set("git_commit", ConfigValue::scalar(commit, Location{}, true));
  provenance.set("config", ConfigValue::scalar(config.source, Location{}, true));
  resolved.set("provenance", provenance);
  writeFileAtomically(out + "/config.yaml", resolved.toYaml());
}

}  // namespace

std::string gitCommit() {
  std::string out;
  const std::string cmd =
      std::string("git -C '") + TTLAB_SOURCE_DIR + "' rev-parse HEAD 2>/dev/null";
  if (FILE* pipe = ::popen(cmd.c_str(), "r")) {
    char buffer[128];
    while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) out += buffer;
    ::pclose(pipe);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out.empty() ? "unknown" : out;
}

std::vector<ResultRow> writeResultFiles(const ResolvedConfig& config,
                                        const std::vector<FinishedCell>& cells,
                                        const std::string& out) {
  Tables t = buildTables(config, cells);
  const std::vector<std::vector<std::string>> table = resultTable(t);
  CsvWriter results_csv;
  results_csv.header(t.columns);
  for (const auto& line : table) results_csv.row(line);
  const std::string commit = gitCommit();
  writeFileAtomically(out + "/results.csv", results_csv.str());
  writeFileAtomically(out + "/trials.csv", t.trials_csv.str());
  writeSummaryAndConfig(config, t, commit, out);

  ReportInput report;
  report.title = config.experiment;
  report.description = config.description;
  report.config_source = config.source;
  report.git_commit = commit;
  report.seed = config.seed;
  report.trials = config.trials;
  report.key_columns = config.sweep_keys;
  report.columns = t.columns;
  report.rows = table;
  report.reference = config.root.find("reference");
  report.plots = config.root.find("plots");
  for (const std::string& problem : writeReport(report, out)) {
    std::fprintf(stderr, "ttlab: warning: %s\n", problem.c_str());
  }
  return std::move(t.summary_rows);
}

}  // namespace ttlab::experiments
