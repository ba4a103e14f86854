#include "experiments/harness/results_docs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "experiments/harness/atomic_file.h"
#include "experiments/harness/config_tree.h"
#include "experiments/harness/params.h"
#include "experiments/harness/provenance.h"
#include "experiments/harness/report.h"

namespace ttlab::experiments {

namespace {

namespace fs = std::filesystem;

constexpr const char* kResultsDir = "experiments/results";
constexpr const char* kOpen = "<!-- results:";
constexpr const char* kClose = "<!-- /results -->";

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const std::size_t b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, sep)) out.push_back(trim(part));
  return out;
}

bool sameText(const std::string& a, const std::string& b) {
  double x = 0.0;
  double y = 0.0;
  if (parseNumber(a, &x) && parseNumber(b, &y))
    return std::fabs(x - y) <= 1e-12 * (1.0 + std::fabs(x));
  return a == b;
}

// A Markdown-table-safe cell.
std::string cellText(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string relativeLink(const std::string& doc_file, const std::string& target) {
  return fs::path(target).lexically_relative(fs::path(doc_file).parent_path()).generic_string();
}

// A parsed block spec: "NAME key=value ...".
struct Spec {
  std::string name;
  std::map<std::string, std::string> options;
};

Spec parseSpec(const std::string& spec, const std::string& where) {
  const Location at{where, 0, 0};
  Spec out;
  std::istringstream in(spec);
  in >> out.name;
  if (out.name.empty() || out.name.find("..") != std::string::npos ||
      out.name.find_first_not_of(
          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_./-") !=
          std::string::npos) {
    throw ConfigError(
        at, "results",
        "expected a result name (letters, digits, _ . / -), got \"" + out.name + "\"");
  }
  for (std::string word; in >> word;) {
    const std::size_t eq = word.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw ConfigError(at, "results", "expected key=value, got \"" + word + "\"");
    }
    out.options[word.substr(0, eq)] = word.substr(eq + 1);
  }
  return out;
}

void allowOptions(const Spec& spec, const std::set<std::string>& known, const std::string& where) {
  for (const auto& [key, value] : spec.options) {
    if (known.count(key)) continue;
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    throw ConfigError(
        Location{where, 0, 0}, "results:" + spec.name,
        "unknown option \"" + key + "\" (known here: " + (list.empty() ? "none" : list) + ")");
  }
}

// The results table of a REPORT.md, with its caption lines.
struct ReportTable {
  std::string description;
  std::string reference;  // "Reference ("thesis" columns): ..." without the prefix
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  int column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  }
};

std::vector<std::string> tableCells(const std::string& line) {
  std::string inner = trim(line);
  if (!inner.empty() && inner.front() == '|') inner.erase(0, 1);
  if (!inner.empty() && inner.back() == '|') inner.pop_back();
  return split(inner, '|');
}

ReportTable parseReport(const std::string& path) {
  const std::string text = readFile(path);
  std::istringstream in(text);
  ReportTable table;
  const std::string ref_prefix = "Reference (\"thesis\" columns): ";
  int line_no = 0;
  bool in_table = false;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line_no == 3 && !line.empty() && line.rfind("Config `", 0) != 0) table.description = line;
    if (line.rfind(ref_prefix, 0) == 0) table.reference = line.substr(ref_prefix.size());
    if (!line.empty() && line.front() == '|') {
      if (!in_table && !table.header.empty()) break;  // Only the first table.
      const std::vector<std::string> cells = tableCells(line);
      if (table.header.empty()) {
        table.header = cells;
      } else if (line.find("---") == std::string::npos) {
        table.rows.push_back(cells);
      }
      in_table = true;
    } else if (in_table) {
      break;
    }
  }
  if (table.header.empty()) throw std::runtime_error(path + ": no results table");
  return table;
}

// The cell of a key column ("4") or a value with its interval ("0.71 [0.7, 0.72]": "0.71").
std::string keyCell(const std::string& cell) { return cell.substr(0, cell.find(" [")); }

std::vector<std::pair<std::string, std::string>> parsePairs(const std::string& text,
                                                            const std::string& option,
                                                            const std::string& where) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& item : split(text, ',')) {
    const std::size_t colon = item.find(':');
    if (colon == std::string::npos || colon == 0) {
      throw ConfigError(Location{where, 0, 0}, option,
                        "expected key:value[,key:value...], got \"" + text + "\"");
    }
    out.emplace_back(item.substr(0, colon), item.substr(colon + 1));
  }
  return out;
}

