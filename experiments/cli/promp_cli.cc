// `ttlab promp train|predict|condition`: ProMPs on users' own demonstrations (thesis ch. 2).
//
// The demonstrations CSV and the model JSON are described, and parsed, in
// experiments/lab/input_files.h; malformed input is an error naming file:line:column, and nothing
// is written then. The model's `training` record: {method, iterations, converged, log_likelihood
// per iteration, num_demos, num_samples, mean_duration_s, source}.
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
#include "experiments/lab/input_files.h"

namespace ttlab::experiments {
namespace {

using nlohmann::json;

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

PrompModel loadModel(const std::string& path) { return parsePrompModel(readFile(path), path); }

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
  const DemoSet set = parseDemonstrations(readFile(args.demos), args.demos);
  LearningReport report;
  const ProMP promp = learnProMP(
      basis, set.demos,
      {.method = method, .iterations = args.iterations, .tolerance = args.tolerance}, &report);
  json doc;
  doc["format"] = kPrompFormat;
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
  const PrompModel model = loadModel(model_path);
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
  PrompModel model = loadModel(args.model);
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
