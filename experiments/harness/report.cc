#include "experiments/harness/report.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "experiments/harness/atomic_file.h"
#include "experiments/harness/params.h"

namespace ttlab::experiments {

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool sameValue(const std::string& a, const std::string& b) {
  double x = 0.0;
  double y = 0.0;
  if (parseNumber(a, &x) && parseNumber(b, &y)) return std::fabs(x - y) <= 1e-12 * (1.0 + std::fabs(x));
  return a == b;
}

std::string shortNumber(const std::string& field) {
  double x = 0.0;
  if (!parseNumber(field, &x)) return field;
  if (x == std::round(x) && std::fabs(x) < 1e9) {
    std::ostringstream out;
    out << static_cast<long long>(x);
    return out.str();
  }
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.4g", x);
  return buffer;
}

std::vector<std::string> matchKeys(const ConfigValue& reference,
                                   const std::vector<std::string>& key_columns) {
  std::vector<std::string> keys = key_columns;
  if (const ConfigValue* extra = reference.find("match"); extra != nullptr && extra->isSequence()) {
    for (const ConfigValue& k : extra->items()) keys.push_back(k.text());
  }
  return keys;
}

bool isMatchKey(const std::vector<std::string>& keys, const std::string& k) {
  return std::find(keys.begin(), keys.end(), k) != keys.end();
}

std::string fieldOf(const std::vector<std::string>& columns, const std::vector<std::string>& fields,
                    const std::string& name) {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return fields[i];
  }
  return "";
}

bool hasColumn(const std::vector<std::string>& columns, const std::string& name) {
  return std::find(columns.begin(), columns.end(), name) != columns.end();
}

