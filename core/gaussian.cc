#include "core/gaussian.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/check.h"

namespace ttlab {

void symmetrise(Eigen::Ref<Eigen::MatrixXd> m) {
  TTLAB_CHECK(m.rows() == m.cols(), "symmetrise", "matrix is ", m.rows(), "x", m.cols(),
              ", expected square");
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = j + 1; i < m.rows(); ++i) {
      const double v = 0.5 * (m(i, j) + m(j, i));
      m(i, j) = v;
      m(j, i) = v;
    }
  }
}

double gaussianLogDensityFromCholesky(const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& mean,
                                      const Eigen::LLT<Eigen::MatrixXd>& cov_llt) {
  const Eigen::Index n = x.size();
  TTLAB_CHECK(mean.size() == n && cov_llt.rows() == n, "gaussianLogDensity", "x has ", n,
              " entries, mean ", mean.size(), ", cov ", cov_llt.rows(), " rows; expected equal");
  const Eigen::VectorXd white = cov_llt.matrixL().solve(x - mean);
  const double log_det = 2.0 * cov_llt.matrixLLT().diagonal().array().log().sum();
  return -0.5 * (static_cast<double>(n) * kLog2Pi + log_det + white.squaredNorm());
}

double gaussianLogDensity(const Eigen::Ref<const Eigen::VectorXd>& x,
                          const Eigen::Ref<const Eigen::VectorXd>& mean,
                          const Eigen::Ref<const Eigen::MatrixXd>& cov) {
  TTLAB_CHECK(cov.rows() == cov.cols(), "gaussianLogDensity", "cov is ", cov.rows(), "x",
              cov.cols(), ", expected square");
  Eigen::LLT<Eigen::MatrixXd> llt(cov);
  TTLAB_CHECK(llt.info() == Eigen::Success, "gaussianLogDensity",
              "cov is not positive definite");
  return gaussianLogDensityFromCholesky(x, mean, llt);
}

Eigen::MatrixXd covarianceSquareRoot(const Eigen::Ref<const Eigen::MatrixXd>& cov) {
  TTLAB_CHECK(cov.rows() == cov.cols(), "covarianceSquareRoot", "cov is ", cov.rows(), "x",
              cov.cols(), ", expected square");
  Eigen::LLT<Eigen::MatrixXd> llt(cov);
  if (llt.info() == Eigen::Success) return llt.matrixL();
  // Singular (or numerically indefinite by round-off): fall back to the eigen-decomposition.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  TTLAB_CHECK(eig.info() == Eigen::Success, "covarianceSquareRoot", "eigen-decomposition failed");
  const double scale = eig.eigenvalues().cwiseAbs().maxCoeff();
  TTLAB_CHECK(eig.eigenvalues().minCoeff() >= -1e-9 * scale, "covarianceSquareRoot",
              "cov has eigenvalue ", eig.eigenvalues().minCoeff(),
              ", expected a positive semi-definite matrix");
  return eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

void LinearGaussianEvidence::reset(int n) {
  information.setZero(n, n);
  b.setZero(n);
  quad = 0.0;
  log_det_r = 0.0;
  num_obs = 0;
}

namespace {

void checkLatentSizes(const char* where, Eigen::Index n, const Eigen::Ref<const Eigen::MatrixXd>& prior_sqrt,
                      const LinearGaussianEvidence& evidence) {
  TTLAB_CHECK(prior_sqrt.rows() == n && prior_sqrt.cols() == n &&
                  evidence.information.rows() == n && evidence.b.size() == n,
              where, "sizes disagree with mu (", n, ")");
}

// The Cholesky factor of I + F^T A F.
Eigen::LLT<Eigen::MatrixXd> whitenedInformation(const char* where,
                                                const Eigen::Ref<const Eigen::MatrixXd>& prior_sqrt,
                                                const LinearGaussianEvidence& evidence) {
  Eigen::MatrixXd m = prior_sqrt.transpose() * evidence.information.selfadjointView<Eigen::Lower>() *
                      prior_sqrt;
  m.diagonal().array() += 1.0;
  Eigen::LLT<Eigen::MatrixXd> llt(m);
  TTLAB_CHECK(llt.info() == Eigen::Success, where,
              "I + F^T A F is not positive definite (non-finite data?)");
  return llt;
}

double logMarginal(const LinearGaussianEvidence& evidence, const Eigen::LLT<Eigen::MatrixXd>& llt,
                   double b_post_cov_b) {
  const double log_det_m = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
  return -0.5 * (static_cast<double>(evidence.num_obs) * kLog2Pi + evidence.log_det_r + log_det_m +
                 evidence.quad - b_post_cov_b);
}

}  // namespace

LatentPosterior latentPosterior(const Eigen::Ref<const Eigen::VectorXd>& mu,
                                const Eigen::Ref<const Eigen::MatrixXd>& prior_sqrt,
                                const LinearGaussianEvidence& evidence) {
  const Eigen::Index n = mu.size();
  checkLatentSizes("latentPosterior", n, prior_sqrt, evidence);
  const Eigen::LLT<Eigen::MatrixXd> llt = whitenedInformation("latentPosterior", prior_sqrt, evidence);
  // post_cov = F M^-1 F^T = G G^T with G = F L^-T.
  Eigen::MatrixXd g = prior_sqrt;
  llt.matrixU().solveInPlace<Eigen::OnTheRight>(g);
  LatentPosterior out;
  out.cov.setZero(n, n);
  out.cov.selfadjointView<Eigen::Lower>().rankUpdate(g);
  out.cov.triangularView<Eigen::StrictlyUpper>() = out.cov.transpose();
  const Eigen::VectorXd post_b = out.cov * evidence.b;
  out.mean = mu + post_b;
  out.log_marginal_likelihood = logMarginal(evidence, llt, evidence.b.dot(post_b));
  return out;
}

double latentLogMarginalLikelihood(const Eigen::Ref<const Eigen::VectorXd>& mu,
                                   const Eigen::Ref<const Eigen::MatrixXd>& prior_sqrt,
                                   const LinearGaussianEvidence& evidence) {
  const char* where = "latentLogMarginalLikelihood";
  checkLatentSizes(where, mu.size(), prior_sqrt, evidence);
  const Eigen::LLT<Eigen::MatrixXd> llt = whitenedInformation(where, prior_sqrt, evidence);
  Eigen::VectorXd v = prior_sqrt.transpose() * evidence.b;
  llt.matrixL().solveInPlace(v);
  return logMarginal(evidence, llt, v.squaredNorm());
}

}  // namespace ttlab
