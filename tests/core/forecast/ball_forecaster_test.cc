// Tests for core/forecast/ball_forecaster.h.
#include "core/forecast/ball_forecaster.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/random.h"

namespace ttlab {
namespace {

TEST(BallForecasterTest, MomentsFromSamplesMatchBruteForce) {
  auto rng = makeRng(1, {});
  std::normal_distribution<double> n(0.0, 1.0);
  BallForecast f;
  f.t_s = {0.0, 0.1};
  f.samples_WBall_m.assign(5, std::vector<Eigen::Vector3d>(2));
  for (auto& s : f.samples_WBall_m)
    for (auto& p : s) p = Eigen::Vector3d(n(rng), n(rng), n(rng));
  const Eigen::Matrix3d extra = 0.01 * Eigen::Matrix3d::Identity();
  setMomentsFromSamples(&f, extra);
  Eigen::MatrixXd X(5, 3);
  for (int s = 0; s < 5; ++s) X.row(s) = f.samples_WBall_m[s][1].transpose();
  const Eigen::RowVector3d mean = X.colwise().mean();
  const Eigen::MatrixXd centred = X.rowwise() - mean;
  const Eigen::Matrix3d cov = centred.transpose() * centred / 4.0 + extra;
  // Same arithmetic in another order: 1e-12 is round-off.
  EXPECT_LT((f.mean_WBall_m[1] - mean.transpose()).norm(), 1e-12);
  EXPECT_LT((f.cov_WBall_m2[1] - cov).norm(), 1e-12);
}

TEST(BallForecasterTest, LogLikelihoodOfIsotropicGaussian) {
  BallForecast f;
  f.t_s = {0.0};
  f.mean_WBall_m = {Eigen::Vector3d(1, 2, 3)};
  f.cov_WBall_m2 = {0.04 * Eigen::Matrix3d::Identity()};
  const Eigen::Vector3d p(1.2, 2, 3);
  const double expected = -0.5 * (1.0 + 3 * std::log(0.04) + 3 * std::log(2 * std::numbers::pi));
  EXPECT_NEAR(f.logLikelihood(0, p, 0.0), expected, 1e-12);
  EXPECT_THROW(f.logLikelihood(1, p), std::invalid_argument);
}

TEST(BallForecasterTest, MomentsNeedTwoSamples) {
  BallForecast f;
  f.t_s = {0.0};
  f.samples_WBall_m = {{Eigen::Vector3d::Zero()}};
  try {
    setMomentsFromSamples(&f);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "setMomentsFromSamples: got 1 samples, expected at least 2");
  }
}

}  // namespace
}  // namespace ttlab
