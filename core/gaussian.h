// Small multivariate-Gaussian helpers shared by the ProMP code: log-density through a Cholesky
// factor, a square-root factor of a possibly singular covariance, symmetrisation, and the
// posterior of a Gaussian latent vector observed through linear-Gaussian measurements.
// Everything works with solves; nothing forms an explicit inverse.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace ttlab {

inline constexpr double kLog2Pi = 1.8378770664093454836;

// Replaces m by (m + m^T) / 2 in place (removes round-off asymmetry after updates).
void symmetrise(Eigen::Ref<Eigen::MatrixXd> m);

// log N(x | mean, cov). Throws std::invalid_argument if cov is not positive definite.
double gaussianLogDensity(const Eigen::Ref<const Eigen::VectorXd>& x,
                          const Eigen::Ref<const Eigen::VectorXd>& mean,
                          const Eigen::Ref<const Eigen::MatrixXd>& cov);

// log N(x | mean, L L^T) given the lower Cholesky factor L (dims must agree).
double gaussianLogDensityFromCholesky(const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& mean,
                                      const Eigen::LLT<Eigen::MatrixXd>& cov_llt);

// F with F F^T = cov for a symmetric positive semi-definite cov: the Cholesky factor when it
// exists, otherwise V sqrt(max(lambda, 0)) from an eigen-decomposition (singular covariances,
// e.g. a least-squares ProMP learned from fewer demonstrations than weights). Throws if cov has
// an eigenvalue below -1e-9 * its largest magnitude (not a covariance).
Eigen::MatrixXd covarianceSquareRoot(const Eigen::Ref<const Eigen::MatrixXd>& cov);

// Linear-Gaussian evidence about a latent w ~ N(mu, F F^T), summarised in information form
// relative to the prior mean: A = sum H^T R^-1 H, b = sum H^T R^-1 (y - H mu),
// quad = sum (y - H mu)^T R^-1 (y - H mu), log_det_r = sum log det R, num_obs = sum dim y.
struct LinearGaussianEvidence {
  Eigen::MatrixXd information;  // A (n x n)
  Eigen::VectorXd b;            // (n)
  double quad = 0.0;
  double log_det_r = 0.0;
  long num_obs = 0;

  void reset(int n);
};

// Posterior N(post_mean, post_cov) of w and the log marginal likelihood of the observations,
// computed as post_cov = F (I + F^T A F)^-1 F^T, post_mean = mu + post_cov b, so a singular prior
// covariance is fine and no inverse of it is needed.
struct LatentPosterior {
  Eigen::VectorXd mean;
  Eigen::MatrixXd cov;
  double log_marginal_likelihood = 0.0;
};
LatentPosterior latentPosterior(const Eigen::Ref<const Eigen::VectorXd>& mu,
                                const Eigen::Ref<const Eigen::MatrixXd>& prior_sqrt,
                                const LinearGaussianEvidence& evidence);

// latentPosterior(...).log_marginal_likelihood without forming the posterior: one n x n
// factorisation and a vector solve (b^T post_cov b = |L^-1 F^T b|^2), about half the work.
double latentLogMarginalLikelihood(const Eigen::Ref<const Eigen::VectorXd>& mu,
                                   const Eigen::Ref<const Eigen::MatrixXd>& prior_sqrt,
                                   const LinearGaussianEvidence& evidence);

}  // namespace ttlab