std::string quoteGnuplot(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// Runs gnuplot on `script`; returns an error message or "".
std::string runGnuplot(const std::string& script_path) {
  const pid_t pid = ::fork();
  if (pid < 0) return "cannot start gnuplot";
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    ::execlp("gnuplot", "gnuplot", script_path.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
    return "gnuplot is not installed (apt-get install gnuplot-nox)";
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return "gnuplot failed on " + script_path;
  return "";
}

std::string scalarOr(const ConfigValue& plot, const std::string& key, const std::string& fallback) {
  const ConfigValue* v = plot.find(key);
  return v != nullptr && v->isScalar() ? v->text() : fallback;
}

// A plot's keys (report.h); `error` is non-empty if they do not fit the results.
struct PlotSpec {
  std::string file, x, y, style;
  std::vector<std::string> series;
  bool errorbars = false;
  std::string error;
};

PlotSpec readPlotSpec(const ConfigValue& plot, const ReportInput& input) {
  PlotSpec spec;
  spec.file = scalarOr(plot, "file", "");
  spec.x = scalarOr(plot, "x", "");
  spec.y = scalarOr(plot, "y", "");
  if (spec.file.empty() || spec.x.empty() || spec.y.empty()) {
    spec.error = "a plot needs file, x and y";
    return spec;
  }
  for (const std::string& c : {spec.x, spec.y}) {
    if (!hasColumn(input.columns, c)) {
      spec.error = plot.where().str() + ": plots: " + spec.file + ": no column '" + c +
                   "' in results.csv";
      return spec;
    }
  }
  if (const ConfigValue* s = plot.find("series"); s != nullptr) {
    if (s->isScalar()) spec.series.push_back(s->text());
    for (const ConfigValue& item : s->items()) spec.series.push_back(item.text());
  }
  for (const std::string& c : spec.series) {
    if (!hasColumn(input.columns, c)) {
      spec.error = plot.where().str() + ": plots: " + spec.file + ": no series column '" + c + "'";
      return spec;
    }
  }
  spec.errorbars = scalarOr(plot, "errorbars", "true") == "true" &&
                   hasColumn(input.columns, spec.y + "_ci95_lo") &&
                   hasColumn(input.columns, spec.y + "_ci95_hi");
  spec.style = scalarOr(plot, "style", "linespoints");
  return spec;
}

// Points (x, y[, y_lo, y_hi]) per series label, labels in first-appearance order.
struct PlotSeries {
  std::vector<std::string> labels;
  std::map<std::string, std::vector<std::vector<std::string>>> points;
};

PlotSeries resultSeries(const PlotSpec& spec, const ReportInput& input, bool* numeric_x) {
  PlotSeries out;
  for (const auto& fields : input.rows) {
    std::string label;
    for (const std::string& c : spec.series) {
      label += (label.empty() ? "" : ", ") + c + "=" + fieldOf(input.columns, fields, c);
    }
    if (label.empty()) label = spec.y;
    if (!out.points.count(label)) out.labels.push_back(label);
    double yv = 0.0;
    if (!parseNumber(fieldOf(input.columns, fields, spec.y), &yv)) continue;
    std::vector<std::string> point = {fieldOf(input.columns, fields, spec.x),
                                      fieldOf(input.columns, fields, spec.y)};
    if (spec.errorbars) {
      point.push_back(fieldOf(input.columns, fields, spec.y + "_ci95_lo"));
      point.push_back(fieldOf(input.columns, fields, spec.y + "_ci95_hi"));
    }
    out.points[label].push_back(point);
  }
  *numeric_x = true;
  for (const auto& [label, points] : out.points) {
    for (const auto& p : points) {
      double v = 0.0;
      *numeric_x = *numeric_x && parseNumber(p[0], &v);
    }
  }
  return out;
}

// The reference rows with the plot's x, y and series keys (a missing match key drops the row).
PlotSeries referenceSeries(const PlotSpec& spec, const ReportInput& input,
                           const std::vector<std::string>& match_keys) {
  PlotSeries out;
  if (input.reference == nullptr) return out;
  const ConfigValue* rows = input.reference->find("rows");
  if (rows == nullptr) return out;
  for (const ConfigValue& r : rows->items()) {
    const ConfigValue* yv = r.find(spec.y);
    const ConfigValue* xv = r.find(spec.x);
    if (yv == nullptr || xv == nullptr) continue;
    std::string label;
    bool complete = true;
    for (const std::string& c : spec.series) {
      const ConfigValue* sv = r.find(c);
      if (sv == nullptr) {
        complete = complete && !isMatchKey(match_keys, c);
        continue;
      }
      label += (label.empty() ? "" : ", ") + c + "=" + sv->text();
    }
    if (!complete) continue;
    label = "thesis" + (label.empty() ? std::string() : " " + label);
    if (!out.points.count(label)) out.labels.push_back(label);
    out.points[label].push_back({xv->text(), yv->text()});
  }
  return out;
}

void sortByX(bool numeric_x, std::vector<std::vector<std::string>>* points) {
  if (!numeric_x) return;
  std::stable_sort(points->begin(), points->end(), [](const auto& a, const auto& b) {
    double xa = 0.0;
    double xb = 0.0;
    parseNumber(a[0], &xa);
    parseNumber(b[0], &xb);
    return xa < xb;
  });
}

// Appends the series' data blocks to `data` and their plot clauses to `plot_cmd`.
void addResultBlocks(const PlotSpec& spec, PlotSeries* results, bool numeric_x,
                     const std::string& data_path, int* block, std::string* data,
                     std::string* plot_cmd) {
  const std::string gp_style = spec.style == "boxes" ? "boxes" : spec.style;
  for (const std::string& label : results->labels) {
    auto& points = results->points[label];
    if (points.empty()) continue;
    sortByX(numeric_x, &points);
    for (const auto& p : points) {
      for (std::size_t i = 0; i < p.size(); ++i) *data += (i ? " " : "") + (p[i].empty() ? "NaN" : p[i]);
      *data += "\n";
    }
    *data += "\n\n";
    std::string using_cols = numeric_x ? "1:2" : "0:2:xtic(1)";
    std::string with = gp_style;
    if (spec.errorbars && numeric_x && spec.style != "boxes") {
      using_cols = "1:2:3:4";
      with = spec.style == "points" ? "yerrorbars" : "yerrorlines";
    }
    *plot_cmd += std::string(plot_cmd->empty() ? "plot " : ", ") + quoteGnuplot(data_path) +
                 " index " + std::to_string((*block)++) + " using " + using_cols + " with " +
                 with + " title " + quoteGnuplot(label);
  }
}

void addReferenceBlocks(PlotSeries* reference, bool numeric_x, const std::string& data_path,
                        int* block, std::string* data, std::string* plot_cmd) {
  for (const std::string& label : reference->labels) {
    std::vector<std::vector<std::string>> rows = reference->points[label];
    sortByX(numeric_x, &rows);
    double v = 0.0;
    bool ok = numeric_x;
    for (const auto& r : rows) ok = ok && parseNumber(r[0], &v) && parseNumber(r[1], &v);
    if (!ok) continue;
    for (const auto& r : rows) *data += r[0] + " " + r[1] + "\n";
    *data += "\n\n";
    *plot_cmd += std::string(plot_cmd->empty() ? "plot " : ", ") + quoteGnuplot(data_path) +
                 " index " + std::to_string((*block)++) +
                 " using 1:2 with linespoints dt 2 title " + quoteGnuplot(label);
  }
}

// Writes the gnuplot script and renders the PNG; returns gnuplot's error, if any.
std::string renderPlot(const ConfigValue& plot, const PlotSpec& spec, const ReportInput& input,
                       const std::string& out_dir, const std::string& stem,
                       const std::string& plot_cmd) {
  // gnuplot writes the PNG itself: a unique temporary, renamed over the plot when complete.
  const std::string png_tmp = uniqueTemporaryPath(out_dir + "/" + spec.file) + ".png";
  std::ostringstream gp;
  gp << "set terminal pngcairo size 960,640 noenhanced font 'Sans,11'\n";
  gp << "set output " << quoteGnuplot(png_tmp) << "\n";
  gp << "set title " << quoteGnuplot(scalarOr(plot, "title", input.title + ": " + spec.y)) << "\n";
  gp << "set xlabel " << quoteGnuplot(scalarOr(plot, "xlabel", spec.x)) << "\n";
  gp << "set ylabel " << quoteGnuplot(scalarOr(plot, "ylabel", spec.y)) << "\n";
  gp << "set grid\nset key outside right top\n";
  if (spec.style == "boxes") gp << "set style fill solid 0.5\nset boxwidth 0.9 relative\n";
  if (scalarOr(plot, "logx", "false") == "true") gp << "set logscale x\n";
  if (scalarOr(plot, "logy", "false") == "true") gp << "set logscale y\n";
  gp << plot_cmd << "\n";
  const std::string script_path = out_dir + "/" + stem + ".gp";
  writeFileAtomically(script_path, gp.str());
  const std::string error = runGnuplot(script_path);
  if (!error.empty()) {
    std::filesystem::remove(png_tmp);
    return error;
  }
  std::filesystem::rename(png_tmp, out_dir + "/" + spec.file);
  return "";
}

std::string drawPlot(const ConfigValue& plot, const ReportInput& input, const std::string& out_dir,
                     const std::vector<std::string>& match_keys) {
  const PlotSpec spec = readPlotSpec(plot, input);
  if (!spec.error.empty()) return spec.error;
  bool numeric_x = true;
  PlotSeries results = resultSeries(spec, input, &numeric_x);
  PlotSeries reference;
  if (scalarOr(plot, "reference", "true") == "true") {
    reference = referenceSeries(spec, input, match_keys);
  }
  const std::string stem = std::filesystem::path(spec.file).stem().string();
  const std::string data_path = out_dir + "/" + stem + ".dat";
  std::string data, plot_cmd;
  int block = 0;
  addResultBlocks(spec, &results, numeric_x, data_path, &block, &data, &plot_cmd);
  addReferenceBlocks(&reference, numeric_x, data_path, &block, &data, &plot_cmd);
  if (plot_cmd.empty()) return "plots: " + spec.file + ": no finite values of " + spec.y + " to draw";
  writeFileAtomically(data_path, data);
  return renderPlot(plot, spec, input, out_dir, stem, plot_cmd);
}

}  // namespace

std::vector<const ConfigValue*> matchingReferenceRows(const ConfigValue& reference,
                                                      const std::vector<std::string>& columns,
                                                      const std::vector<std::string>& fields,
                                                      const std::vector<std::string>& key_columns) {
  std::vector<const ConfigValue*> out;
  const ConfigValue* rows = reference.find("rows");
  if (rows == nullptr) return out;
  const std::vector<std::string> keys = matchKeys(reference, key_columns);
  for (const ConfigValue& r : rows->items()) {
    bool match = true;
    for (const auto& [k, v] : r.entries()) {
      if (!isMatchKey(keys, k)) continue;
      if (!hasColumn(columns, k) || !sameValue(v.toFlowString(), fieldOf(columns, fields, k))) {
        match = false;
        break;
      }
    }
    if (match) out.push_back(&r);
  }
  return out;
}

namespace {

// The reference rows' value columns (not match keys), in first-appearance order.
std::vector<std::string> referenceColumns(const ReportInput& input,
                                          const std::vector<std::string>& keys) {
  std::vector<std::string> ref_columns;
  if (input.reference == nullptr) return ref_columns;
  if (const ConfigValue* rows = input.reference->find("rows"); rows != nullptr) {
    for (const ConfigValue& r : rows->items()) {
      for (const auto& [k, v] : r.entries()) {
        if (isMatchKey(keys, k)) continue;
        if (std::find(ref_columns.begin(), ref_columns.end(), k) == ref_columns.end()) {
          ref_columns.push_back(k);
        }
      }
    }
  }
  return ref_columns;
}

// The results table: `shown` columns with their intervals folded in, each reference column
// ("thesis c") after its own column or, without one, at the end.
void writeResultsTable(const ReportInput& input, const std::vector<std::string>& shown,
                       const std::vector<std::string>& ref_columns, std::ostringstream& md) {
  const auto isRef = [&](const std::string& c) {
    return std::find(ref_columns.begin(), ref_columns.end(), c) != ref_columns.end();
  };
  std::vector<std::string> header;
  for (const std::string& c : shown) {
    header.push_back(c);
    if (isRef(c)) header.push_back("thesis " + c);
  }
  for (const std::string& c : ref_columns) {
    if (!hasColumn(shown, c)) header.push_back("thesis " + c);
  }
  md << "|";
  for (const std::string& h : header) md << " " << h << " |";
  md << "\n|";
  for (std::size_t i = 0; i < header.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& fields : input.rows) {
    std::vector<const ConfigValue*> refs;
    if (input.reference != nullptr) {
      refs = matchingReferenceRows(*input.reference, input.columns, fields, input.key_columns);
    }
    auto refValue = [&](const std::string& c) -> std::string {
      for (const ConfigValue* r : refs) {
        if (const ConfigValue* v = r->find(c); v != nullptr) return shortNumber(v->toFlowString());
      }
      return "";
    };
    md << "|";
    for (const std::string& c : shown) {
      std::string cell = shortNumber(fieldOf(input.columns, fields, c));
      const std::string lo = fieldOf(input.columns, fields, c + "_ci95_lo");
      const std::string hi = fieldOf(input.columns, fields, c + "_ci95_hi");
      if (!lo.empty() && !hi.empty()) cell += " [" + shortNumber(lo) + ", " + shortNumber(hi) + "]";
      md << " " << cell << " |";
      if (isRef(c)) md << " " << refValue(c) << " |";
    }
    for (const std::string& c : ref_columns) {
      if (!hasColumn(shown, c)) md << " " << refValue(c) << " |";
    }
    md << "\n";
  }
}

}  // namespace

std::vector<std::string> writeReport(const ReportInput& input, const std::string& out_dir) {
  std::ostringstream md;
  md << "# " << input.title << "\n\n";
  if (!input.description.empty()) md << input.description << "\n\n";
  md << "Config `" << input.config_source << "`, seed " << input.seed << ", " << input.trials
     << " trials per cell, commit `" << input.git_commit << "`.\n";
  md << "Intervals are 95%: Wilson for rates, Student t for means.\n\n";

  // Which columns are shown: key columns, then each value with its interval folded in.
  std::vector<std::string> shown;
  for (const std::string& c : input.columns) {
    if (endsWith(c, "_ci95_lo") || endsWith(c, "_ci95_hi")) continue;
    if (endsWith(c, "_std") && hasColumn(input.columns, c.substr(0, c.size() - 4))) continue;
    shown.push_back(c);
  }
  const std::vector<std::string> keys =
      input.reference != nullptr ? matchKeys(*input.reference, input.key_columns)
                                 : input.key_columns;
  if (input.reference != nullptr) {
    if (const ConfigValue* source = input.reference->find("source"); source != nullptr) {
      md << "Reference (\"thesis\" columns): " << source->toFlowString() << "\n\n";
    }
  }
  writeResultsTable(input, shown, referenceColumns(input, keys), md);

  std::vector<std::string> problems;
  if (input.plots != nullptr && input.plots->isSequence()) {
    md << "\n## Figures\n\n";
    for (const ConfigValue& plot : input.plots->items()) {
      const std::string problem = drawPlot(plot, input, out_dir, keys);
      const std::string file = scalarOr(plot, "file", "");
      if (problem.empty()) {
        md << "![" << scalarOr(plot, "title", file) << "](" << file << ")\n\n";
      } else {
        md << "- " << file << ": not drawn: " << problem << "\n";
        problems.push_back(file + ": " + problem);
      }
    }
  }
  writeFileAtomically(out_dir + "/REPORT.md", md.str());
  return problems;
}

}  // namespace ttlab::experiments
