// `ttlab promp train|predict|condition`: ProMPs on users' own demonstrations (thesis ch. 2).
//
// Demonstrations CSV: header `demo,t,<one column per DoF>`, rows grouped by demo (a demo's rows
// are contiguous), t in seconds, non-decreasing within a demo. An empty or "nan" DoF field is a
// missing sample. Malformed input (ragged rows, text in numbers, one-sample demos, zero
// duration, decreasing time) is an error naming file:line:column; nothing is written then.
//
// Model JSON ("format": "ttlab-promp-1"): basis {num_rbf, rbf_width, poly_degree, size},
// dofs (names), mu_w (KD, DoF-major), Sigma_w (KD x KD rows), Sigma_y (D x D rows), training
// {method, iterations, converged, log_likelihood per iteration, num_demos, num_samples,
// mean_duration_s}, and for conditioned models a `conditioned_on` list.
#include <CLI/CLI.hpp>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/promp/promp.h"
#include "core/check.h"
#include "core/promp/promp_learning.h"
#include "experiments/harness/atomic_file.h"
#include "experiments/harness/csv.h"
#include "experiments/cli/subcommand.h"

namespace ttlab::experiments {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "ttlab-promp-1";

struct DemoSet {
  std::vector<std::string> dof_names;
  std::vector<Demonstration> demos;
};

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

DemoSet readDemonstrations(const std::string& path) {
  const CsvTable table = readCsvFile(path);
  if (table.header.size() < 3 || table.header[0] != "demo" || table.header[1] != "t") {
    std::string got;
    for (std::size_t i = 0; i < table.header.size(); ++i) got += (i ? "," : "") + table.header[i];
    throw std::runtime_error(path + ":1:1: header must be demo,t,<dof columns>, got \"" + got +
                             "\"");
  }
  TTLAB_CHECK(!table.rows.empty(), "promp train", path, " has no demonstration rows");
  DemoSet set;
  set.dof_names.assign(table.header.begin() + 2, table.header.end());
  const int dofs = static_cast<int>(set.dof_names.size());
  // Group contiguous rows by demo label.
  struct Span {
    std::string label;
    std::size_t first, last;  // row indices, inclusive
  };
  std::vector<Span> spans;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const std::string& label = table.rows[r][0];
    if (!spans.empty() && spans.back().label == label) {
      spans.back().last = r;
      continue;
    }
    for (const Span& s : spans) {
      if (s.label == label) {
        throw std::runtime_error(where(table, r, 0) + ": column 'demo': rows of demo '" + label +
                                 "' are not contiguous (it also appears on line " +
                                 std::to_string(table.row_lines[s.first]) + ")");
      }
    }
    spans.push_back({label, r, r});
  }
  for (const Span& s : spans) {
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
      demo.t_s[i] = csvNumber(table, r, 1);
      if (i > 0 && demo.t_s[i] < demo.t_s[i - 1]) {
        throw std::runtime_error(where(table, r, 1) + ": column 't': time decreases from " +
                                 formatNumber(demo.t_s[i - 1]) + " to " +
                                 formatNumber(demo.t_s[i]) + " within demo '" + s.label + "'");
      }
      for (int d = 0; d < dofs; ++d) {
        const std::string& text = table.rows[r][static_cast<std::size_t>(d + 2)];
        demo.y(i, d) = isMissing(text) ? std::numeric_limits<double>::quiet_NaN()
                                       : csvNumber(table, r, d + 2);
      }
    }
    if (demo.t_s[n - 1] <= demo.t_s[0]) {
      throw std::runtime_error(where(table, s.last, 1) + ": column 't': demo '" + s.label +
                               "' has zero duration (t = " + formatNumber(demo.t_s[0]) +
                               " on all its rows)");
    }
    set.demos.push_back(std::move(demo));
  }
  return set;
}

json matrixJson(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

json vectorJson(const Eigen::VectorXd& v) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

// A loaded model: the ProMP plus the JSON it came from (names, stats, history are kept).
struct ModelFile {
  json doc;
  std::vector<std::string> dof_names;
  std::unique_ptr<ProMP> promp;
};

const json& field(const json& doc, const std::string& key, const std::string& path) {
  if (!doc.is_object() || !doc.contains(key)) {
    throw std::runtime_error(path + ": model has no '" + key + "'");
  }
  return doc.at(key);
}

Eigen::MatrixXd matrixFrom(const json& j, int rows, int cols, const std::string& name,
                           const std::string& path) {
  if (!j.is_array() || static_cast<int>(j.size()) != rows) {
    throw std::runtime_error(path + ": '" + name + "' must have " + std::to_string(rows) + " rows");
  }
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i) {
    if (!j[i].is_array() || static_cast<int>(j[i].size()) != cols) {
      throw std::runtime_error(path + ": '" + name + "' row " + std::to_string(i) + " must have " +
                               std::to_string(cols) + " numbers");
    }
    for (int c = 0; c < cols; ++c) m(i, c) = j[i][c].get<double>();
  }
  return m;
}

