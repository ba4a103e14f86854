// Tests for core/sampling/lloyd.h.
#include "core/sampling/lloyd.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

namespace ttlab {
namespace {

constexpr double kWidth = 0.594, kHeight = 0.42;  // A2, as in the coffee experiment

double minPairDistance(const Eigen::Matrix2Xd& p) {
  double d = 1e9;
  for (int a = 0; a < p.cols(); ++a)
    for (int b = a + 1; b < p.cols(); ++b) d = std::min(d, (p.col(a) - p.col(b)).norm());
  return d;
}

// Largest distance from a grid point of the rectangle to its nearest pattern point.
double coverageRadius(const Eigen::Matrix2Xd& p) {
  double worst = 0.0;
  for (int i = 0; i <= 100; ++i)
    for (int j = 0; j <= 100; ++j) {
      const Eigen::Vector2d q(kWidth * i / 100, kHeight * j / 100);
      double best = 1e9;
      for (int k = 0; k < p.cols(); ++k) best = std::min(best, (p.col(k) - q).norm());
      worst = std::max(worst, best);
    }
  return worst;
}

TEST(LloydTest, SameSeedSamePattern) {
  std::mt19937_64 a(5), b(5), c(6);
  const Eigen::Matrix2Xd pa = lloydRectangle(kWidth, kHeight, 10, a);
  EXPECT_EQ(pa, lloydRectangle(kWidth, kHeight, 10, b));
  EXPECT_NE(pa, lloydRectangle(kWidth, kHeight, 10, c));
}

// Lloyd's points cover the rectangle more evenly than the uniform draws they start from: a
// smaller covering radius and no two points close together. The bounds are loose (a 10-point
// hexagonal-like cover of 0.594 x 0.42 m has a radius near 0.11 m; random draws, 0.2 m or more).
TEST(LloydTest, CoversTheRectangleEvenly) {
  for (std::uint64_t seed : {1, 2, 3, 4}) {
    std::mt19937_64 rng(seed), start(seed);
    const Eigen::Matrix2Xd p = lloydRectangle(kWidth, kHeight, 10, rng);
    LloydOptions none;
    none.max_iterations = 0;
    const Eigen::Matrix2Xd p0 = lloydRectangle(kWidth, kHeight, 10, start, none);
    EXPECT_LT(coverageRadius(p), 0.14) << seed;
    EXPECT_LT(coverageRadius(p), coverageRadius(p0)) << seed;
    EXPECT_GT(minPairDistance(p), 0.12) << seed;
    EXPECT_TRUE((p.row(0).array() > 0).all() && (p.row(0).array() < kWidth).all());
    EXPECT_TRUE((p.row(1).array() > 0).all() && (p.row(1).array() < kHeight).all());
  }
}

// A converged pattern is a fixed point: each point is the centroid of its cell, checked by one
// more iteration started from it (brute force, independent of the loop's stopping rule).
TEST(LloydTest, ConvergedPointsAreCentroidsOfTheirCells) {
  std::mt19937_64 rng(9);
  const Eigen::Matrix2Xd p = lloydRectangle(kWidth, kHeight, 6, rng);
  const int grid = 200;
  Eigen::Matrix2Xd sums = Eigen::Matrix2Xd::Zero(2, 6);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(6);
  for (int i = 0; i < grid; ++i)
    for (int j = 0; j < grid; ++j) {
      const Eigen::Vector2d q((i + 0.5) * kWidth / grid, (j + 0.5) * kHeight / grid);
      Eigen::Index k;
      (p.colwise() - q).colwise().squaredNorm().minCoeff(&k);
      sums.col(k) += q;
      w[k] += 1;
    }
  for (int k = 0; k < 6; ++k) {
    // Tolerance: 1e-6 m, far below the 2 mm grid and above the loop's 1e-7 m stopping step.
    EXPECT_LT((sums.col(k) / w[k] - p.col(k)).norm(), 1e-6) << k;
  }
}

TEST(LloydTest, FarthestPointsAreFarFromTheFixedSet) {
  Eigen::Matrix2Xd fixed(2, 1);
  fixed << 0.0, 0.0;
  const Eigen::Matrix2Xd v = farthestPoints(fixed, kWidth, kHeight, 2, 100);
  // First: the grid cell centre nearest the opposite corner; second: the next farthest from both.
  EXPECT_NEAR(v(0, 0), kWidth - 0.5 * kWidth / 100, 1e-12);
  EXPECT_NEAR(v(1, 0), kHeight - 0.5 * kHeight / 100, 1e-12);
  const double d_second = std::min(v.col(1).norm(), (v.col(1) - v.col(0)).norm());
  EXPECT_GT(d_second, 0.3);
}

TEST(LloydTest, FarthestFirstOrderVisitsEveryPointOnce) {
  Eigen::Matrix2Xd p(2, 4);
  p << 0.0, 0.1, 1.0, 0.5,
       0.0, 0.0, 0.0, 0.0;
  const Eigen::VectorXi order = farthestFirstOrder(p, 1);
  EXPECT_EQ(order, (Eigen::VectorXi(4) << 1, 2, 3, 0).finished());
}

TEST(LloydTest, RejectsBadInput) {
  std::mt19937_64 rng(1);
  EXPECT_THROW(lloydRectangle(0.0, 1.0, 3, rng), std::invalid_argument);
  EXPECT_THROW(lloydRectangle(1.0, 1.0, 0, rng), std::invalid_argument);
  EXPECT_THROW(farthestFirstOrder(Eigen::Matrix2Xd::Zero(2, 3), 3), std::invalid_argument);
}

}  // namespace
}  // namespace ttlab
