// Tests for core/promp/promp_learning.h.
#include "core/promp/promp_learning.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>

#include "core/random.h"

namespace ttlab {
namespace {

using ::testing::ThrowsMessage;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A 2-DoF reference ProMP (K = 5) with correlated DoFs.
ProMP referenceProMP() {
  const BasisFunctions basis;
  Eigen::VectorXd mu(10);
  mu << 0.5, -0.2, 0.8, 0.1, -0.3, -0.4, 0.6, 0.2, -0.1, 0.3;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(10, 10);
  for (int i = 0; i < 10; ++i) {
    a(i, i) = 0.2 + 0.02 * i;
    a(i, (i + 5) % 10) = 0.1;  // cross-DoF coupling
  }
  const Eigen::MatrixXd sigma_w = a * a.transpose();
  Eigen::MatrixXd sigma_y(2, 2);
  sigma_y << 4e-4, 1e-4, 1e-4, 3e-4;
  return ProMP(basis, 2, mu, sigma_w, sigma_y);
}

std::vector<Demonstration> sampleDemos(const ProMP& p, int n, std::uint64_t seed,
                                       double missing_prob = 0.0) {
  std::vector<Demonstration> demos;
  for (int i = 0; i < n; ++i) {
    auto rng = makeRng(seed, {static_cast<std::uint64_t>(i)});
    std::uniform_int_distribution<int> length(30, 60);
    std::uniform_real_distribution<double> duration(0.4, 0.6), u(0.0, 1.0);
    const int t_count = length(rng);
    const double t_total = duration(rng);
    Demonstration demo;
    demo.t_s = Eigen::VectorXd::LinSpaced(t_count, 1.0, 1.0 + t_total);
    demo.y = p.sampleTrajectory(demonstrationPhase(demo.t_s), rng, true);
    for (int t = 0; t < t_count; ++t)
      for (int d = 0; d < demo.y.cols(); ++d)
        if (u(rng) < missing_prob) demo.y(t, d) = kNaN;
    demos.push_back(demo);
  }
  return demos;
}

double sumLogLikelihood(const ProMP& p, const std::vector<Demonstration>& demos) {
  double total = 0.0;
  for (const auto& d : demos) total += p.logLikelihood(demonstrationPhase(d.t_s), d.y);
  return total;
}

TEST(PrompLearningTest, MleRecoversKnownParametersFromManyDemonstrations) {
  const ProMP ref = referenceProMP();
  const auto demos = sampleDemos(ref, 2000, 1);
  const ProMP learned = learnProMP(BasisFunctions(), demos, {.method = LearningMethod::kMle});
  // Mean: standard error per weight ~ sqrt(0.1 / 2000) ~ 7e-3; allow a 0.05 norm over 10 weights.
  EXPECT_LT((learned.meanWeights() - ref.meanWeights()).norm(), 0.05);
  // Covariance: relative Frobenius error of a 2000-sample estimate ~ sqrt(10 / 2000) ~ 7%.
  EXPECT_LT((learned.weightCov() - ref.weightCov()).norm() / ref.weightCov().norm(), 0.15);
  EXPECT_LT((learned.noiseCov() - ref.noiseCov()).norm() / ref.noiseCov().norm(), 0.1);
}

TEST(PrompLearningTest, MleLogLikelihoodNeverDecreasesWithMissingData) {
  const auto demos = sampleDemos(referenceProMP(), 20, 2, /*missing_prob=*/0.2);
  LearningReport report;
  learnProMP(BasisFunctions(), demos, {.method = LearningMethod::kMle, .iterations = 40}, &report);
  ASSERT_EQ(report.log_likelihood.size(), 41u);
  EXPECT_EQ(report.iterations, 40);
  for (std::size_t i = 1; i < report.log_likelihood.size(); ++i) {
    // EM is monotone in exact arithmetic; allow round-off of 1e-9 relative.
    EXPECT_GE(report.log_likelihood[i],
              report.log_likelihood[i - 1] - 1e-9 * std::abs(report.log_likelihood[i - 1]))
        << "iteration " << i;
  }
  EXPECT_GT(report.log_likelihood.back(), report.log_likelihood.front() + 100.0);
}

TEST(PrompLearningTest, ReportedLogLikelihoodEqualsModelLogLikelihood) {
  const auto demos = sampleDemos(referenceProMP(), 8, 3, 0.1);
  for (auto method : {LearningMethod::kMap, LearningMethod::kEmDirac, LearningMethod::kLsm}) {
    LearningReport report;
    const ProMP p = learnProMP(BasisFunctions(), demos, {.method = method, .iterations = 5}, &report);
    // Two independent implementations of log p(Y | theta) (pattern-grouped vs per-row): 1e-7 rel.
    const double direct = sumLogLikelihood(p, demos);
    EXPECT_NEAR(report.log_likelihood.back(), direct, 1e-7 * std::abs(direct))
        << learningMethodName(method);
  }
}

TEST(PrompLearningTest, MapIsTheEq24BlendOfMleAndItsBlockDiagonal) {
  const auto demos = sampleDemos(referenceProMP(), 4, 4);
  // One iteration from the same initial values: both see the same E-step, so the MAP update must
  // be (N0 blockdiag(S*) + N S*) / (N + N0) with N0 = 2 KD + 2 exactly (round-off, 1e-12).
  const ProMP mle = learnProMP(BasisFunctions(), demos, {.method = LearningMethod::kMle, .iterations = 1});
  const ProMP map = learnProMP(BasisFunctions(), demos, {.method = LearningMethod::kMap, .iterations = 1});
  const double n = 4, n0 = 2 * 10 + 2;
  const Eigen::MatrixXd expected =
      (n0 * blockDiagonal(mle.weightCov(), 5) + n * mle.weightCov()) / (n + n0);
  EXPECT_LT((map.weightCov() - expected).norm(), 1e-12 * expected.norm());
  EXPECT_LT((map.meanWeights() - mle.meanWeights()).norm(), 1e-12);
}

TEST(PrompLearningTest, MapIsBetterConditionedThanMleWithFewDemonstrations) {
  // 7 demonstrations: more than K = 5 (blocks identifiable) but fewer than KD = 10.
  const auto demos = sampleDemos(referenceProMP(), 7, 5);
  auto cond = [](const Eigen::MatrixXd& m) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m);
    return eig.eigenvalues().maxCoeff() / eig.eigenvalues().minCoeff();
  };
  const ProMP mle = learnProMP(BasisFunctions(), demos, {.method = LearningMethod::kMle, .iterations = 50});
  const ProMP map = learnProMP(BasisFunctions(), demos, {.method = LearningMethod::kMap, .iterations = 50});
  // Figure 2.4: with N < KD the MLE is near-singular, the prior keeps MAP far better conditioned.
  EXPECT_GT(cond(mle.weightCov()), 10.0 * cond(map.weightCov()));
}

