#include "core/promp/promp_learning.h"

#include <cmath>
#include <cstdint>
#include <map>

#include "core/check.h"
#include "core/gaussian.h"

namespace ttlab {
namespace {

constexpr const char* kWhere = "learnProMP";

// Rows of all demonstrations with their (parameter-independent) basis values and which entries
// are observed. Missing patterns are shared across rows so per-pattern matrices are built once
// per iteration.
struct Dataset {
  int dofs = 0;
  int k = 0;
  std::vector<std::uint64_t> masks;  // distinct observed-entry masks
  struct Demo {
    std::vector<int> rows;                 // indices into row_* below
    std::vector<int> patterns;             // pattern ids present in this demo
    std::vector<Eigen::MatrixXd> grams;    // sum phi phi^T per present pattern
    std::vector<int> counts;               // rows per present pattern
  };
  std::vector<Demo> demos;
  Eigen::MatrixXd phi;                     // rows x K
  Eigen::MatrixXd y;                       // rows x D (NaN missing)
  std::vector<int> row_pattern;            // pattern id per row
  std::vector<int> row_demo_pattern;       // index into the demo's pattern list
  long num_rows = 0;
};

// Matrices of one missing pattern under the current Sigma_y (embedded in D x D, zeros at
// missing entries where that is the meaning):
//   precision: (Sigma_y)_oo^-1 embedded; h: E[eps | eps_o] = h eps_o (D x m);
//   schur: Cov[eps_m | eps_o] embedded.
struct PatternModel {
  std::vector<int> observed;
  Eigen::MatrixXd precision;
  Eigen::MatrixXd h;
  Eigen::MatrixXd schur;
  double log_det = 0.0;
};

Dataset buildDataset(const BasisFunctions& basis, const std::vector<PhasedDemonstration>& demos) {
  TTLAB_CHECK(!demos.empty(), kWhere, "no demonstrations");
  Dataset data;
  data.k = basis.size();
  data.dofs = static_cast<int>(demos.front().y.cols());
  TTLAB_CHECK(data.dofs >= 1 && data.dofs <= 64, kWhere, "demonstrations have ", data.dofs,
              " DoFs, expected 1..64");
  long total = 0;
  for (std::size_t n = 0; n < demos.size(); ++n) {
    const auto& demo = demos[n];
    TTLAB_CHECK(demo.y.cols() == data.dofs, kWhere, "demonstration ", n, " has ", demo.y.cols(),
                " DoFs, expected ", data.dofs);
    TTLAB_CHECK(demo.z.size() == demo.y.rows(), kWhere, "demonstration ", n, " has ",
                demo.z.size(), " phases for ", demo.y.rows(), " rows");
    TTLAB_CHECK(demo.z.allFinite(), kWhere, "demonstration ", n, " has non-finite phases");
    for (Eigen::Index t = 0; t < demo.y.rows(); ++t) {
      for (int d = 0; d < data.dofs; ++d) {
        TTLAB_CHECK(!std::isinf(demo.y(t, d)), kWhere, "demonstration ", n, " row ", t,
                    " DoF ", d, " is infinite (use NaN for missing)");
      }
    }
    total += demo.y.rows();
  }
  data.phi.resize(total, data.k);
  data.y.resize(total, data.dofs);
  std::map<std::uint64_t, int> pattern_ids;
  long row = 0;
  Eigen::VectorXd phi(data.k);
  for (std::size_t n = 0; n < demos.size(); ++n) {
    Dataset::Demo out;
    std::map<int, int> local;
    for (Eigen::Index t = 0; t < demos[n].y.rows(); ++t) {
      std::uint64_t mask = 0;
      for (int d = 0; d < data.dofs; ++d) {
        if (!std::isnan(demos[n].y(t, d))) mask |= (std::uint64_t{1} << d);
      }
      if (mask == 0) continue;  // an all-missing row carries no information
      auto [it, inserted] = pattern_ids.emplace(mask, static_cast<int>(data.masks.size()));
      if (inserted) data.masks.push_back(mask);
      auto [lit, linserted] = local.emplace(it->second, static_cast<int>(out.patterns.size()));
      if (linserted) {
        out.patterns.push_back(it->second);
        out.grams.push_back(Eigen::MatrixXd::Zero(data.k, data.k));
        out.counts.push_back(0);
      }
      basis.evaluate(demos[n].z[t], Derivative::kPosition, phi);
      data.phi.row(row) = phi.transpose();
      data.y.row(row) = demos[n].y.row(t);
      out.grams[lit->second].noalias() += phi * phi.transpose();
      out.counts[lit->second] += 1;
      data.row_pattern.push_back(it->second);
      data.row_demo_pattern.push_back(lit->second);
      out.rows.push_back(static_cast<int>(row));
      ++row;
    }
    TTLAB_CHECK(!out.rows.empty(), kWhere, "demonstration ", n, " has no observed samples");
    data.demos.push_back(std::move(out));
  }
  data.num_rows = row;
  data.phi.conservativeResize(row, data.k);
  data.y.conservativeResize(row, data.dofs);
  return data;
}

std::vector<PatternModel> patternModels(const Dataset& data, const Eigen::MatrixXd& sigma_y) {
  const int dofs = data.dofs;
  std::vector<PatternModel> models;
  for (std::uint64_t mask : data.masks) {
    PatternModel p;
    std::vector<int> missing;
    for (int d = 0; d < dofs; ++d) ((mask >> d) & 1 ? p.observed : missing).push_back(d);
    const int m = static_cast<int>(p.observed.size());
    Eigen::MatrixXd s_oo(m, m), s_mo(missing.size(), m);
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < m; ++j) s_oo(i, j) = sigma_y(p.observed[i], p.observed[j]);
      for (std::size_t j = 0; j < missing.size(); ++j) s_mo(j, i) = sigma_y(missing[j], p.observed[i]);
    }
    Eigen::LLT<Eigen::MatrixXd> llt(s_oo);
    TTLAB_CHECK(llt.info() == Eigen::Success, kWhere, "Sigma_y became singular");
    const Eigen::MatrixXd prec = llt.solve(Eigen::MatrixXd::Identity(m, m));
    p.log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
    p.precision.setZero(dofs, dofs);
    p.h.setZero(dofs, m);
    p.schur.setZero(dofs, dofs);
    for (int i = 0; i < m; ++i) {
      p.h(p.observed[i], i) = 1.0;
      for (int j = 0; j < m; ++j) p.precision(p.observed[i], p.observed[j]) = prec(i, j);
    }
    if (!missing.empty()) {
      const Eigen::MatrixXd gain = s_mo * prec;  // Sigma_mo Sigma_oo^-1
      Eigen::MatrixXd s_mm(missing.size(), missing.size());
      for (std::size_t i = 0; i < missing.size(); ++i)
        for (std::size_t j = 0; j < missing.size(); ++j) s_mm(i, j) = sigma_y(missing[i], missing[j]);
      const Eigen::MatrixXd schur = s_mm - gain * s_mo.transpose();
      for (std::size_t i = 0; i < missing.size(); ++i) {
        for (int j = 0; j < m; ++j) p.h(missing[i], j) = gain(i, j);
        for (std::size_t j = 0; j < missing.size(); ++j) p.schur(missing[i], missing[j]) = schur(i, j);
      }
    }
    models.push_back(std::move(p));
  }
  return models;
}

