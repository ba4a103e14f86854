#include "experiments/lab/input_files.h"

#include <Eigen/Eigenvalues>
#include <cctype>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include "experiments/harness/csv.h"

namespace ttlab::experiments {

namespace {

using nlohmann::json;

// Beyond this a value's square (summed over samples) leaves double's range.
constexpr double kMaxMagnitude = 1e100;

bool isMissing(const std::string& text) {
  std::string lower;
  for (char c : text) {
    if (!std::isspace(static_cast<unsigned char>(c))) lower += static_cast<char>(std::tolower(c));
  }
  return lower.empty() || lower == "nan";
}

std::string where(const CsvTable& table, std::size_t r, int col) {
  return table.source + ":" + std::to_string(table.row_lines.at(r)) + ":" + std::to_string(col + 1);
}

double boundedNumber(const CsvTable& table, std::size_t r, int col) {
  const double v = csvNumber(table, r, col);
  if (std::abs(v) > kMaxMagnitude) {
    throw std::runtime_error(where(table, r, col) + ": column '" + table.header[col] +
                             "': |value| " + formatNumber(v) + " is above 1e100");
  }
  return v;
}

// Contiguous rows of one demo label.
struct RowSpan {
  std::string label;
  std::size_t first, last;  // row indices, inclusive
};

std::vector<RowSpan> demoSpans(const CsvTable& table) {
  std::vector<RowSpan> spans;
  std::map<std::string, std::size_t> first_line;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const std::string& label = table.rows[r][0];
    if (!spans.empty() && spans.back().label == label) {
      spans.back().last = r;
      continue;
    }
    if (auto it = first_line.find(label); it != first_line.end()) {
      throw std::runtime_error(where(table, r, 0) + ": column 'demo': rows of demo '" + label +
                               "' are not contiguous (it also appears on line " +
                               std::to_string(table.row_lines[it->second]) + ")");
    }
    first_line.emplace(label, r);
    spans.push_back({label, r, r});
  }
  return spans;
}

Demonstration readDemo(const CsvTable& table, const RowSpan& s, int dofs) {
  const int n = static_cast<int>(s.last - s.first + 1);
  if (n < 2) {
    throw std::runtime_error(where(table, s.first, 0) + ": column 'demo': demo '" + s.label +
                             "' has 1 sample, expected >= 2");
  }
  Demonstration demo;
  demo.t_s.resize(n);
  demo.y.resize(n, dofs);
  for (int i = 0; i < n; ++i) {
    const std::size_t r = s.first + static_cast<std::size_t>(i);
    demo.t_s[i] = boundedNumber(table, r, 1);
    if (i > 0 && demo.t_s[i] < demo.t_s[i - 1]) {
      throw std::runtime_error(where(table, r, 1) + ": column 't': time decreases from " +
                               formatNumber(demo.t_s[i - 1]) + " to " + formatNumber(demo.t_s[i]) +
                               " within demo '" + s.label + "'");
    }
    for (int d = 0; d < dofs; ++d) {
      const std::string& text = table.rows[r][static_cast<std::size_t>(d + 2)];
      demo.y(i, d) = isMissing(text) ? std::numeric_limits<double>::quiet_NaN()
                                     : boundedNumber(table, r, d + 2);
    }
  }
  if (!(demo.t_s[n - 1] > demo.t_s[0])) {
    throw std::runtime_error(where(table, s.last, 1) + ": column 't': demo '" + s.label +
                             "' has zero duration (t = " + formatNumber(demo.t_s[0]) +
                             " on all its rows)");
  }
  return demo;
}

const json& field(const json& doc, const std::string& key, const std::string& source) {
  if (!doc.is_object() || !doc.contains(key)) {
    throw std::runtime_error(source + ": model has no '" + key + "'");
  }
  return doc.at(key);
}

// An integer field in [min, max]; a float or out-of-range value would be undefined as an int.
int integerField(const json& doc, const std::string& key, int min, int max,
                 const std::string& source) {
  const json& j = field(doc, key, source);
  if (!j.is_number_integer() || j.get<long long>() < min || j.get<long long>() > max) {
    throw std::runtime_error(source + ": '" + key + "' must be an integer in [" +
                             std::to_string(min) + ", " + std::to_string(max) + "], got " +
                             j.dump().substr(0, 40));
  }
  return static_cast<int>(j.get<long long>());
}

double finite(const json& j, const std::string& name, const std::string& source) {
  if (!j.is_number() || !std::isfinite(j.get<double>())) {
    throw std::runtime_error(source + ": '" + name + "' must hold finite numbers, got " +
                             j.dump().substr(0, 40));
  }
  return j.get<double>();
}

Eigen::MatrixXd matrixFrom(const json& j, int rows, int cols, const std::string& name,
                           const std::string& source) {
  if (!j.is_array() || static_cast<int>(j.size()) != rows) {
    throw std::runtime_error(source + ": '" + name + "' must have " + std::to_string(rows) +
                             " rows");
  }
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i) {
    if (!j[i].is_array() || static_cast<int>(j[i].size()) != cols) {
      throw std::runtime_error(source + ": '" + name + "' row " + std::to_string(i) +
                               " must have " + std::to_string(cols) + " numbers");
    }
    for (int c = 0; c < cols; ++c) m(i, c) = finite(j[i][c], name, source);
  }
  return m;
}