TEST(PrompLearningTest, BlockDiagonalMleHasNoCrossDofBlocks) {
  const auto demos = sampleDemos(referenceProMP(), 10, 6);
  const ProMP p = learnProMP(BasisFunctions(), demos, {.method = LearningMethod::kMleBlockDiag, .iterations = 10});
  EXPECT_EQ(p.weightCov().block(0, 5, 5, 5).norm(), 0.0);
  EXPECT_GT(p.weightCov().block(0, 0, 5, 5).norm(), 0.0);
}

TEST(PrompLearningTest, LeastSquaresMatchesEq25To27) {
  const auto demos = sampleDemos(referenceProMP(), 5, 7);
  const double lambda = 1e-3;
  const ProMP p = learnProMP(BasisFunctions(), demos, {.method = LearningMethod::kLsm, .lsm_ridge = lambda});
  const BasisFunctions basis;
  Eigen::MatrixXd w(10, 5);
  for (int n = 0; n < 5; ++n) {
    const Eigen::VectorXd z = demonstrationPhase(demos[n].t_s);
    const int t_count = static_cast<int>(z.size());
    Eigen::MatrixXd big(2 * t_count, 10);
    Eigen::VectorXd y(2 * t_count);
    const ProMP shape(basis, 2);
    for (int t = 0; t < t_count; ++t) {
      big.middleRows(2 * t, 2) = shape.basisMatrix(z[t]);
      y.segment(2 * t, 2) = demos[n].y.row(t).transpose();
    }
    w.col(n) = (big.transpose() * big + lambda * Eigen::MatrixXd::Identity(10, 10))
                   .ldlt().solve(big.transpose() * y);
  }
  const Eigen::VectorXd mu = w.rowwise().mean();
  const Eigen::MatrixXd c = w.colwise() - mu;
  EXPECT_LT((p.meanWeights() - mu).norm(), 1e-9);
  EXPECT_LT((p.weightCov() - c * c.transpose() / 5).norm(), 1e-9);
}

TEST(PrompLearningTest, ToleranceModeStopsWhenImprovementIsSmall) {
  const auto demos = sampleDemos(referenceProMP(), 10, 8);
  LearningReport report;
  learnProMP(BasisFunctions(), demos, {.method = LearningMethod::kMap, .tolerance = 1e-3}, &report);
  ASSERT_TRUE(report.converged);
  const auto& ll = report.log_likelihood;
  EXPECT_LT(std::abs(ll.back() - ll[ll.size() - 2]), 1e-3);
  EXPECT_GE(std::abs(ll[ll.size() - 2] - ll[ll.size() - 3]), 1e-3);
  EXPECT_EQ(report.num_demos, 10);
  EXPECT_GT(report.mean_duration_s, 0.4);
  EXPECT_LT(report.mean_duration_s, 0.6);
}

TEST(PrompLearningTest, RejectsDegenerateDemonstrations) {
  Demonstration one{Eigen::VectorXd::Constant(1, 0.0), Eigen::MatrixXd::Zero(1, 2)};
  EXPECT_THAT([&] { learnProMP(BasisFunctions(), std::vector<Demonstration>{one}); },
              ThrowsMessage<std::invalid_argument>(
                  "demonstrationPhase: demonstration has 1 samples, expected >= 2"));
  Demonstration flat{Eigen::VectorXd::Constant(3, 2.0), Eigen::MatrixXd::Zero(3, 2)};
  EXPECT_THAT([&] { learnProMP(BasisFunctions(), std::vector<Demonstration>{flat}); },
              ThrowsMessage<std::invalid_argument>(
                  "demonstrationPhase: demonstration has zero duration"));
  EXPECT_THAT([] { parseLearningMethod("bayes"); },
              ThrowsMessage<std::invalid_argument>(
                  "parseLearningMethod: method is 'bayes', expected one of map, mle, "
                  "mle-blockdiag, em-dirac, lsm"));
}

}  // namespace
}  // namespace ttlab
