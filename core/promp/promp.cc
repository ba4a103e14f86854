#include "core/promp/promp.h"

#include <cmath>
#include <utility>

#include "core/check.h"
#include "core/gaussian.h"

namespace ttlab {
namespace {

bool allFinite(const Eigen::Ref<const Eigen::MatrixXd>& m) { return m.allFinite(); }

double timeScale(Derivative derivative, double duration_s) {
  const int order = static_cast<int>(derivative);
  double scale = 1.0;
  for (int i = 0; i < order; ++i) scale /= duration_s;
  return scale;
}

}  // namespace

ProMP::ProMP(const BasisFunctions& basis, int dofs) : basis_(basis), dofs_(dofs) {
  TTLAB_CHECK(dofs >= 1, "ProMP", "dofs is ", dofs, ", expected >= 1");
  mu_w_.setZero(weightDim());
  sigma_w_.setIdentity(weightDim(), weightDim());
  sigma_y_.setIdentity(dofs, dofs);
}

ProMP::ProMP(const BasisFunctions& basis, int dofs, Eigen::VectorXd mu_w, Eigen::MatrixXd sigma_w,
             Eigen::MatrixXd sigma_y)
    : basis_(basis),
      dofs_(dofs),
      mu_w_(std::move(mu_w)),
      sigma_w_(std::move(sigma_w)),
      sigma_y_(std::move(sigma_y)) {
  TTLAB_CHECK(dofs >= 1, "ProMP", "dofs is ", dofs, ", expected >= 1");
  check("ProMP");
}

void ProMP::setParameters(Eigen::VectorXd mu_w, Eigen::MatrixXd sigma_w,
                          Eigen::MatrixXd sigma_y) {
  mu_w_ = std::move(mu_w);
  sigma_w_ = std::move(sigma_w);
  sigma_y_ = std::move(sigma_y);
  check("ProMP::setParameters");
}

void ProMP::check(const char* where) const {
  const int n = weightDim();
  TTLAB_CHECK(mu_w_.size() == n, where, "mu_w has ", mu_w_.size(), " entries, expected ", n);
  TTLAB_CHECK(sigma_w_.rows() == n && sigma_w_.cols() == n, where, "Sigma_w is ",
              sigma_w_.rows(), "x", sigma_w_.cols(), ", expected ", n, "x", n);
  TTLAB_CHECK(sigma_y_.rows() == dofs_ && sigma_y_.cols() == dofs_, where, "Sigma_y is ",
              sigma_y_.rows(), "x", sigma_y_.cols(), ", expected ", dofs_, "x", dofs_);
  TTLAB_CHECK(allFinite(mu_w_) && allFinite(sigma_w_) && allFinite(sigma_y_), where,
              "parameters contain non-finite values");
  const double scale_w = std::max(1.0, sigma_w_.cwiseAbs().maxCoeff());
  TTLAB_CHECK((sigma_w_ - sigma_w_.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale_w, where,
              "Sigma_w is not symmetric");
  const double scale_y = std::max(1e-300, sigma_y_.cwiseAbs().maxCoeff());
  TTLAB_CHECK((sigma_y_ - sigma_y_.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale_y, where,
              "Sigma_y is not symmetric");
  Eigen::LLT<Eigen::MatrixXd> llt(sigma_y_);
  TTLAB_CHECK(llt.info() == Eigen::Success, where, "Sigma_y is not positive definite");
}

void ProMP::basisVector(double z, Derivative derivative, double duration_s,
                        Eigen::Ref<Eigen::VectorXd> phi) const {
  TTLAB_CHECK(std::isfinite(duration_s) && duration_s > 0, "ProMP::basisVector",
              "duration_s is ", duration_s, ", expected > 0");
  basis_.evaluate(z, derivative, phi);
  if (derivative != Derivative::kPosition) phi *= timeScale(derivative, duration_s);
}

Eigen::MatrixXd ProMP::basisMatrix(double z, Derivative derivative, double duration_s) const {
  const int k = basisSize();
  Eigen::VectorXd phi(k);
  basisVector(z, derivative, duration_s, phi);
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(dofs_, weightDim());
  for (int d = 0; d < dofs_; ++d) big.block(d, d * k, 1, k) = phi.transpose();
  return big;
}

void ProMP::marginal(double z, Derivative derivative, double duration_s, bool with_noise,
                     Eigen::Ref<Eigen::VectorXd> mean, Eigen::Ref<Eigen::MatrixXd> cov) const {
  TTLAB_CHECK(mean.size() == dofs_ && cov.rows() == dofs_ && cov.cols() == dofs_,
              "ProMP::marginal", "outputs have sizes ", mean.size(), " and ", cov.rows(), "x",
              cov.cols(), ", expected ", dofs_, " and ", dofs_, "x", dofs_);
  const int k = basisSize();
  // The K-vector lives on the stack when it fits: marginal() runs inside per-phase loops
  // (Laplace conditioning, hitting likelihood) that must not allocate.
  auto compute = [&](auto& phi) {
    basisVector(z, derivative, duration_s, phi);
    for (int d = 0; d < dofs_; ++d) mean[d] = phi.dot(mu_w_.segment(d * k, k));
    for (int d2 = 0; d2 < dofs_; ++d2) {
      for (int d1 = d2; d1 < dofs_; ++d1) {
        double v = 0.0;
        for (int j = 0; j < k; ++j) {
          v += phi[j] * phi.dot(sigma_w_.col(d2 * k + j).segment(d1 * k, k));
        }
        cov(d1, d2) = v;
        cov(d2, d1) = v;
      }
    }
  };
  constexpr int kMaxStackBasis = 64;
  if (k <= kMaxStackBasis) {
    Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxStackBasis, 1> phi(k);
    compute(phi);
  } else {
    Eigen::VectorXd phi(k);
    compute(phi);
  }
  if (with_noise) cov += sigma_y_;
}

Gaussian ProMP::marginal(double z, Derivative derivative, double duration_s,
                         bool with_noise) const {
  Gaussian g{Eigen::VectorXd(dofs_), Eigen::MatrixXd(dofs_, dofs_)};
  marginal(z, derivative, duration_s, with_noise, g.mean, g.cov);
  return g;
}

Eigen::VectorXd ProMP::sampleWeights(std::mt19937_64& rng) const {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd xi(weightDim());
  for (Eigen::Index i = 0; i < xi.size(); ++i) xi[i] = normal(rng);
  return mu_w_ + covarianceSquareRoot(sigma_w_) * xi;
}

Eigen::MatrixXd ProMP::sampleTrajectory(const Eigen::Ref<const Eigen::VectorXd>& z,
                                        std::mt19937_64& rng, bool with_noise) const {
  const Eigen::VectorXd w = sampleWeights(rng);
  const int k = basisSize();
  const Eigen::MatrixXd noise_sqrt = Eigen::LLT<Eigen::MatrixXd>(sigma_y_).matrixL();
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd y(z.size(), dofs_);
  Eigen::VectorXd phi(k), xi(dofs_);
  for (Eigen::Index t = 0; t < z.size(); ++t) {
    basis_.evaluate(z[t], Derivative::kPosition, phi);
    for (int d = 0; d < dofs_; ++d) y(t, d) = phi.dot(w.segment(d * k, k));
    if (with_noise) {
      for (int d = 0; d < dofs_; ++d) xi[d] = normal(rng);
      y.row(t) += (noise_sqrt * xi).transpose();
    }
  }
  return y;
}

double ProMP::logLikelihood(const Eigen::Ref<const Eigen::VectorXd>& z,
                            const Eigen::Ref<const Eigen::MatrixXd>& y) const {
  TTLAB_CHECK(y.rows() == z.size() && y.cols() == dofs_, "ProMP::logLikelihood", "y is ",
              y.rows(), "x", y.cols(), ", expected ", z.size(), "x", dofs_);
  const int k = basisSize();
  LinearGaussianEvidence evidence;
  evidence.reset(weightDim());
  Eigen::VectorXd phi(k);
  Eigen::MatrixXd gram(k, k);
  // Rows with every DoF observed (the usual case) share one factorisation of Sigma_y.
  const Eigen::LLT<Eigen::MatrixXd> full_llt(sigma_y_);
  const Eigen::MatrixXd full_precision =
      full_llt.solve(Eigen::MatrixXd::Identity(dofs_, dofs_));
  const double full_log_det = 2.0 * full_llt.matrixLLT().diagonal().array().log().sum();
  std::vector<int> observed;
  observed.reserve(dofs_);
  Eigen::VectorXd resid(dofs_), u(dofs_);
  for (Eigen::Index t = 0; t < z.size(); ++t) {
    observed.clear();
    for (int d = 0; d < dofs_; ++d) {
      if (std::isfinite(y(t, d))) observed.push_back(d);
    }
    if (observed.empty()) continue;
    const int m = static_cast<int>(observed.size());
    basis_.evaluate(z[t], Derivative::kPosition, phi);
    resid.resize(m);
    for (int i = 0; i < m; ++i) {
      resid[i] = y(t, observed[i]) - phi.dot(mu_w_.segment(observed[i] * k, k));
    }
    Eigen::MatrixXd partial_precision;
    double log_det = full_log_det;
    if (m < dofs_) {
      Eigen::MatrixXd r_oo(m, m);
      for (int i = 0; i < m; ++i) {
        for (int j = 0; j < m; ++j) r_oo(i, j) = sigma_y_(observed[i], observed[j]);
      }
      const Eigen::LLT<Eigen::MatrixXd> llt(r_oo);
      partial_precision = llt.solve(Eigen::MatrixXd::Identity(m, m));
      log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
    }
    const Eigen::MatrixXd& precision = m < dofs_ ? partial_precision : full_precision;
    u.noalias() = precision * resid;
    gram.noalias() = phi * phi.transpose();
    for (int i = 0; i < m; ++i) {
      evidence.b.segment(observed[i] * k, k) += phi * u[i];
      for (int j = 0; j < m; ++j) {
        evidence.information.block(observed[i] * k, observed[j] * k, k, k) +=
            precision(i, j) * gram;
      }
    }
    evidence.quad += resid.dot(u);
    evidence.log_det_r += log_det;
    evidence.num_obs += m;
  }
  return latentLogMarginalLikelihood(mu_w_, covarianceSquareRoot(sigma_w_), evidence);
}

void ConditionWorkspace::resize(int dofs, int basis_size) {
  dofs_ = dofs;
  basis_size_ = basis_size;
  const int n = dofs * basis_size;
  phi.resize(basis_size);
  b.resize(n, dofs);
  e.resize(n, dofs);
  s.resize(dofs, dofs);
  target.resize(dofs, dofs);
  innovation.resize(dofs);
  // Factorising the identity once sizes the factors' storage (so conditioning allocates nothing)
  // and leaves each decomposition in a defined state; a merely size-constructed Eigen
  // decomposition has an uninitialised `info`, which copying the workspace would read.
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(dofs, dofs);
  s_llt.compute(identity);
  target_llt.compute(identity);
  target_ldlt.compute(identity);
}

void ProMP::conditionJoint(double z, Derivative derivative, double duration_s,
                           const Eigen::Ref<const Eigen::VectorXd>& y_target,
                           ConditionWorkspace& ws, ProMP& out) const {
  conditionImpl(z, derivative, duration_s, y_target, nullptr, ws, out);
}

void ProMP::conditionJoint(double z, Derivative derivative, double duration_s,
                           const Eigen::Ref<const Eigen::VectorXd>& target_mean,
                           const Eigen::Ref<const Eigen::MatrixXd>& target_cov,
                           ConditionWorkspace& ws, ProMP& out) const {
  conditionImpl(z, derivative, duration_s, target_mean, &target_cov, ws, out);
}

ProMP ProMP::conditionedJoint(double z, Derivative derivative, double duration_s,
                              const Eigen::Ref<const Eigen::VectorXd>& y_target) const {
  ConditionWorkspace ws(dofs_, basisSize());
  ProMP out = *this;
  conditionJoint(z, derivative, duration_s, y_target, ws, out);
  return out;
}

ProMP ProMP::conditionedJoint(double z, Derivative derivative, double duration_s,
                              const Eigen::Ref<const Eigen::VectorXd>& target_mean,
                              const Eigen::Ref<const Eigen::MatrixXd>& target_cov) const {
  ConditionWorkspace ws(dofs_, basisSize());
  ProMP out = *this;
  conditionJoint(z, derivative, duration_s, target_mean, target_cov, ws, out);
  return out;
}

// Covariance form of eqs. 2.9-2.10. With B = Sigma_w Phi^T, S = Phi B + Sigma_y = L L^T and the
// gain G = B S^-1 (the identity T_w Phi^T Sigma_y^-1 = G turns the thesis's information form into
// this one):
//   m_w = mu_w + G (mu_q - Phi mu_w),   S_w = T_w + G Sigma_q G^T,   T_w = Sigma_w - C C^T,
// with C = B L^-T. This needs a D x D Cholesky instead of two KD x KD inverses, and the
// covariance update is a symmetric rank-D update (about (KD)^2 D flops).
void ProMP::conditionImpl(double z, Derivative derivative, double duration_s,
                          const Eigen::Ref<const Eigen::VectorXd>& target_mean,
                          const Eigen::Ref<const Eigen::MatrixXd>* target_cov,
                          ConditionWorkspace& ws, ProMP& out) const {
  const char* where = "ProMP::conditionJoint";
  const int k = basisSize();
  const int d_count = dofs_;
  TTLAB_CHECK(target_mean.size() == d_count, where, "target has ", target_mean.size(),
              " entries, expected ", d_count);
  TTLAB_CHECK(target_mean.allFinite(), where, "target has non-finite entries");
  if (target_cov != nullptr) {
    TTLAB_CHECK(target_cov->rows() == d_count && target_cov->cols() == d_count, where,
                "target covariance is ", target_cov->rows(), "x", target_cov->cols(),
                ", expected ", d_count, "x", d_count);
    TTLAB_CHECK(target_cov->allFinite(), where, "target covariance has non-finite entries");
  }
  if (!ws.fits(d_count, k)) ws.resize(d_count, k);
  if (&out != this && (out.dofs_ != dofs_ || out.basisSize() != k)) out = *this;
  out.basis_ = basis_;
  out.dofs_ = dofs_;

  basisVector(z, derivative, duration_s, ws.phi);
  // B = Sigma_w Phi^T: column d only involves the d-th block column of Sigma_w.
  for (int d = 0; d < d_count; ++d) {
    ws.b.col(d).noalias() = sigma_w_.middleCols(d * k, k) * ws.phi;
  }
  for (int d2 = 0; d2 < d_count; ++d2) {
    for (int d1 = 0; d1 < d_count; ++d1) {
      ws.s(d1, d2) = ws.phi.dot(ws.b.col(d2).segment(d1 * k, k)) + sigma_y_(d1, d2);
    }
    ws.innovation[d2] = target_mean[d2] - ws.phi.dot(mu_w_.segment(d2 * k, k));
  }
  ws.s_llt.compute(ws.s);
  TTLAB_CHECK(ws.s_llt.info() == Eigen::Success, where,
              "Phi Sigma_w Phi^T + Sigma_y is not positive definite");
  // C = B L^-T and v = L^-1 (mu_q - Phi mu_w); then m_w = mu_w + C v.
  ws.s_llt.matrixU().solveInPlace<Eigen::OnTheRight>(ws.b);
  ws.s_llt.matrixL().solveInPlace(ws.innovation);
  if (&out != this) {
    out.mu_w_ = mu_w_;
    out.sigma_w_ = sigma_w_;
    out.sigma_y_ = sigma_y_;
  }
  out.mu_w_.noalias() += ws.b * ws.innovation;
  out.sigma_w_.selfadjointView<Eigen::Lower>().rankUpdate(ws.b, -1.0);
  if (target_cov != nullptr) {
    // G Sigma_q G^T = E E^T with E = C L^-1 F_q and F_q F_q^T = Sigma_q.
    ws.target_llt.compute(*target_cov);
    if (ws.target_llt.info() == Eigen::Success) {
      ws.target = ws.target_llt.matrixL();
    } else {
      // A singular target covariance (e.g. some entries known exactly) has no Cholesky factor;
      // pivoted LDLT gives Sigma_q = P^T L D L^T P, so F_q = P^T L D^1/2.
      ws.target_ldlt.compute(*target_cov);
      const double scale = std::max(1e-300, target_cov->cwiseAbs().maxCoeff());
      TTLAB_CHECK(ws.target_ldlt.info() == Eigen::Success &&
                      ws.target_ldlt.vectorD().minCoeff() >= -1e-9 * scale,
                  where, "target covariance is not positive semi-definite");
      ws.target = ws.target_ldlt.matrixL();
      ws.target = ws.target_ldlt.transpositionsP().transpose() * ws.target;
      for (int d = 0; d < d_count; ++d) {
        ws.target.col(d) *= std::sqrt(std::max(0.0, ws.target_ldlt.vectorD()[d]));
      }
    }
    ws.s_llt.matrixL().solveInPlace(ws.target);
    ws.e.noalias() = ws.b * ws.target;
    out.sigma_w_.selfadjointView<Eigen::Lower>().rankUpdate(ws.e, 1.0);
  }
  out.sigma_w_.triangularView<Eigen::StrictlyUpper>() = out.sigma_w_.transpose();
}

}  // namespace ttlab