ModelFile loadModel(const std::string& path) {
  ModelFile model;
  try {
    model.doc = json::parse(readFile(path));
  } catch (const json::parse_error& e) {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
  try {
    if (field(model.doc, "format", path) != kFormat) {
      throw std::runtime_error(path + ": format is not " + std::string(kFormat));
    }
    const json& b = field(model.doc, "basis", path);
    const BasisFunctions basis({.num_rbf = field(b, "num_rbf", path).get<int>(),
                                .rbf_width = field(b, "rbf_width", path).get<double>(),
                                .poly_degree = field(b, "poly_degree", path).get<int>()});
    model.dof_names = field(model.doc, "dofs", path).get<std::vector<std::string>>();
    const int dofs = static_cast<int>(model.dof_names.size());
    const int n = basis.size() * dofs;
    const std::vector<double> mu = field(model.doc, "mu_w", path).get<std::vector<double>>();
    if (static_cast<int>(mu.size()) != n) {
      throw std::runtime_error(path + ": 'mu_w' has " + std::to_string(mu.size()) +
                               " entries, expected " + std::to_string(n));
    }
    model.promp = std::make_unique<ProMP>(
        basis, dofs, Eigen::Map<const Eigen::VectorXd>(mu.data(), n),
        matrixFrom(field(model.doc, "Sigma_w", path), n, n, "Sigma_w", path),
        matrixFrom(field(model.doc, "Sigma_y", path), dofs, dofs, "Sigma_y", path));
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": malformed model: " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": invalid model: " + e.what());
  }
  return model;
}

void setParameters(json& doc, const ProMP& p) {
  doc["mu_w"] = vectorJson(p.meanWeights());
  doc["Sigma_w"] = matrixJson(p.weightCov());
  doc["Sigma_y"] = matrixJson(p.noiseCov());
}

std::vector<double> parseList(const std::string& text, const std::string& option) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0' || !std::isfinite(v)) {
      throw std::invalid_argument(option + ": '" + item + "' is not a finite number");
    }
    out.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

struct TrainArgs {
  std::string demos, out, method = "map";
  int iterations = 0;
  double tolerance = 1e-4;
  int rbf = 3;
  double rbf_width = 0.25;
  int poly = 1;
};

int train(const TrainArgs& args) {
  const LearningMethod method = parseLearningMethod(args.method);
  const BasisFunctions basis(
      {.num_rbf = args.rbf, .rbf_width = args.rbf_width, .poly_degree = args.poly});
  const DemoSet set = readDemonstrations(args.demos);
  LearningReport report;
  const ProMP promp = learnProMP(
      basis, set.demos,
      {.method = method, .iterations = args.iterations, .tolerance = args.tolerance}, &report);
  json doc;
  doc["format"] = kFormat;
  doc["basis"] = {{"num_rbf", args.rbf},
                  {"rbf_width", args.rbf_width},
                  {"poly_degree", args.poly},
                  {"size", basis.size()},
                  {"definition",
                   "phi_k(z) = exp(-(z - k/(num_rbf-1))^2 / (2 rbf_width^2)), then z^0..z^poly"}};
  doc["dofs"] = set.dof_names;
  setParameters(doc, promp);
  doc["training"] = {{"method", args.method},
                     {"iterations", report.iterations},
                     {"converged", report.converged},
                     {"log_likelihood", report.log_likelihood},
                     {"num_demos", report.num_demos},
                     {"num_samples", report.num_samples},
                     {"mean_duration_s", report.mean_duration_s},
                     {"source", args.demos}};
  writeFileAtomically(args.out, doc.dump(1) + "\n");
  std::fprintf(stderr, "promp train: %d demos, %ld samples, %d iterations, log-likelihood %.6g -> %s\n",
               report.num_demos, report.num_samples, report.iterations,
               report.log_likelihood.back(), args.out.c_str());
  return 0;
}

int predict(const std::string& model_path, const std::string& z_text) {
  const ModelFile model = loadModel(model_path);
  const std::vector<double> zs = parseList(z_text, "--z");
  json out;
  out["z"] = zs;
  out["mean"] = json::array();
  out["cov"] = json::array();
  for (double z : zs) {
    const Gaussian g = model.promp->marginal(z);
    out["mean"].push_back(vectorJson(g.mean));
    out["cov"].push_back(matrixJson(g.cov));
  }
  std::cout << out.dump() << "\n";
  return 0;
}

