// Tests for core/forecast/physics_forecaster.h.
#include "core/forecast/physics_forecaster.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/random.h"

namespace ttlab {
namespace {

using ::testing::HasSubstr;

constexpr double kDt = 1.0 / 180.0;

// A spin-free gun launch towards the far side of the table (it bounces on the table).
BallState launch(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BallState s;
  s.p_W = {0.3 * u(rng), -1.6, 1.0 + 0.1 * u(rng)};
  s.v_W = {0.4 * u(rng), 4.5 + 0.7 * u(rng), 1.0 + 0.5 * u(rng)};
  return s;
}

std::vector<BallObservation> observe(const Flight& f, int n, double noise_m, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, noise_m);
  std::vector<BallObservation> obs;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d e(noise(rng), noise(rng), noise(rng));
    obs.push_back({f.samples[k].t_s, f.samples[k].state.p_W + e});
  }
  return obs;
}

Flight simulate(const BallState& s, double duration_s = 1.0) {
  FlightOptions o;
  o.duration_s = duration_s;
  o.stop_at_floor = false;
  return simulateBallFlight(BallParams{}, TableGeometry{}, tableSurface(), s, o);
}

TEST(PhysicsForecasterTest, ExactOnNoiseFreeSpinFreeFlightThroughTheBounce) {
  auto rng = makeRng(1, {});
  for (int trial = 0; trial < 5; ++trial) {
    const Flight f = simulate(launch(rng));
    ASSERT_GE(f.table_bounce_times_s.size(), 1u);
    const auto obs = observe(f, 30, 0.0, rng);
    const int n = static_cast<int>(f.samples.size());
    const ForecastGrid grid{f.samples[30].t_s, kDt, n - 30};
    const BallForecast fc = PhysicsForecaster().forecast(obs, grid, 0, rng);
    double worst = 0;
    for (int k = 0; k < grid.num_steps; ++k) {
      worst = std::max(worst, (fc.mean_WBall_m[k] - f.samples[30 + k].state.p_W).norm());
    }
    // Same flight law as the data: only the Gauss-Newton convergence (~1e-10) and RK4 round-off
    // differ, amplified by the bounce; 1 um bounds both with margin.
    EXPECT_LT(worst, 1e-6) << "trial " << trial;
  }
}

TEST(PhysicsForecasterTest, PolynomialOnlyStateIsBiasedByDrag) {
  // Why the physics refinement exists: a quadratic cannot follow drag; 150 frames ahead its
  // velocity error has grown to ~1 mm, 1000x the refined model's error bound above.
  auto rng = makeRng(2, {});
  const Flight f = simulate(launch(rng));
  const auto obs = observe(f, 30, 0.0, rng);
  PhysicsForecasterConfig config;
  config.fit.refine_with_physics = false;
  const ForecastGrid grid{f.samples[150].t_s, kDt, 1};
  const BallForecast fc = PhysicsForecaster(config).forecast(obs, grid, 0, rng);
  EXPECT_GT((fc.mean_WBall_m[0] - f.samples[150].state.p_W).norm(), 5e-4);
}

TEST(PhysicsForecasterTest, CovarianceIsCalibratedUnderObservationNoise) {
  // With 1 cm noise and the true noise level configured, the squared Mahalanobis distance of the
  // truth is chi-square with 3 dof (mean 3). 300 flights give a standard error of ~0.14 for the
  // mean; [2.4, 3.7] allows ~4 standard errors. 45 frames is before the bounce: linearising the
  // bounce (whose time is uncertain) is what the tracker's gate, not this bound, has to live with.
  auto rng = makeRng(3, {});
  double sum = 0;
  const int trials = 300;
  for (int t = 0; t < trials; ++t) {
    const Flight f = simulate(launch(rng));
    const auto obs = observe(f, 30, 0.01, rng);
    const ForecastGrid grid{f.samples[45].t_s, kDt, 1};
    const BallForecast fc = PhysicsForecaster().forecast(obs, grid, 0, rng);
    const Eigen::Vector3d e = f.samples[45].state.p_W - fc.mean_WBall_m[0];
    sum += e.dot(fc.cov_WBall_m2[0].ldlt().solve(e));
  }
  EXPECT_GT(sum / trials, 2.4);
  EXPECT_LT(sum / trials, 3.7);
}

TEST(PhysicsForecasterTest, DropsOutliersInTheFitWindow) {
  auto rng = makeRng(4, {});
  const Flight f = simulate(launch(rng));
  auto obs = observe(f, 30, 0.0, rng);
  obs[7].p_WBall_m += Eigen::Vector3d(0.4, 0.0, 0.0);
  obs[21].p_WBall_m += Eigen::Vector3d(0.0, -0.2, 0.3);
  obs[12].p_WBall_m.setConstant(std::numeric_limits<double>::quiet_NaN());
  const BallStateFit fit = fitBallState(NoSpinFlightModel{}, obs, StateFitOptions{});
  EXPECT_EQ(fit.dropped, 2);
  EXPECT_EQ(fit.used, 27);
  const ForecastGrid grid{f.samples[100].t_s, kDt, 1};
  const BallForecast fc = PhysicsForecaster().forecast(obs, grid, 0, rng);
  // Both outliers out, the rest noise-free: exact as above.
  EXPECT_LT((fc.mean_WBall_m[0] - f.samples[100].state.p_W).norm(), 1e-6);
}

TEST(PhysicsForecasterTest, SamplesMatchTheLinearisedMoments) {
  // 4000 samples: the sample mean is within ~4 standard errors of the propagated mean, and the
  // sample variance within 10% of the propagated one (linearisation vs exact propagation).
  auto rng = makeRng(5, {});
  const Flight f = simulate(launch(rng));
  const auto obs = observe(f, 30, 0.01, rng);
  const ForecastGrid grid{f.samples[60].t_s, kDt, 1};
  const BallForecast fc = PhysicsForecaster().forecast(obs, grid, 4000, rng);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& s : fc.samples_WBall_m) mean += s[0];
  mean /= 4000;
  Eigen::Vector3d var = Eigen::Vector3d::Zero();
  for (const auto& s : fc.samples_WBall_m) var += (s[0] - mean).cwiseAbs2();
  var /= 3999;
  for (int a = 0; a < 3; ++a) {
    const double sd = std::sqrt(fc.cov_WBall_m2[0](a, a));
    EXPECT_NEAR(mean[a], fc.mean_WBall_m[0][a], 4 * sd / std::sqrt(4000.0)) << "axis " << a;
    EXPECT_NEAR(var[a] / fc.cov_WBall_m2[0](a, a), 1.0, 0.1) << "axis " << a;
  }
}

TEST(PhysicsForecasterTest, RejectsTooFewObservationsAndGridsInThePast) {
  auto rng = makeRng(6, {});
  const Flight f = simulate(launch(rng));
  auto obs = observe(f, 3, 0.0, rng);
  try {
    PhysicsForecaster().forecast(obs, {0.5, kDt, 1}, 0, rng);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "fitBallState: got 3 valid observations, expected at least 4");
  }
  obs = observe(f, 30, 0.0, rng);
  try {
    PhysicsForecaster().forecast(obs, {-0.1, kDt, 1}, 0, rng);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("propagateStateForecast: grid starts at -0.1 s, before"));
  }
}

}  // namespace
}  // namespace ttlab