// E-step for all demonstrations: posterior of each w_n and the total marginal log-likelihood.
double expectationStep(const Dataset& data, const std::vector<PatternModel>& patterns,
                       const Eigen::VectorXd& mu_w, const Eigen::MatrixXd& sigma_w,
                       std::vector<LatentPosterior>& posteriors) {
  const int k = data.k;
  const int dofs = data.dofs;
  const Eigen::MatrixXd prior_sqrt = covarianceSquareRoot(sigma_w);
  posteriors.resize(data.demos.size());
  double total = 0.0;
  LinearGaussianEvidence evidence;
  Eigen::VectorXd resid(dofs), u(dofs);
  for (std::size_t n = 0; n < data.demos.size(); ++n) {
    const auto& demo = data.demos[n];
    evidence.reset(k * dofs);
    for (std::size_t p = 0; p < demo.patterns.size(); ++p) {
      const PatternModel& model = patterns[demo.patterns[p]];
      for (int d2 = 0; d2 < dofs; ++d2) {
        for (int d1 = 0; d1 < dofs; ++d1) {
          if (model.precision(d1, d2) != 0.0) {
            evidence.information.block(d1 * k, d2 * k, k, k) += model.precision(d1, d2) * demo.grams[p];
          }
        }
      }
      evidence.log_det_r += demo.counts[p] * model.log_det;
      evidence.num_obs += static_cast<long>(demo.counts[p]) * static_cast<long>(model.observed.size());
    }
    for (int row : demo.rows) {
      const PatternModel& model = patterns[data.row_pattern[row]];
      resid.setZero();
      for (int d : model.observed) {
        resid[d] = data.y(row, d) - data.phi.row(row).dot(mu_w.segment(d * k, k));
      }
      u.noalias() = model.precision * resid;
      for (int d : model.observed) evidence.b.segment(d * k, k) += data.phi.row(row).transpose() * u[d];
      evidence.quad += resid.dot(u);
    }
    posteriors[n] = latentPosterior(mu_w, prior_sqrt, evidence);
    total += posteriors[n].log_marginal_likelihood;
  }
  return total;
}

