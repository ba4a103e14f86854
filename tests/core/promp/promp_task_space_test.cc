// Tests for core/promp/promp_task_space.h.
#include "core/promp/promp_task_space.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <atomic>
#include <cmath>

#include "core/random.h"
#include "core/kinematics/wam_kinematics.h"

// Heap-allocation counter defined in promp_test.cc (same test binary).
extern std::atomic<bool> g_count_allocations;
extern std::atomic<long> g_allocations;

namespace ttlab {
namespace {

using ::testing::ThrowsMessage;

Vector7d hittingPose() {
  Vector7d q;
  q << 0.4, 0.6, -0.2, 1.3, 0.3, -0.4, 0.1;
  return q;
}

// A 7-DoF ProMP whose mean passes through hittingPose() at every phase plus a smooth motion,
// with weight spread sd_rad around it.
ProMP wamProMP(double sd_rad, std::uint64_t seed) {
  const BasisFunctions basis;
  const int k = basis.size();
  auto rng = makeRng(seed, {});
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd mu = Eigen::VectorXd::Zero(7 * k);
  const Vector7d q = hittingPose();
  for (int d = 0; d < 7; ++d) {
    mu[d * k + 3] = q[d];                 // constant term
    mu[d * k + 4] = 0.3 * normal(rng);    // linear term
  }
  Eigen::MatrixXd a(7 * k, 7 * k);
  for (int i = 0; i < 7 * k; ++i)
    for (int j = 0; j < 7 * k; ++j) a(i, j) = normal(rng);
  Eigen::MatrixXd sigma = a * a.transpose() / (7 * k);
  sigma.diagonal().array() += 0.2;
  sigma *= sd_rad * sd_rad;
  return ProMP(basis, 7, mu, sigma, 1e-6 * Eigen::MatrixXd::Identity(7, 7));
}

TEST(TaskSpaceTest, LinearisedDistributionMatchesMonteCarloForSmallSpread) {
  const WamKinematics wam;
  const ProMP p = wamProMP(0.01, 1);
  const double z = 0.4;
  const TaskSpaceGaussian lin = taskSpaceDistribution(p, wam, z);
  auto rng = makeRng(2, {});
  const int n = 20000;
  Eigen::Matrix3Xd xs(3, n);
  Eigen::VectorXd zs(1);
  zs << z;
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd q = p.sampleTrajectory(zs, rng, false).row(0).transpose();
    xs.col(i) = wam.position(q);
  }
  const Eigen::Vector3d mean = xs.rowwise().mean();
  const Eigen::Matrix3Xd c = xs.colwise() - mean;
  const Eigen::Matrix3d cov = c * c.transpose() / (n - 1);
  // 1 cm joint spread: the linearisation bias is second order, ~ |d2f| sd^2 * D / 2 ~ 4e-4 m;
  // Monte Carlo standard error of the covariance is ~1% for 20000 samples; allow 5% relative.
  EXPECT_LT((lin.mean - mean).norm(), 6e-4);
  EXPECT_LT((lin.cov - cov).norm() / cov.norm(), 0.05);
}

TEST(TaskSpaceTest, LogPosteriorGradientMatchesFiniteDifferences) {
  const WamKinematics wam;
  const ProMP p = wamProMP(0.1, 3);
  const Eigen::Vector3d mu_x(0.5, 0.3, 0.6);
  const Eigen::Matrix3d sigma_x = 1e-3 * Eigen::Matrix3d::Identity();
  Eigen::VectorXd y = hittingPose();
  y[2] += 0.1;
  Eigen::VectorXd grad;
  taskSpaceLogPosterior(p, wam, 0.5, mu_x, sigma_x, y, &grad);
  const double h = 1e-6;
  for (int i = 0; i < 7; ++i) {
    Eigen::VectorXd plus = y, minus = y;
    plus[i] += h;
    minus[i] -= h;
    const double fd = (taskSpaceLogPosterior(p, wam, 0.5, mu_x, sigma_x, plus) -
                       taskSpaceLogPosterior(p, wam, 0.5, mu_x, sigma_x, minus)) /
                      (2 * h);
    // Values are O(1e3); round-off ~1e-13 / h ~ 1e-7 relative; allow 1e-5 relative.
    EXPECT_NEAR(grad[i], fd, 1e-5 * (1 + std::abs(fd))) << i;
  }
}

TEST(TaskSpaceTest, LaplaceConditioningFindsStationaryPointAndMovesRacketToTarget) {
  const WamKinematics wam;
  const ProMP p = wamProMP(0.2, 4);
  const double z = 0.5;
  const TaskSpaceGaussian before = taskSpaceDistribution(p, wam, z);
  const Eigen::Vector3d mu_x = before.mean + Eigen::Vector3d(0.10, -0.08, 0.05);
  const Eigen::Matrix3d sigma_x = 1e-4 * Eigen::Matrix3d::Identity();  // 1 cm
  TaskSpaceWorkspace ws;
  ProMP out = p;
  const LaplaceInfo info = conditionTaskSpace(p, wam, z, mu_x, sigma_x, ws, out);
  ASSERT_TRUE(info.converged);
  // Line 1 of Algorithm 3: mu_q maximises the objective, so its gradient vanishes there.
  Eigen::VectorXd grad;
  taskSpaceLogPosterior(p, wam, z, mu_x, sigma_x, ws.mu_q, &grad);
  EXPECT_LT(grad.norm(), 1e-6 * (1 + ws.mu_q.norm()) * 1e3);
  // Lines 2-3: Sigma_q is the inverse Gauss-Newton Hessian, here formed with explicit inverses.
  const Gaussian marginal = p.marginal(z, Derivative::kPosition, 1.0, true);
  Eigen::Vector3d p_W;
  Eigen::Matrix3Xd jac(3, 7);
  wam.positionJacobian(ws.mu_q, p_W, jac);
  const Eigen::MatrixXd hessian =
      marginal.cov.inverse() + jac.transpose() * sigma_x.inverse() * jac;
  EXPECT_LT((ws.sigma_q - hessian.inverse()).norm(), 1e-8 * ws.sigma_q.norm());
  // The adapted ProMP's racket sits at the Laplace compromise f(mu_q) (Sigma_y is tiny, so
  // conditioning on N(mu_q, Sigma_q) reproduces mu_q up to 1e-5), much closer to the target than
  // the 14 cm it started from.
  const TaskSpaceGaussian after = taskSpaceDistribution(out, wam, z);
  EXPECT_LT((after.mean - wam.position(ws.mu_q)).norm(), 1e-4);
  EXPECT_LT((after.mean - mu_x).norm(), 0.5 * (before.mean - mu_x).norm());
  EXPECT_LT(after.cov.trace(), before.cov.trace());
}

TEST(TaskSpaceTest, TaskSpaceConditioningAllocatesNothingOnceSized) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "malloc is owned by the sanitizer runtime";
#else
  const WamKinematics wam;
  const ProMP p = wamProMP(0.2, 5);
  TaskSpaceWorkspace ws(7, p.basisSize());
  ProMP out = p;
  const Eigen::Vector3d mu_x = taskSpaceDistribution(p, wam, 0.5).mean + Eigen::Vector3d(0.05, 0, 0);
  const Eigen::Matrix3d sigma_x = 1e-4 * Eigen::Matrix3d::Identity();
  g_allocations = 0;
  g_count_allocations = true;
  conditionTaskSpace(p, wam, 0.5, mu_x, sigma_x, ws, out);
  taskSpaceDistribution(p, wam, 0.5, false, ws);
  g_count_allocations = false;
  EXPECT_EQ(g_allocations.load(), 0);
#endif
}

TEST(TaskSpaceTest, RejectsMismatchedKinematics) {
  const WamKinematics wam;
  const ProMP p(BasisFunctions(), 3);
  EXPECT_THAT([&] { taskSpaceDistribution(p, wam, 0.5); },
              ThrowsMessage<std::invalid_argument>(
                  "taskSpaceDistribution: kinematics has 7 joints, the ProMP 3 DoFs"));
}

}  // namespace
}  // namespace ttlab