// A covariance must be symmetric positive semi-definite: a negative eigenvalue would give
// negative variances in every prediction. Tolerance: 1e-9 of the largest entry (round-off of
// the learning's sums). Eigenvalues rather than LDLT pivots: a learned Sigma_w of few
// demonstrations is singular, and the pivots after its rank are round-off whose size depends on
// the compiler's arithmetic, while a symmetric eigensolver is backward stable.
void checkCovariance(const Eigen::MatrixXd& m, const std::string& name, const std::string& source) {
  const double scale = std::max(1e-300, m.cwiseAbs().maxCoeff());
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    throw std::runtime_error(source + ": '" + name + "' is not symmetric");
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success || eig.eigenvalues().minCoeff() < -1e-9 * scale) {
    throw std::runtime_error(source + ": '" + name + "' is not positive semi-definite");
  }
}

}  // namespace

DemoSet parseDemonstrations(const std::string& text, const std::string& source) {
  const CsvTable table = parseCsv(text, source);
  if (table.header.size() < 3 || table.header[0] != "demo" || table.header[1] != "t") {
    std::string got;
    for (std::size_t i = 0; i < table.header.size(); ++i) got += (i ? "," : "") + table.header[i];
    throw std::runtime_error(source + ":1:1: header must be demo,t,<dof columns>, got \"" +
                             got.substr(0, 200) + "\"");
  }
  if (table.rows.empty()) throw std::runtime_error(source + ": no demonstration rows");
  DemoSet set;
  set.dof_names.assign(table.header.begin() + 2, table.header.end());
  const int dofs = static_cast<int>(set.dof_names.size());
  for (const RowSpan& s : demoSpans(table)) set.demos.push_back(readDemo(table, s, dofs));
  return set;
}

PrompModel parsePrompModel(const std::string& text, const std::string& source) {
  PrompModel model;
  try {
    model.doc = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for 1e999
    throw std::runtime_error(source + ": not valid JSON: " + e.what());
  }
  try {
    const json& format = field(model.doc, "format", source);
    if (!format.is_string() || format.get<std::string>() != kPrompFormat) {
      throw std::runtime_error(source + ": format is not " + std::string(kPrompFormat));
    }
    const json& b = field(model.doc, "basis", source);
    // Bounds far above any useful model's, so that K * D (and K D x K D) cannot overflow.
    const BasisFunctions basis({.num_rbf = integerField(b, "num_rbf", 0, 10000, source),
                                .rbf_width = finite(field(b, "rbf_width", source), "rbf_width",
                                                    source),
                                .poly_degree = integerField(b, "poly_degree", -1, 100, source)});
    model.dof_names = field(model.doc, "dofs", source).get<std::vector<std::string>>();
    if (model.dof_names.empty() || model.dof_names.size() > 1000) {
      throw std::runtime_error(source + ": 'dofs' must name 1 to 1000 degrees of freedom");
    }
    const int dofs = static_cast<int>(model.dof_names.size());
    const int n = basis.size() * dofs;
    const json& mu = field(model.doc, "mu_w", source);
    if (!mu.is_array() || static_cast<int>(mu.size()) != n) {
      throw std::runtime_error(source + ": 'mu_w' has " +
                               std::to_string(mu.is_array() ? mu.size() : 0) +
                               " entries, expected " + std::to_string(n));
    }
    Eigen::VectorXd mu_w(n);
    for (int i = 0; i < n; ++i) mu_w[i] = finite(mu[i], "mu_w", source);
    Eigen::MatrixXd sigma_w = matrixFrom(field(model.doc, "Sigma_w", source), n, n, "Sigma_w",
                                         source);
    Eigen::MatrixXd sigma_y = matrixFrom(field(model.doc, "Sigma_y", source), dofs, dofs,
                                         "Sigma_y", source);
    checkCovariance(sigma_w, "Sigma_w", source);
    model.promp = std::make_unique<ProMP>(basis, dofs, std::move(mu_w), std::move(sigma_w),
                                          std::move(sigma_y));
  } catch (const json::exception& e) {
    throw std::runtime_error(source + ": malformed model: " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(source + ": invalid model: " + e.what());
  }
  return model;
}

DetectionFrames parseDetections(const std::string& text, const std::string& source,
                                const vision::CameraRig& rig) {
  const CsvTable table = parseCsv(text, source);
  int col[4];
  const char* names[4] = {"frame", "camera", "u", "v"};
  for (int k = 0; k < 4; ++k) {
    col[k] = table.column(names[k]);
    if (col[k] < 0) {
      throw std::runtime_error(source + ":1: missing column '" + names[k] +
                               "' (expected frame,camera,u,v)");
    }
  }
  DetectionFrames frames;
  std::map<long long, std::set<int>> seen;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const std::string at = source + ":" + std::to_string(table.row_lines[r]);
    const double frame = csvNumber(table, r, col[0]);
    if (frame < 0 || frame != std::floor(frame) || frame > 9e15) {
      throw std::runtime_error(at + ": column 'frame': expected an integer >= 0, got \"" +
                               table.rows[r][col[0]].substr(0, 40) + "\"");
    }
    const std::string& camera = table.rows[r][col[1]];
    const int index = rig.find(camera);
    if (index < 0) {
      std::string known;
      for (const auto& c : rig.cameras) known += (known.empty() ? "" : ", ") + c.name();
      throw std::runtime_error(at + ": column 'camera': unknown camera \"" + camera.substr(0, 40) +
                               "\" (the rig has " + known + ")");
    }
    const double u = csvNumber(table, r, col[2]);
    const double v = csvNumber(table, r, col[3]);
    const auto id = static_cast<long long>(frame);
    if (!seen[id].insert(index).second) {
      throw std::runtime_error(at + ": camera \"" + camera + "\" appears twice in frame " +
                               std::to_string(id));
    }
    frames[id].push_back({index, u, v});
  }
  return frames;
}

}  // namespace ttlab::experiments