// Sigma_y update (line 13 of Algorithm 1, line 12 of Algorithm 2 when !with_uncertainty), with
// the expected statistics of missing entries given the observed ones.
Eigen::MatrixXd noiseUpdate(const Dataset& data, const std::vector<PatternModel>& patterns,
                            const std::vector<LatentPosterior>& posteriors,
                            bool with_uncertainty) {
  const int k = data.k;
  const int dofs = data.dofs;
  Eigen::MatrixXd total = Eigen::MatrixXd::Zero(dofs, dofs);
  std::vector<Eigen::MatrixXd> per_pattern(data.masks.size());
  for (std::size_t n = 0; n < data.demos.size(); ++n) {
    const auto& demo = data.demos[n];
    const Eigen::VectorXd& w = posteriors[n].mean;
    std::vector<Eigen::MatrixXd> moment(demo.patterns.size());
    for (std::size_t p = 0; p < demo.patterns.size(); ++p) {
      const auto& obs = patterns[demo.patterns[p]].observed;
      moment[p].setZero(obs.size(), obs.size());
      if (with_uncertainty) {
        // sum_t Phi_o S_n Phi_o^T = [trace(S_n(block i, block j) G)]_{ij} over observed DoFs.
        for (std::size_t i = 0; i < obs.size(); ++i)
          for (std::size_t j = 0; j < obs.size(); ++j)
            moment[p](i, j) = (posteriors[n].cov.block(obs[i] * k, obs[j] * k, k, k)
                                   .cwiseProduct(demo.grams[p]))
                                  .sum();
      }
    }
    for (std::size_t r = 0; r < demo.rows.size(); ++r) {
      const int row = demo.rows[r];
      const int p = data.row_demo_pattern[row];
      const auto& obs = patterns[demo.patterns[p]].observed;
      Eigen::VectorXd e(obs.size());
      for (std::size_t i = 0; i < obs.size(); ++i) {
        e[i] = data.y(row, obs[i]) - data.phi.row(row).dot(w.segment(obs[i] * k, k));
      }
      moment[p].noalias() += e * e.transpose();
    }
    for (std::size_t p = 0; p < demo.patterns.size(); ++p) {
      const PatternModel& model = patterns[demo.patterns[p]];
      total.noalias() += model.h * moment[p] * model.h.transpose();
      total += demo.counts[p] * model.schur;
    }
  }
  total /= static_cast<double>(data.num_rows);
  symmetrise(total);
  return total;
}

// Keeps Sigma_y positive definite when residuals vanish (noise-free or perfectly fitted data):
// the likelihood is unbounded there, so a floor far below any real sensor noise is added.
void floorNoise(Eigen::MatrixXd& sigma_y) {
  const double scale = std::max(sigma_y.diagonal().maxCoeff(), 1e-300);
  Eigen::LLT<Eigen::MatrixXd> llt(sigma_y);
  if (llt.info() != Eigen::Success || llt.matrixLLT().diagonal().minCoeff() < 1e-7 * std::sqrt(scale)) {
    sigma_y.diagonal().array() += std::max(1e-14, 1e-12 * scale);
  }
}