std::string columnList(const ReportTable& table) {
  std::string out;
  for (const std::string& h : table.header) out += (out.empty() ? "" : ", ") + h;
  return out;
}

// The rows of `table` whose key cells match every (column, value) of `where_pairs`.
std::vector<std::vector<std::string>> selectRows(
    const ReportTable& table, const std::vector<std::pair<std::string, std::string>>& where_pairs,
    const std::string& where) {
  std::vector<std::vector<std::string>> out;
  for (const auto& row : table.rows) {
    bool keep = true;
    for (const auto& [key, value] : where_pairs) {
      const int c = table.column(key);
      if (c < 0) {
        throw ConfigError(Location{where, 0, 0}, "where",
                          "no column \"" + key + "\" (columns: " + columnList(table) + ")");
      }
      keep = keep && static_cast<std::size_t>(c) < row.size() &&
             sameText(keyCell(row[static_cast<std::size_t>(c)]), value);
    }
    if (keep) out.push_back(row);
  }
  return out;
}

// Column indices to show: each named column, followed by its "thesis" column if there is one.
std::vector<int> selectColumns(const ReportTable& table, const std::string& columns,
                               const std::string& where) {
  std::vector<int> out;
  if (columns.empty()) {
    for (std::size_t c = 0; c < table.header.size(); ++c) out.push_back(static_cast<int>(c));
    return out;
  }
  for (const std::string& name : split(columns, ',')) {
    const int c = table.column(name);
    if (c < 0) {
      throw ConfigError(Location{where, 0, 0}, "columns",
                        "no column \"" + name + "\" (columns: " + columnList(table) + ")");
    }
    out.push_back(c);
    if (const int t = table.column("thesis " + name); t >= 0) out.push_back(t);
  }
  return out;
}

std::string markdownTable(const std::vector<std::string>& header,
                          const std::vector<std::vector<std::string>>& rows) {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on `md += " " + f() + " |"`.
  std::string md = "|";
  auto cells = [&md](const std::vector<std::string>& fields) {
    for (const std::string& f : fields) md.append(" ").append(cellText(f)).append(" |");
    md.append("\n");
  };
  cells(header);
  md += "|";
  for (std::size_t i = 0; i < header.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& row : rows) {
    md += "|";
    cells(row);
  }
  return md;
}

std::string wallText(double seconds) {
  char buffer[32];
  if (seconds < 120.0) {
    std::snprintf(buffer, sizeof(buffer), "%.1f s", seconds);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%.1f min", seconds / 60.0);
  }
  return buffer;
}

std::string shortCommit(const std::string& commit) {
  const std::size_t plus = commit.find('+');
  const std::string hash = commit.substr(0, plus);
  const std::string rest = plus == std::string::npos ? "" : commit.substr(plus);
  return (hash.size() > 12 ? hash.substr(0, 12) : hash) + rest;
}

std::string provenanceLine(const Provenance& p) {
  return "Made by `" + p.command + "` (seed " + std::to_string(p.seed) + ", " +
         std::to_string(p.trials_per_cell) + " trials per cell; config " + p.config_hash +
         ") at commit `" + shortCommit(p.git_commit) + "` on " + p.host + " (" + p.cpu_model +
         "), " + p.date_utc.substr(0, 10) + ", " + wallText(p.wall_s) + " wall, " +
         wallText(p.cpu_s) + " CPU.";
}

std::string placeholder(const std::string& root, const std::string& name,
                        const std::string& config) {
  std::string cfg = config;
  if (cfg.empty()) {
    cfg = fs::exists(fs::path(root) / "configs" / (name + ".yaml")) ? "configs/" + name + ".yaml"
                                                                    : "CONFIG";
  }
  return "_Not recorded yet: `ttlab run " + cfg + " --out " + kResultsDir + "/" + name +
         "`, then `ttlab docs`._\n";
}

