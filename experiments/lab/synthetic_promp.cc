#include "experiments/lab/synthetic_promp.h"

#include <random>

#include "core/check.h"
#include "core/random.h"

namespace ttlab::experiments {
Eigen::MatrixXd randomSpd(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = normal(rng);
  Eigen::MatrixXd s = a * a.transpose() / n;
  s.diagonal().array() += 0.5;
  return s;
}

ProMP syntheticStrikeProMP(int k, std::uint64_t seed, double spread_rad) {
  TTLAB_CHECK(k >= 3, "syntheticStrikeProMP", "k is ", k, ", expected >= 3");
  constexpr int kDofs = 7;
  const BasisFunctions basis({.num_rbf = k - 2, .rbf_width = 1.0 / k, .poly_degree = 1});
  auto rng = makeRng(seed, {static_cast<std::uint64_t>(k)});
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = k * kDofs;
  Vector7d pose;
  pose << 0.4, 0.6, -0.2, 1.3, 0.3, -0.4, 0.1;
  Eigen::VectorXd mu = Eigen::VectorXd::Zero(n);
  for (int d = 0; d < kDofs; ++d) {
    for (int j = 0; j < k - 2; ++j) mu[d * k + j] = 0.05 * normal(rng);
    mu[d * k + k - 2] = pose[d];
  }
  Eigen::MatrixXd sigma = randomSpd(n, rng);
  const ProMP unscaled(basis, kDofs, mu, sigma, Eigen::MatrixXd::Identity(kDofs, kDofs));
  sigma *= spread_rad * spread_rad / (unscaled.marginal(0.5).cov.trace() / kDofs);
  return ProMP(basis, kDofs, mu, sigma, 1e-6 * Eigen::MatrixXd::Identity(kDofs, kDofs));
}

std::vector<Demonstration> sampleDemonstrations(const ProMP& p, int count, int min_samples,
                                                int max_samples, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> length(min_samples, max_samples);
  std::uniform_real_distribution<double> duration(0.4, 0.6);
  std::vector<Demonstration> demos;
  for (int n = 0; n < count; ++n) {
    Demonstration d;
    const int t_count = length(rng);
    d.t_s = Eigen::VectorXd::LinSpaced(t_count, 0.0, duration(rng));
    d.y = p.sampleTrajectory(demonstrationPhase(d.t_s), rng, true);
    demos.push_back(std::move(d));
  }
  return demos;
}

WamKinematics strikeKinematics() {
  WamKinematicsConfig config;
  config.X_7T.translation() << 0.0, 0.0, 0.3;
  return WamKinematics(config);
}

}  // namespace ttlab::experiments
