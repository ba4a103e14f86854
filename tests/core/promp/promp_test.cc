// Tests for core/promp/promp.h.
#include "core/promp/promp.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "core/gaussian.h"
#include "core/random.h"

// Counts heap allocations while enabled, to check that conditioning allocates nothing. Eigen
// allocates with malloc, not operator new, so malloc itself is interposed (glibc allows an
// executable to replace malloc/calloc/realloc/free). Sanitizer builds own malloc: skipped there.
#if defined(__SANITIZE_ADDRESS__)
#define TTLAB_COUNT_MALLOC 0
#else
#define TTLAB_COUNT_MALLOC 1
// Shared with the other allocation tests of this binary (task_space_test.cc).
std::atomic<bool> g_count_allocations{false};
std::atomic<long> g_allocations{0};
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
void* malloc(std::size_t size) {
  if (g_count_allocations.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  if (g_count_allocations.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  if (g_count_allocations.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  return __libc_realloc(p, size);
}
void free(void* p) { __libc_free(p); }
}
#endif

namespace ttlab {
namespace {

using ::testing::ThrowsMessage;

Eigen::MatrixXd randomSpd(int n, std::mt19937_64& rng, double jitter) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = normal(rng);
  Eigen::MatrixXd s = a * a.transpose() / n;
  s.diagonal().array() += jitter;
  return s;
}

Eigen::VectorXd randomVector(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = normal(rng);
  return v;
}

ProMP randomProMP(int dofs, std::uint64_t seed, const BasisConfig& config = {}) {
  auto rng = makeRng(seed, {});
  const BasisFunctions basis(config);
  const int n = basis.size() * dofs;
  return ProMP(basis, dofs, randomVector(n, rng), randomSpd(n, rng, 0.1),
               randomSpd(dofs, rng, 0.05) * 0.1);
}

// Information form exactly as written in eqs. 2.9-2.10, with explicit inverses (test only).
Gaussian thesisConditioning(const ProMP& p, const Eigen::MatrixXd& phi, const Eigen::VectorXd& mu_q,
                            const Eigen::MatrixXd& sigma_q) {
  const Eigen::MatrixXd sw_inv = p.weightCov().inverse();
  const Eigen::MatrixXd sy_inv = p.noiseCov().inverse();
  const Eigen::MatrixXd t = (sw_inv + phi.transpose() * sy_inv * phi).inverse();
  Gaussian g;
  g.mean = t * (phi.transpose() * sy_inv * mu_q + sw_inv * p.meanWeights());
  g.cov = t + t * phi.transpose() * sy_inv * sigma_q * sy_inv * phi * t;
  return g;
}

TEST(ProMPTest, MarginalMatchesBruteForceGaussianAlgebra) {
  const ProMP p = randomProMP(3, 1);
  for (auto derivative : {Derivative::kPosition, Derivative::kVelocity, Derivative::kAcceleration}) {
    const double duration = 0.7;
    const Eigen::MatrixXd phi = p.basisMatrix(0.4, derivative, duration);
    const Gaussian g = p.marginal(0.4, derivative, duration, /*with_noise=*/true);
    // Same algebra in a different order: agreement to round-off (1e-10 relative).
    EXPECT_LT((g.mean - phi * p.meanWeights()).norm(), 1e-10 * (1 + g.mean.norm()));
    const Eigen::MatrixXd cov = phi * p.weightCov() * phi.transpose() + p.noiseCov();
    EXPECT_LT((g.cov - cov).norm(), 1e-10 * (1 + cov.norm()));
  }
}

TEST(ProMPTest, VelocityMarginalIsTimeDerivativeOfMean) {
  const ProMP p = randomProMP(2, 2);
  const double duration = 0.5, z = 0.3, h = 1e-6;
  const Eigen::VectorXd vel = p.marginal(z, Derivative::kVelocity, duration).mean;
  const Eigen::VectorXd fd =
      (p.marginal(z + h).mean - p.marginal(z - h).mean) / (2 * h) / duration;
  // Central difference in phase, divided by T: error O(h^2) plus round-off ~1e-10 / h.
  EXPECT_LT((vel - fd).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(ProMPTest, SampledTrajectoriesHaveTheMarginalMoments) {
  const ProMP p = randomProMP(2, 3);
  auto rng = makeRng(7, {});
  const int n = 20000;
  const double z = 0.6;
  Eigen::VectorXd zs(1);
  zs << z;
  Eigen::MatrixXd samples(n, 2);
  for (int i = 0; i < n; ++i) samples.row(i) = p.sampleTrajectory(zs, rng, true).row(0);
  const Gaussian g = p.marginal(z, Derivative::kPosition, 1.0, true);
  const Eigen::VectorXd mean = samples.colwise().mean();
  const Eigen::MatrixXd centred = samples.rowwise() - mean.transpose();
  const Eigen::MatrixXd cov = centred.transpose() * centred / (n - 1);
  for (int d = 0; d < 2; ++d) {
    const double se = std::sqrt(g.cov(d, d) / n);
    EXPECT_NEAR(mean[d], g.mean[d], 5 * se) << d;  // 5 standard errors
    // Variance estimate has relative standard error sqrt(2/n) ~ 1%; allow 5%.
    EXPECT_NEAR(cov(d, d), g.cov(d, d), 0.05 * g.cov(d, d)) << d;
  }
}

TEST(ProMPTest, LogLikelihoodWithMissingEntriesMatchesStackedGaussian) {
  const ProMP p = randomProMP(3, 4);
  auto rng = makeRng(8, {});
  const int t_count = 6;
  Eigen::VectorXd z = Eigen::VectorXd::LinSpaced(t_count, 0.0, 1.0);
  Eigen::MatrixXd y = p.sampleTrajectory(z, rng, true);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  y(1, 0) = nan;
  y(3, 1) = nan;
  y(3, 2) = nan;
  y(4, 0) = y(4, 1) = y(4, 2) = nan;  // an all-missing row
  // Brute force: stack observed entries, build their joint covariance, evaluate once.
  std::vector<std::pair<int, int>> obs;
  for (int t = 0; t < t_count; ++t)
    for (int d = 0; d < 3; ++d)
      if (!std::isnan(y(t, d))) obs.push_back({t, d});
  const int m = static_cast<int>(obs.size());
  Eigen::MatrixXd h(m, p.weightDim());
  Eigen::VectorXd v(m);
  Eigen::MatrixXd noise = Eigen::MatrixXd::Zero(m, m);
  for (int i = 0; i < m; ++i) {
    h.row(i) = p.basisMatrix(z[obs[i].first]).row(obs[i].second);
    v[i] = y(obs[i].first, obs[i].second);
    for (int j = 0; j < m; ++j)
      if (obs[i].first == obs[j].first) noise(i, j) = p.noiseCov()(obs[i].second, obs[j].second);
  }
  const double brute = gaussianLogDensity(v, h * p.meanWeights(),
                                          h * p.weightCov() * h.transpose() + noise);
  // Woodbury/determinant-lemma evaluation vs dense: round-off only (1e-8 absolute on ~-20).
  EXPECT_NEAR(p.logLikelihood(z, y), brute, 1e-8);
}

TEST(ProMPTest, ExactConditioningMatchesThesisEquations) {
  const ProMP p = randomProMP(3, 5);
  auto rng = makeRng(9, {});
  const Eigen::VectorXd y = randomVector(3, rng);
  const ProMP post = p.conditionedJoint(0.25, Derivative::kPosition, 1.0, y);
  const Gaussian ref =
      thesisConditioning(p, p.basisMatrix(0.25), y, Eigen::MatrixXd::Zero(3, 3));
  // Covariance vs information form on a well-conditioned model (cond ~1e3): 1e-8 relative.
  EXPECT_LT((post.meanWeights() - ref.mean).norm(), 1e-8 * (1 + ref.mean.norm()));
  EXPECT_LT((post.weightCov() - ref.cov).norm(), 1e-8 * (1 + ref.cov.norm()));
  EXPECT_EQ(post.noiseCov(), p.noiseCov());
}

TEST(ProMPTest, GaussianTargetConditioningMatchesEq210ForPositionAndVelocity) {
  const ProMP p = randomProMP(2, 6);
  auto rng = makeRng(10, {});
  const Eigen::VectorXd mu_q = randomVector(2, rng);
  const Eigen::MatrixXd sigma_q = randomSpd(2, rng, 0.01) * 0.2;
  for (auto derivative : {Derivative::kPosition, Derivative::kVelocity}) {
    const double duration = 0.6;
    const ProMP post = p.conditionedJoint(0.7, derivative, duration, mu_q, sigma_q);
    const Gaussian ref = thesisConditioning(p, p.basisMatrix(0.7, derivative, duration), mu_q, sigma_q);
    EXPECT_LT((post.meanWeights() - ref.mean).norm(), 1e-8 * (1 + ref.mean.norm()));
    EXPECT_LT((post.weightCov() - ref.cov).norm(), 1e-8 * (1 + ref.cov.norm()));
  }
}

TEST(ProMPTest, SingularTargetCovarianceAndAliasedOutputWork) {
  const ProMP p = randomProMP(3, 11);
  auto rng = makeRng(12, {});
  const Eigen::VectorXd y = randomVector(3, rng);
  const ProMP exact = p.conditionedJoint(0.5, Derivative::kPosition, 1.0, y);
  // A zero target covariance is the exact case (takes the eigen-decomposition branch).
  const ProMP zero = p.conditionedJoint(0.5, Derivative::kPosition, 1.0, y, Eigen::MatrixXd::Zero(3, 3));
  EXPECT_LT((zero.weightCov() - exact.weightCov()).norm(), 1e-12);
  EXPECT_LT((zero.meanWeights() - exact.meanWeights()).norm(), 1e-12);
  ProMP in_place = p;
  ConditionWorkspace ws;
  in_place.conditionJoint(0.5, Derivative::kPosition, 1.0, y, ws, in_place);
  EXPECT_LT((in_place.weightCov() - exact.weightCov()).norm(), 1e-14);
  EXPECT_LT((in_place.meanWeights() - exact.meanWeights()).norm(), 1e-14);
}

TEST(ProMPTest, ConditionedMeanReachesTargetUpToNoise) {
  // With small Sigma_y the conditioned trajectory passes (almost) through the target: the
  // posterior mean error is bounded by the noise-to-prior variance ratio (~1e-6 here).
  auto rng = makeRng(13, {});
  const BasisFunctions basis;
  const int n = basis.size() * 2;
  const ProMP p(basis, 2, randomVector(n, rng), randomSpd(n, rng, 0.1),
                1e-8 * Eigen::MatrixXd::Identity(2, 2));
  const Eigen::VectorXd y = randomVector(2, rng);
  const ProMP post = p.conditionedJoint(0.8, Derivative::kPosition, 1.0, y);
  EXPECT_LT((post.marginal(0.8).mean - y).norm(), 1e-5);
  EXPECT_LT(post.marginal(0.8).cov.norm(), 1e-6);
}

TEST(ProMPTest, ConditioningHotPathAllocatesNothing) {
#if !TTLAB_COUNT_MALLOC
  GTEST_SKIP() << "malloc is owned by the sanitizer runtime";
#else
  for (int k : {5, 20, 50}) {
    const ProMP p = randomProMP(7, 14, {.num_rbf = k - 2, .rbf_width = 0.1, .poly_degree = 1});
    ConditionWorkspace ws(7, k);
    ProMP out = p;
    auto rng = makeRng(15, {});
    const Eigen::VectorXd y = randomVector(7, rng);
    const Eigen::MatrixXd cov = randomSpd(7, rng, 0.1);
    const Eigen::MatrixXd singular = Eigen::MatrixXd::Zero(7, 7);
    Eigen::VectorXd mean(7);
    Eigen::MatrixXd marginal_cov(7, 7);
    g_allocations = 0;
    g_count_allocations = true;
    p.conditionJoint(0.3, Derivative::kPosition, 1.0, y, ws, out);
    g_count_allocations = false;
    EXPECT_EQ(g_allocations.load(), 0) << "exact, KD=" << 7 * k;
    g_allocations = 0;
    g_count_allocations = true;
    p.conditionJoint(0.3, Derivative::kVelocity, 0.5, y, cov, ws, out);
    g_count_allocations = false;
    EXPECT_EQ(g_allocations.load(), 0) << "Gaussian target, KD=" << 7 * k;
    g_allocations = 0;
    g_count_allocations = true;
    p.conditionJoint(0.3, Derivative::kPosition, 1.0, y, singular, ws, out);
    g_count_allocations = false;
    EXPECT_EQ(g_allocations.load(), 0) << "singular target, KD=" << 7 * k;
    g_allocations = 0;
    g_count_allocations = true;
    p.marginal(0.3, Derivative::kPosition, 1.0, true, mean, marginal_cov);
    g_count_allocations = false;
    EXPECT_EQ(g_allocations.load(), 0) << "marginal, KD=" << 7 * k;
  }
  // Positive control: the counter does see Eigen's heap allocations.
  g_allocations = 0;
  g_count_allocations = true;
  Eigen::VectorXd control = Eigen::VectorXd::LinSpaced(100, 0.0, 1.0);
  g_count_allocations = false;
  EXPECT_GT(g_allocations.load(), 0);
  EXPECT_DOUBLE_EQ(control[99], 1.0);
#endif
}

TEST(ProMPTest, RejectsBadInputsWithClearMessages) {
  const ProMP p = randomProMP(7, 16);
  EXPECT_THAT([&] { p.conditionedJoint(0.5, Derivative::kPosition, 1.0, Eigen::VectorXd::Zero(6)); },
              ThrowsMessage<std::invalid_argument>(
                  "ProMP::conditionJoint: target has 6 entries, expected 7"));
  EXPECT_THAT(
      [&] {
        ProMP(BasisFunctions(), 2, Eigen::VectorXd::Zero(10), Eigen::MatrixXd::Identity(10, 10),
              -Eigen::MatrixXd::Identity(2, 2));
      },
      ThrowsMessage<std::invalid_argument>("ProMP: Sigma_y is not positive definite"));
  EXPECT_THAT([&] { p.marginal(0.5, Derivative::kVelocity, 0.0); },
              ThrowsMessage<std::invalid_argument>(
                  "ProMP::basisVector: duration_s is 0, expected > 0"));
}

}  // namespace
}  // namespace ttlab