std::string renderResult(const std::string& root, const std::string& doc_file, const Spec& spec,
                         const std::string& where, bool* is_placeholder) {
  allowOptions(spec, {"columns", "where", "config"}, where);
  const std::string dir = std::string(kResultsDir) + "/" + spec.name;
  const fs::path report = fs::path(root) / dir / "REPORT.md";
  const auto config = spec.options.find("config");
  if (!fs::exists(report)) {
    *is_placeholder = true;
    return placeholder(root, spec.name, config == spec.options.end() ? "" : config->second);
  }
  const ReportTable table = parseReport(report.string());
  const auto columns = spec.options.find("columns");
  const std::vector<int> shown =
      selectColumns(table, columns == spec.options.end() ? "" : columns->second, where);
  const auto where_opt = spec.options.find("where");
  const auto rows = selectRows(table,
                               where_opt == spec.options.end()
                                   ? std::vector<std::pair<std::string, std::string>>{}
                                   : parsePairs(where_opt->second, "where", where),
                               where);
  std::vector<std::string> header;
  for (int c : shown) header.push_back(table.header[static_cast<std::size_t>(c)]);
  std::vector<std::vector<std::string>> cells;
  for (const auto& row : rows) {
    std::vector<std::string> line;
    for (int c : shown) line.push_back(static_cast<std::size_t>(c) < row.size() ? row[c] : "");
    cells.push_back(std::move(line));
  }
  std::string md;
  if (!table.description.empty()) md += "**" + table.description + ".** ";
  if (!table.reference.empty()) md += "Reference values: " + table.reference + ". ";
  md += "Ours: mean or rate [95% interval].\n\n" + markdownTable(header, cells) + "\n";
  const fs::path provenance = fs::path(root) / dir / "provenance.json";
  if (fs::exists(provenance)) md += provenanceLine(readProvenance(provenance.string())) + " ";
  md += "Full result: [" + dir + "/](" + relativeLink(doc_file, dir + "/REPORT.md") + ").\n";
  return md;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::string number4(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.4g", v);
  return buffer;
}

// The repetitions of one benchmark.
struct BenchRuns {
  std::string unit;
  std::vector<double> real;
  std::vector<double> cpu;
  std::map<std::string, std::vector<double>> counters;
};

bool isCounter(const std::string& key) {
  static const std::set<std::string> kStandard = {"name",
                                                  "family_index",
                                                  "per_family_instance_index",
                                                  "run_name",
                                                  "run_type",
                                                  "repetitions",
                                                  "repetition_index",
                                                  "threads",
                                                  "iterations",
                                                  "real_time",
                                                  "cpu_time",
                                                  "time_unit",
                                                  "aggregate_name",
                                                  "aggregate_unit",
                                                  "error_occurred",
                                                  "error_message",
                                                  "label"};
  return kStandard.count(key) == 0;
}

// Benchmarks in file order with their repetitions; aggregates are recomputed from the
// repetitions, so files with or without them give the same table.
std::vector<std::pair<std::string, BenchRuns>> benchRuns(const nlohmann::json& j,
                                                         const std::string& filter) {
  std::vector<std::pair<std::string, BenchRuns>> out;
  for (const auto& b : j.at("benchmarks")) {
    if (b.value("run_type", "iteration") != "iteration") continue;
    const std::string name = b.value("run_name", b.at("name").get<std::string>());
    if (!filter.empty() && name.find(filter) == std::string::npos) continue;
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& e) { return e.first == name; });
    if (it == out.end()) it = out.insert(out.end(), {name, BenchRuns{}});
    it->second.unit = b.value("time_unit", "ns");
    it->second.real.push_back(b.at("real_time").get<double>());
    it->second.cpu.push_back(b.at("cpu_time").get<double>());
    for (const auto& [key, value] : b.items()) {
      if (isCounter(key) && value.is_number())
        it->second.counters[key].push_back(value.get<double>());
    }
  }
  return out;
}

std::string benchContextLine(const nlohmann::json& context, std::size_t repetitions) {
  auto text = [&](const char* key) {
    if (!context.contains(key)) return std::string("unknown");
    return context[key].is_string() ? context[key].get<std::string>() : context[key].dump();
  };
  return "Medians of " + std::to_string(repetitions) + " repetitions; made by `" + text("command") +
         "` at commit `" + shortCommit(text("git_commit")) + "` on " + text("host_name") + " (" +
         text("cpu_model") + ", " + text("num_cpus") + " CPUs), " + text("date").substr(0, 10) +
         ".";
}