ProMP learnLeastSquares(const BasisFunctions& basis, const Dataset& data, double ridge,
                        LearningReport* report) {
  TTLAB_CHECK(std::isfinite(ridge) && ridge >= 0, kWhere, "lsm_ridge is ", ridge,
              ", expected >= 0");
  const int k = data.k;
  const int dofs = data.dofs;
  const int n_demos = static_cast<int>(data.demos.size());
  Eigen::MatrixXd w(k * dofs, n_demos);
  for (int n = 0; n < n_demos; ++n) {
    // Phi_n^T Phi_n is block-diagonal over DoFs, so eq. 2.5 splits into one ridge fit per DoF.
    for (int d = 0; d < dofs; ++d) {
      Eigen::MatrixXd a = ridge * Eigen::MatrixXd::Identity(k, k);
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(k);
      for (int row : data.demos[n].rows) {
        if (std::isnan(data.y(row, d))) continue;
        a.noalias() += data.phi.row(row).transpose() * data.phi.row(row);
        rhs += data.phi.row(row).transpose() * data.y(row, d);
      }
      Eigen::LDLT<Eigen::MatrixXd> ldlt(a);
      TTLAB_CHECK(ldlt.info() == Eigen::Success && ldlt.isPositive() &&
                      ldlt.vectorD().minCoeff() > 0,
                  kWhere, "least squares of demonstration ", n, " DoF ", d,
                  " is singular (too few samples for ", k, " basis functions; use lsm_ridge > 0)");
      w.col(n).segment(d * k, k) = ldlt.solve(rhs);
    }
  }
  const Eigen::VectorXd mu = w.rowwise().mean();
  const Eigen::MatrixXd centred = w.colwise() - mu;
  Eigen::MatrixXd sigma_w = centred * centred.transpose() / n_demos;
  symmetrise(sigma_w);
  // Residual covariance, each pair averaged over the rows where both entries are observed.
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(dofs, dofs);
  Eigen::MatrixXd count = Eigen::MatrixXd::Zero(dofs, dofs);
  for (int n = 0; n < n_demos; ++n) {
    for (int row : data.demos[n].rows) {
      Eigen::VectorXd e(dofs);
      for (int d = 0; d < dofs; ++d) e[d] = data.y(row, d) - data.phi.row(row).dot(w.col(n).segment(d * k, k));
      for (int i = 0; i < dofs; ++i)
        for (int j = 0; j < dofs; ++j)
          if (!std::isnan(e[i]) && !std::isnan(e[j])) {
            sum(i, j) += e[i] * e[j];
            count(i, j) += 1.0;
          }
    }
  }
  Eigen::MatrixXd sigma_y = sum.cwiseQuotient(count.cwiseMax(1.0));
  symmetrise(sigma_y);
  floorNoise(sigma_y);
  ProMP promp(basis, dofs, mu, sigma_w, sigma_y);
  if (report != nullptr) {
    std::vector<LatentPosterior> posteriors;
    report->log_likelihood = {expectationStep(data, patternModels(data, sigma_y), mu, sigma_w, posteriors)};
    report->iterations = 1;
  }
  return promp;
}

}  // namespace

LearningMethod parseLearningMethod(const std::string& name) {
  if (name == "map") return LearningMethod::kMap;
  if (name == "mle") return LearningMethod::kMle;
  if (name == "mle-blockdiag") return LearningMethod::kMleBlockDiag;
  if (name == "em-dirac") return LearningMethod::kEmDirac;
  if (name == "lsm") return LearningMethod::kLsm;
  TTLAB_CHECK(false, "parseLearningMethod", "method is '", name,
              "', expected one of map, mle, mle-blockdiag, em-dirac, lsm");
  return LearningMethod::kMap;
}

std::string learningMethodName(LearningMethod method) {
  switch (method) {
    case LearningMethod::kMap: return "map";
    case LearningMethod::kMle: return "mle";
    case LearningMethod::kMleBlockDiag: return "mle-blockdiag";
    case LearningMethod::kEmDirac: return "em-dirac";
    case LearningMethod::kLsm: return "lsm";
  }
  return "map";
}

Eigen::VectorXd demonstrationPhase(const Eigen::Ref<const Eigen::VectorXd>& t_s) {
  TTLAB_CHECK(t_s.size() >= 2, "demonstrationPhase", "demonstration has ", t_s.size(),
              " samples, expected >= 2");
  TTLAB_CHECK(t_s.allFinite(), "demonstrationPhase", "times contain non-finite values");
  for (Eigen::Index i = 1; i < t_s.size(); ++i) {
    TTLAB_CHECK(t_s[i] >= t_s[i - 1], "demonstrationPhase", "time decreases at sample ", i, " (",
                t_s[i - 1], " -> ", t_s[i], ")");
  }
  const double duration = t_s[t_s.size() - 1] - t_s[0];
  TTLAB_CHECK(duration > 0, "demonstrationPhase", "demonstration has zero duration");
  return (t_s.array() - t_s[0]) / duration;
}

Eigen::MatrixXd blockDiagonal(const Eigen::Ref<const Eigen::MatrixXd>& m, int block_size) {
  TTLAB_CHECK(block_size >= 1 && m.rows() == m.cols() && m.rows() % block_size == 0,
              "blockDiagonal", "matrix ", m.rows(), "x", m.cols(), " is not made of ",
              block_size, "x", block_size, " blocks");
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(m.rows(), m.cols());
  for (Eigen::Index i = 0; i < m.rows(); i += block_size) {
    out.block(i, i, block_size, block_size) = m.block(i, i, block_size, block_size);
  }
  return out;
}