struct PredictArgs {
  std::string model, z;
};

struct ConditionArgs {
  std::string model, out, q, q_cov;
  double z = 0.0;
};

int condition(const ConditionArgs& args) {
  ModelFile model = loadModel(args.model);
  const int dofs = model.promp->dofs();
  const std::vector<double> q = parseList(args.q, "--q");
  if (static_cast<int>(q.size()) != dofs) {
    throw std::invalid_argument("--q: " + std::to_string(q.size()) + " values, the model has " +
                                std::to_string(dofs) + " DoFs");
  }
  const Eigen::Map<const Eigen::VectorXd> target(q.data(), dofs);
  ProMP out = *model.promp;
  json record = {{"z", args.z}, {"q", q}};
  if (args.q_cov.empty()) {
    out = model.promp->conditionedJoint(args.z, Derivative::kPosition, 1.0, target);
  } else {
    const std::vector<double> c = parseList(args.q_cov, "--q-cov");
    Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(dofs, dofs);
    if (static_cast<int>(c.size()) == dofs) {
      for (int d = 0; d < dofs; ++d) cov(d, d) = c[d];
    } else if (static_cast<int>(c.size()) == dofs * dofs) {
      cov = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          c.data(), dofs, dofs);
    } else {
      throw std::invalid_argument("--q-cov: " + std::to_string(c.size()) + " values, expected " +
                                  std::to_string(dofs) + " (diagonal) or " +
                                  std::to_string(dofs * dofs) + " (row-major matrix)");
    }
    out = model.promp->conditionedJoint(args.z, Derivative::kPosition, 1.0, target, cov);
    record["q_cov"] = matrixJson(cov);
  }
  setParameters(model.doc, out);
  if (!model.doc.contains("conditioned_on")) model.doc["conditioned_on"] = json::array();
  model.doc["conditioned_on"].push_back(record);
  writeFileAtomically(args.out, model.doc.dump(1) + "\n");
  return 0;
}

[[maybe_unused]] const bool kGroup = registerSubcommandGroup(
    "promp", "Probabilistic movement primitives (thesis ch. 2): train, predict, condition");

TTLAB_REGISTER_SUBCOMMAND(
    "promp train", "Learn a ProMP from a demonstrations CSV (demo,t,<dofs>)",
    [](CLI::App& app) -> SubcommandAction {
      auto args = std::make_shared<TrainArgs>();
      app.add_option("--demos", args->demos, "Demonstrations CSV: demo,t,<one column per DoF>")
          ->required();
      app.add_option("--out", args->out, "Model JSON to write")->required();
      app.add_option("--method", args->method, "map | mle | mle-blockdiag | em-dirac | lsm")
          ->capture_default_str();
      auto* iterations =
          app.add_option("--iterations", args->iterations, "Run exactly N EM iterations")
              ->check(CLI::PositiveNumber);
      app.add_option("--tolerance", args->tolerance,
                     "Stop when the log-likelihood improves by less than this (nats)")
          ->check(CLI::PositiveNumber)
          ->excludes(iterations)
          ->capture_default_str();
      app.add_option("--rbf", args->rbf, "Number of RBFs K_rbf")->capture_default_str();
      app.add_option("--rbf-width", args->rbf_width, "RBF width w (phase units)")
          ->capture_default_str();
      app.add_option("--poly", args->poly, "Polynomial degree p (-1: none)")->capture_default_str();
      return [args] { return train(*args); };
    });

TTLAB_REGISTER_SUBCOMMAND(
    "promp predict", "Print the noise-free trajectory distribution at phases z as JSON",
    [](CLI::App& app) -> SubcommandAction {
      auto args = std::make_shared<PredictArgs>();
      app.add_option("model", args->model, "Model JSON")->required();
      app.add_option("--z", args->z, "Comma-separated phases, e.g. 0,0.25,0.5")->required();
      return [args] { return predict(args->model, args->z); };
    });

TTLAB_REGISTER_SUBCOMMAND(
    "promp condition", "Condition a ProMP on a joint state at phase z (eqs. 2.9-2.10)",
    [](CLI::App& app) -> SubcommandAction {
      auto args = std::make_shared<ConditionArgs>();
      app.add_option("model", args->model, "Model JSON")->required();
      app.add_option("--z", args->z, "Phase in [0, 1]")->required();
      app.add_option("--q", args->q, "Comma-separated target joint values (D)")->required();
      app.add_option("--q-cov", args->q_cov,
                     "Target covariance: D diagonal values or D*D row-major; omit for exact");
      app.add_option("--out", args->out, "Conditioned model JSON to write")->required();
      return [args] { return condition(*args); };
    });

}  // namespace
}  // namespace ttlab::experiments
