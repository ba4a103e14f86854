// Tests for core/promp/basis_functions.h.
#include "core/promp/basis_functions.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace ttlab {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(BasisFunctionsTest, ThesisDefaultHasFiveFunctionsInContractOrder) {
  const BasisFunctions basis;  // 3 RBFs, p = 1
  ASSERT_EQ(basis.size(), 5);
  EXPECT_DOUBLE_EQ(basis.centre(0), 0.0);
  EXPECT_DOUBLE_EQ(basis.centre(1), 0.5);
  EXPECT_DOUBLE_EQ(basis.centre(2), 1.0);
  const double z = 0.3;
  const double w = basis.config().rbf_width;
  const Eigen::VectorXd phi = basis.evaluate(z);
  // Exact formula of the public contract; only round-off separates the two (1e-15).
  for (int k = 0; k < 3; ++k) {
    const double c = k / 2.0;
    EXPECT_NEAR(phi[k], std::exp(-(z - c) * (z - c) / (2 * w * w)), 1e-15) << k;
  }
  EXPECT_DOUBLE_EQ(phi[3], 1.0);
  EXPECT_DOUBLE_EQ(phi[4], z);
}

TEST(BasisFunctionsTest, SingleRbfSitsMidMovementAndNoPolynomialIsAllowed) {
  const BasisFunctions basis({.num_rbf = 1, .rbf_width = 0.2, .poly_degree = -1});
  ASSERT_EQ(basis.size(), 1);
  EXPECT_DOUBLE_EQ(basis.centre(0), 0.5);
  EXPECT_DOUBLE_EQ(basis.evaluate(0.5)[0], 1.0);
}

TEST(BasisFunctionsTest, DerivativesMatchCentralFiniteDifferences) {
  const BasisFunctions basis({.num_rbf = 4, .rbf_width = 0.15, .poly_degree = 3});
  const double h = 1e-5;
  for (double z : {0.0, 0.17, 0.5, 0.93, 1.0}) {
    const Eigen::VectorXd d1 = basis.evaluate(z, Derivative::kVelocity);
    const Eigen::VectorXd d2 = basis.evaluate(z, Derivative::kAcceleration);
    const Eigen::VectorXd fd1 = (basis.evaluate(z + h) - basis.evaluate(z - h)) / (2 * h);
    const Eigen::VectorXd fd2 = (basis.evaluate(z + h, Derivative::kVelocity) -
                                 basis.evaluate(z - h, Derivative::kVelocity)) /
                                (2 * h);
    // Central differences err by O(h^2 f''') ~ 1e-10 * (1/w)^3 ~ 3e-8; round-off ~1e-11 / h.
    EXPECT_LT((d1 - fd1).cwiseAbs().maxCoeff(), 1e-6) << "z=" << z;
    EXPECT_LT((d2 - fd2).cwiseAbs().maxCoeff(), 1e-5) << "z=" << z;
  }
}

TEST(BasisFunctionsTest, RejectsBadConfigurationsWithClearMessages) {
  EXPECT_THAT([] { BasisFunctions({.num_rbf = -1}); },
              ThrowsMessage<std::invalid_argument>(
                  "BasisFunctions: num_rbf is -1, expected >= 0"));
  EXPECT_THAT([] { BasisFunctions({.num_rbf = 2, .rbf_width = 0.0}); },
              ThrowsMessage<std::invalid_argument>(
                  "BasisFunctions: rbf_width is 0, expected > 0"));
  EXPECT_THAT([] { BasisFunctions({.num_rbf = 0, .poly_degree = -1}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("no basis functions")));
  const BasisFunctions basis;
  Eigen::VectorXd wrong(3);
  EXPECT_THAT([&] { basis.evaluate(0.5, Derivative::kPosition, wrong); },
              ThrowsMessage<std::invalid_argument>(
                  "BasisFunctions::evaluate: phi has 3 entries, expected 5"));
}

}  // namespace
}  // namespace ttlab