ProMP learnProMP(const BasisFunctions& basis, const std::vector<Demonstration>& demos,
                 const LearningOptions& options, LearningReport* report) {
  std::vector<PhasedDemonstration> phased;
  phased.reserve(demos.size());
  double duration_sum = 0.0;
  for (std::size_t n = 0; n < demos.size(); ++n) {
    TTLAB_CHECK(demos[n].t_s.size() == demos[n].y.rows(), kWhere, "demonstration ", n, " has ",
                demos[n].t_s.size(), " times for ", demos[n].y.rows(), " rows");
    phased.push_back({demonstrationPhase(demos[n].t_s), demos[n].y});
    duration_sum += demos[n].t_s[demos[n].t_s.size() - 1] - demos[n].t_s[0];
  }
  ProMP promp = learnProMP(basis, phased, options, report);
  if (report != nullptr && !demos.empty()) report->mean_duration_s = duration_sum / demos.size();
  return promp;
}

ProMP learnProMP(const BasisFunctions& basis, const std::vector<PhasedDemonstration>& demos,
                 const LearningOptions& options, LearningReport* report) {
  TTLAB_CHECK(options.iterations >= 0, kWhere, "iterations is ", options.iterations,
              ", expected >= 0");
  TTLAB_CHECK(options.iterations > 0 || (options.tolerance > 0 && options.max_iterations >= 1),
              kWhere, "tolerance is ", options.tolerance, " and max_iterations ",
              options.max_iterations, ", expected > 0 and >= 1");
  const Dataset data = buildDataset(basis, demos);
  LearningReport local;
  LearningReport& rep = report != nullptr ? *report : local;
  rep = LearningReport{};
  rep.num_demos = static_cast<int>(demos.size());
  rep.num_samples = data.num_rows;
  if (options.method == LearningMethod::kLsm) {
    return learnLeastSquares(basis, data, options.lsm_ridge, &rep);
  }

  const int k = data.k;
  const int dofs = data.dofs;
  const int kd = k * dofs;
  const double n = static_cast<double>(data.demos.size());
  const bool with_prior =
      options.method == LearningMethod::kMap || options.method == LearningMethod::kEmDirac;
  const bool with_uncertainty = options.method != LearningMethod::kEmDirac;
  // eq. 2.4 with v0 = KD + 1: N0 = v0 + KD + 1.
  const double n0 = 2.0 * kd + 2.0;

  Eigen::VectorXd mu_w = Eigen::VectorXd::Zero(kd);
  Eigen::MatrixXd sigma_w = Eigen::MatrixXd::Identity(kd, kd);
  Eigen::MatrixXd sigma_y = Eigen::MatrixXd::Identity(dofs, dofs);
  std::vector<LatentPosterior> posteriors;
  std::vector<PatternModel> patterns = patternModels(data, sigma_y);
  double ll = expectationStep(data, patterns, mu_w, sigma_w, posteriors);
  rep.log_likelihood.push_back(ll);
  const int max_iterations = options.iterations > 0 ? options.iterations : options.max_iterations;
  for (int it = 1; it <= max_iterations; ++it) {
    // M-step: lines 9-13 of Algorithm 1 (lines 8-12 of Algorithm 2). k0 = 0, so mu_w = mu_w*.
    mu_w.setZero();
    for (const auto& post : posteriors) mu_w += post.mean;
    mu_w /= n;
    Eigen::MatrixXd mle = Eigen::MatrixXd::Zero(kd, kd);
    for (const auto& post : posteriors) {
      const Eigen::VectorXd diff = post.mean - mu_w;
      mle.selfadjointView<Eigen::Lower>().rankUpdate(diff);
      if (with_uncertainty) mle.triangularView<Eigen::Lower>() += post.cov;
    }
    mle.triangularView<Eigen::StrictlyUpper>() = mle.transpose();
    mle /= n;
    if (with_prior) {
      sigma_w = (n0 * blockDiagonal(mle, k) + n * mle) / (n + n0);
    } else if (options.method == LearningMethod::kMleBlockDiag) {
      sigma_w = blockDiagonal(mle, k);
    } else {
      sigma_w = mle;
    }
    symmetrise(sigma_w);
    sigma_y = noiseUpdate(data, patterns, posteriors, with_uncertainty);
    floorNoise(sigma_y);
    patterns = patternModels(data, sigma_y);
    const double next = expectationStep(data, patterns, mu_w, sigma_w, posteriors);
    rep.log_likelihood.push_back(next);
    rep.iterations = it;
    const bool small = std::abs(next - ll) < options.tolerance;
    ll = next;
    if (options.iterations == 0 && small) {
      rep.converged = true;
      break;
    }
  }
  return ProMP(basis, dofs, mu_w, sigma_w, sigma_y);
}

}  // namespace ttlab