std::string renderBench(const std::string& root, const std::string& doc_file, const Spec& spec,
                        const std::string& where, bool* is_placeholder) {
  allowOptions(spec, {"filter"}, where);
  const std::string file = std::string(kResultsDir) + "/" + spec.name + ".json";
  const fs::path path = fs::path(root) / file;
  if (!fs::exists(path)) {
    *is_placeholder = true;
    return "_Not recorded yet: `experiments/bench/record.sh " + spec.name.substr(6) +
           "`, then `ttlab docs`._\n";
  }
  const auto filter = spec.options.find("filter");
  nlohmann::json j;
  std::vector<std::pair<std::string, BenchRuns>> runs;
  try {
    j = nlohmann::json::parse(readFile(path.string()));
    runs = benchRuns(j, filter == spec.options.end() ? "" : filter->second);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + ": not Google Benchmark JSON: " + e.what());
  }
  std::vector<std::string> counters;
  for (const auto& [name, r] : runs) {
    for (const auto& [key, values] : r.counters) {
      if (std::find(counters.begin(), counters.end(), key) == counters.end())
        counters.push_back(key);
    }
  }
  std::vector<std::string> header = {"benchmark", "real time", "CPU time", "CPU time range"};
  for (const std::string& c : counters) header.push_back(c);
  std::vector<std::vector<std::string>> rows;
  std::size_t repetitions = 0;
  for (const auto& [name, r] : runs) {
    repetitions = std::max(repetitions, r.cpu.size());
    const auto [lo, hi] = std::minmax_element(r.cpu.begin(), r.cpu.end());
    std::vector<std::string> row = {
        std::string("`").append(name).append("`"),
        number4(median(r.real)).append(" ").append(r.unit),
        number4(median(r.cpu)).append(" ").append(r.unit),
        std::string("[").append(number4(*lo)).append(", ").append(number4(*hi)).append("]")};
    for (const std::string& c : counters) {
      const auto it = r.counters.find(c);
      row.push_back(it == r.counters.end() ? "" : number4(median(it->second)));
    }
    rows.push_back(std::move(row));
  }
  return markdownTable(header, rows) + "\n" +
         benchContextLine(j.value("context", nlohmann::json::object()), repetitions) + " Raw: [" +
         file + "](" + relativeLink(doc_file, file) + ").\n";
}

// One row of headline.yaml: ours from a result folder (`result`) or from a benchmark
// (`bench`: an area's JSON, `benchmark`: one benchmark's name in it).
struct HeadlineRow {
  std::string artefact;
  std::string result;
  std::string bench;
  std::string benchmark;
  std::string config;
  std::vector<std::pair<std::string, std::string>> row;
  std::string column;
};

std::vector<HeadlineRow> readHeadline(const std::string& path) {
  const ConfigValue root = loadYamlFile(path);
  Params top(root, "");
  const ConfigValue* rows = top.raw("rows");
  if (rows == nullptr || !rows->isSequence()) top.fail("rows", "expected a list of rows");
  rejectUnreadKeys(root, "");
  std::vector<HeadlineRow> out;
  int i = 0;
  for (const ConfigValue& item : rows->items()) {
    const std::string key = "rows[" + std::to_string(i++) + "]";
    Params p(item, key);
    HeadlineRow h;
    h.artefact = p.string("artefact");
    h.bench = p.string("bench", "");
    if (h.bench.empty()) {
      h.result = p.string("result");
    } else {
      h.benchmark = p.string("benchmark");
    }
    h.config = p.string("config");
    h.column = p.string("column");
    const ConfigValue* match = p.raw("row");
    if (match == nullptr || !match->isMap()) p.fail("row", "expected a map of key: value");
    for (const auto& [k, v] : match->entries()) h.row.emplace_back(k, v.toFlowString());
    rejectUnreadKeys(item, key);
    out.push_back(std::move(h));
  }
  return out;
}

// The thesis value of a headline row from its config's reference: rows, or "".
std::string thesisFromConfig(const std::string& root, const HeadlineRow& h) {
  const ConfigValue config = loadYamlFile((fs::path(root) / h.config).string());
  const ConfigValue* reference = config.find("reference");
  if (reference == nullptr) return "";
  std::vector<std::string> columns;
  std::vector<std::string> fields;
  for (const auto& [k, v] : h.row) {
    columns.push_back(k);
    fields.push_back(v);
  }
  for (const ConfigValue* r : matchingReferenceRows(*reference, columns, fields, columns)) {
    if (const ConfigValue* v = r->find(h.column); v != nullptr) return v->toFlowString();
  }
  return "";
}

