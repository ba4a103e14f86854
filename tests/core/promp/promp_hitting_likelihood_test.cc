// Tests for core/promp/promp_hitting_likelihood.h.
#include "core/promp/promp_hitting_likelihood.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/gaussian.h"
#include "core/random.h"

namespace ttlab {
namespace {

// Task point = the joint vector itself (3 DoFs): the racket distribution is the ProMP marginal.
class IdentityKinematics final : public ForwardKinematics {
 public:
  int dofs() const override { return 3; }
  void positionJacobian(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Vector3d& p_W,
                        Eigen::Ref<Eigen::Matrix3Xd> J_W) const override {
    p_W = q;
    J_W.setIdentity();
  }
  Eigen::Isometry3d taskPose(const Eigen::Ref<const Eigen::VectorXd>& q) const override {
    return Eigen::Isometry3d(Eigen::Translation3d(Eigen::Vector3d(q)));
  }
};

// A racket sweeping 1 m along x over its phase, with 2 cm spread.
ProMP sweepProMP() {
  const BasisFunctions basis({.num_rbf = 0, .poly_degree = 1});  // y = w0 + w1 z
  Eigen::VectorXd mu(6);
  mu << -0.5, 1.0, 0.0, 0.0, 0.2, 0.0;
  return ProMP(basis, 3, mu, 4e-4 * Eigen::MatrixXd::Identity(6, 6),
               1e-6 * Eigen::MatrixXd::Identity(3, 3));
}

// A ball moving along -y across the racket's path (the x axis at height 0.2 m), crossing it at
// x = x_cross at time t_cross: only one racket phase can meet it.
BallTrajectoryGaussian crossingBall(double t_cross, double x_cross) {
  BallTrajectoryGaussian ball;
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.01 * i;
    ball.t_s.push_back(t);
    ball.mean_W.push_back(Eigen::Vector3d(x_cross, -3.0 * (t - t_cross), 0.2));
    ball.cov_W.push_back(1e-4 * Eigen::Matrix3d::Identity());
  }
  return ball;
}

TEST(HittingLikelihoodTest, HitDensityIsTheGaussianOverlapIntegral) {
  TaskSpaceGaussian ball{Eigen::Vector3d(0.1, 0.0, 0.2), 0.01 * Eigen::Matrix3d::Identity()};
  TaskSpaceGaussian racket{Eigen::Vector3d(0.0, 0.05, 0.25), Eigen::Matrix3d::Zero()};
  racket.cov << 0.02, 0.005, 0.0, 0.005, 0.01, 0.0, 0.0, 0.0, 0.015;
  // Monte Carlo of eq. 2.15: E_{x ~ ball}[N(x | racket)].
  auto rng = makeRng(1, {});
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 200000;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d x = ball.mean + 0.1 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    sum += std::exp(gaussianLogDensity(x, racket.mean, racket.cov));
  }
  // Relative Monte Carlo error ~ 1/sqrt(n) * (cv ~ 1.5) ~ 0.3%; allow 2%.
  EXPECT_NEAR(std::exp(logHitDensity(ball, racket)) / (sum / n), 1.0, 0.02);
}

TEST(HittingLikelihoodTest, MaximiserRecoversTheStartTimeThatMeetsTheBall) {
  const IdentityKinematics fk;
  const RacketPhaseTable table = racketPhaseTable(sweepProMP(), fk, 201);
  // The racket is at x = -0.5 + z; a ball at x = 0 at t = 1.0 s meets the middle of the sweep
  // (z = 0.5) if t0 + 0.5 T = 1.0 s.
  const BallTrajectoryGaussian ball = crossingBall(1.0, 0.0);
  const HitTimeSearch search{.t0_min_s = 0.0, .t0_max_s = 1.5, .t0_steps = 301,
                             .durations_s = {0.5}};
  const HitTimeResult best = maximiseHittingLikelihood(table, ball, search);
  // Grid step 5 ms; the Gaussian prior is centred at z = 0.5 so the optimum is t0 = 0.75 s.
  EXPECT_NEAR(best.t0_s, 0.75, 0.011);
  EXPECT_DOUBLE_EQ(best.duration_s, 0.5);
  EXPECT_TRUE(hittingIsSafe(best.log_likelihood, -10.0));
}

TEST(HittingLikelihoodTest, GaussianPriorPrefersHittingMidMovement) {
  const IdentityKinematics fk;
  const RacketPhaseTable table = racketPhaseTable(sweepProMP(), fk, 201);
  // Ball crossing the sweep at x = 0.4 (z = 0.9 of the racket path): with a uniform prior any
  // t0 aligning z = 0.9 works equally; the Gaussian prior pays for the late phase.
  const BallTrajectoryGaussian ball = crossingBall(1.0, 0.4);
  const HitTimeSearch search{.t0_min_s = 0.0, .t0_max_s = 1.5, .t0_steps = 301,
                             .durations_s = {0.5}};
  const HitTimeResult uniform =
      maximiseHittingLikelihood(table, ball, search, {.prior = HitTimePrior::kUniform});
  const HitTimeResult gaussian = maximiseHittingLikelihood(table, ball, search);
  EXPECT_GT(uniform.log_likelihood, gaussian.log_likelihood);
  // Uniform: racket phase z = 0.9 at the crossing, t0 + 0.9 * 0.5 = 1.0 s +- a grid step.
  EXPECT_NEAR(uniform.t0_s, 0.55, 0.011);
  // Gaussian: the prior pulls the hit toward mid-movement within the racket's 3 cm spread, i.e.
  // a slightly later start (by less than 0.03 s = 0.06 of phase).
  EXPECT_GT(gaussian.t0_s, uniform.t0_s);
  EXPECT_LT(gaussian.t0_s, uniform.t0_s + 0.03);
}

TEST(HittingLikelihoodTest, TrapezoidMatchesFineQuadrature) {
  const IdentityKinematics fk;
  const ProMP p = sweepProMP();
  const BallTrajectoryGaussian ball = crossingBall(1.0, 0.1);
  const double t0 = 0.7, duration = 0.5;
  const double coarse = logHittingLikelihood(racketPhaseTable(p, fk, 101), ball, t0, duration);
  const double fine = logHittingLikelihood(racketPhaseTable(p, fk, 4001), ball, t0, duration);
  // The integrand is smooth on the 0.01 phase grid (ball crosses in ~0.03 of phase): 1% in H.
  EXPECT_NEAR(coarse, fine, 0.01);
}

TEST(HittingLikelihoodTest, DistantBallFailsTheSafetyCheck) {
  const IdentityKinematics fk;
  const RacketPhaseTable table = racketPhaseTable(sweepProMP(), fk, 101);
  BallTrajectoryGaussian ball = crossingBall(1.0, 0.0);
  for (auto& m : ball.mean_W) m.z() += 1.0;  // passes 1 m above the racket
  const HitTimeResult best = maximiseHittingLikelihood(
      table, ball, {.t0_min_s = 0.0, .t0_max_s = 1.5, .t0_steps = 151, .durations_s = {0.5}});
  EXPECT_FALSE(hittingIsSafe(best.log_likelihood, -10.0));
  // Outside the ball's time span there is no hit at all.
  EXPECT_EQ(logHittingLikelihood(table, ball, 5.0, 0.5), -std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace ttlab