// Ours of a benchmark row: the median CPU time of its repetitions in ms, and their range.
std::vector<std::string> benchHeadlineCells(const std::string& root, const std::string& doc_file,
                                            const HeadlineRow& h, const std::string& where) {
  const std::string file = std::string(kResultsDir) + "/bench/" + h.bench + ".json";
  const fs::path path = fs::path(root) / file;
  const std::string thesis = thesisFromConfig(root, h);
  if (!fs::exists(path)) return {h.artefact, thesis, "not recorded yet", "—"};
  std::vector<std::pair<std::string, BenchRuns>> runs;
  try {
    runs = benchRuns(nlohmann::json::parse(readFile(path.string())), h.benchmark);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + ": not Google Benchmark JSON: " + e.what());
  }
  const auto it = std::find_if(runs.begin(), runs.end(),
                               [&](const auto& r) { return r.first == h.benchmark; });
  if (it == runs.end()) {
    throw ConfigError(Location{where, 0, 0}, "benchmark",
                      file + " has no benchmark \"" + h.benchmark + "\"");
  }
  const std::map<std::string, double> kToMs = {{"ns", 1e-6}, {"us", 1e-3}, {"ms", 1.0}, {"s", 1e3}};
  const auto unit = kToMs.find(it->second.unit);
  if (unit == kToMs.end()) {
    throw std::runtime_error(path.string() + ": unknown time_unit \"" + it->second.unit + "\"");
  }
  const std::vector<double>& cpu = it->second.cpu;
  const auto [lo, hi] = std::minmax_element(cpu.begin(), cpu.end());
  return {h.artefact, thesis,
          number4(unit->second * median(cpu)) + " CPU, range [" + number4(unit->second * *lo) + ", " +
              number4(unit->second * *hi) + "]",
          "[" + h.bench + "](" + relativeLink(doc_file, file) + ")"};
}

std::vector<std::string> headlineCells(const std::string& root, const std::string& doc_file,
                                       const HeadlineRow& h, const std::string& where) {
  if (!h.bench.empty()) return benchHeadlineCells(root, doc_file, h, where);
  const std::string dir = std::string(kResultsDir) + "/" + h.result;
  const fs::path report = fs::path(root) / dir / "REPORT.md";
  std::string thesis = thesisFromConfig(root, h);
  if (!fs::exists(report)) return {h.artefact, thesis, "not recorded yet", "—"};
  const ReportTable table = parseReport(report.string());
  const auto rows = selectRows(table, h.row, where + ": headline " + h.result);
  const int c = table.column(h.column);
  if (c < 0) {
    throw ConfigError(Location{where, 0, 0}, "column",
                      dir + "/REPORT.md has no column \"" + h.column + "\"");
  }
  if (rows.size() != 1) {
    throw ConfigError(Location{where, 0, 0}, "row",
                      dir + "/REPORT.md has " + std::to_string(rows.size()) +
                          " rows matching the headline row of " + h.artefact + ", expected 1");
  }
  if (const int t = table.column("thesis " + h.column); t >= 0 && !rows[0][t].empty()) {
    thesis = rows[0][static_cast<std::size_t>(t)];
  }
  return {h.artefact, thesis, rows[0][static_cast<std::size_t>(c)],
          "[" + h.result + "](" + relativeLink(doc_file, dir + "/REPORT.md") + ")"};
}

std::string renderHeadline(const std::string& root, const std::string& doc_file, const Spec& spec,
                           const std::string& where) {
  allowOptions(spec, {}, where);
  const std::string path = (fs::path(root) / kResultsDir / "headline.yaml").string();
  std::vector<std::vector<std::string>> rows;
  for (const HeadlineRow& h : readHeadline(path)) {
    rows.push_back(headlineCells(root, doc_file, h, where));
  }
  return markdownTable({"thesis artefact", "thesis", "ours (95% interval)", "full result"}, rows);
}

}  // namespace

std::string renderDocsBlock(const std::string& root, const std::string& doc_file,
                            const std::string& spec_text, const std::string& where,
                            bool* placeholder) {
  bool is_placeholder = false;
  const Spec spec = parseSpec(spec_text, where);
  std::string out;
  if (spec.name == "headline") {
    out = renderHeadline(root, doc_file, spec, where);
  } else if (spec.name.rfind("bench/", 0) == 0) {
    out = renderBench(root, doc_file, spec, where, &is_placeholder);
  } else {
    out = renderResult(root, doc_file, spec, where, &is_placeholder);
  }
  if (placeholder != nullptr) *placeholder = is_placeholder;
  return out;
}

std::string regenerateDocs(const std::string& root, const std::string& doc_file,
                           const std::string& text, std::vector<DocsBlock>* blocks) {
  std::istringstream in(text);
  std::string out;
  std::string old_body;
  DocsBlock* open = nullptr;
  std::vector<DocsBlock> found;
  int line_no = 0;
  bool in_fence = false;  // Markers inside ``` code fences are examples, not blocks.
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const std::string where = doc_file + ":" + std::to_string(line_no) + ":1";
    const std::string t = trim(line);
    if (open == nullptr && t.rfind("```", 0) == 0) in_fence = !in_fence;
    if (in_fence) {
      out += line + "\n";
    } else if (t.rfind(kOpen, 0) == 0) {
      if (open != nullptr) {
        throw ConfigError(Location{where, 0, 0}, "results",
                          "block opened before the one at line " + std::to_string(open->line) +
                              " was closed (expected " + kClose + ")");
      }
      if (t.size() < std::string(kOpen).size() + 3 || t.substr(t.size() - 3) != "-->") {
        throw ConfigError(Location{where, 0, 0}, "results", "expected \"<!-- results:NAME -->\"");
      }
      found.push_back(
          {doc_file, line_no,
           trim(t.substr(std::string(kOpen).size(), t.size() - 3 - std::string(kOpen).size())),
           false, false});
      open = &found.back();
      old_body.clear();
      out += line + "\n";
    } else if (t == kClose) {
      if (open == nullptr) {
        throw ConfigError(Location{where, 0, 0}, "results", "closing marker without a block");
      }
      const std::string open_where = doc_file + ":" + std::to_string(open->line) + ":1";
      const std::string body =
          renderDocsBlock(root, doc_file, open->spec, open_where, &open->placeholder);
      open->stale = body != old_body;
      out += body + line + "\n";
      open = nullptr;
    } else if (open != nullptr) {
      old_body += line + "\n";
    } else {
      out += line + "\n";
    }
  }
  if (open != nullptr) {
    throw ConfigError(Location{doc_file + ":" + std::to_string(open->line) + ":1", 0, 0}, "results",
                      std::string("block never closed (expected ") + kClose + ")");
  }
  if (!text.empty() && text.back() != '\n' && !out.empty()) out.pop_back();
  blocks->insert(blocks->end(), found.begin(), found.end());
  return out;
}

std::vector<std::string> docsFiles(const std::string& root) {
  std::vector<std::string> out;
  if (fs::exists(fs::path(root) / "README.md")) out.push_back("README.md");
  auto skipped = [](const fs::path& dir) {
    const std::string name = dir.filename().string();
    return name.empty() || name[0] == '.' || name.rfind("build", 0) == 0;
  };
  for (const auto& top : fs::directory_iterator(root)) {
    if (!top.is_directory() || skipped(top.path())) continue;
    const std::string first = top.path().filename().string();
    if (fs::exists(top.path() / "README.md")) out.push_back(first + "/README.md");
    for (const auto& sub : fs::directory_iterator(top.path())) {
      const std::string second = first + "/" + sub.path().filename().string();
      if (!sub.is_directory() || skipped(sub.path()) || second == kResultsDir) continue;
      if (fs::exists(sub.path() / "README.md")) out.push_back(second + "/README.md");
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

DocsRun updateDocs(const std::string& root, bool check_only) {
  DocsRun run;
  for (const std::string& file : docsFiles(root)) {
    const std::string path = (fs::path(root) / file).string();
    const std::string text = readFile(path);
    const std::size_t first = run.blocks.size();
    const std::string updated = regenerateDocs(root, file, text, &run.blocks);
    if (updated == text) continue;
    // A block can only be stale if the text changed; the whole file is rewritten at once.
    bool any_stale = false;
    for (std::size_t b = first; b < run.blocks.size(); ++b)
      any_stale = any_stale || run.blocks[b].stale;
    if (!any_stale) continue;
    run.changed_files.push_back(file);
    if (!check_only) writeFileAtomically(path, updated);
  }
  return run;
}

}  // namespace ttlab::experiments
