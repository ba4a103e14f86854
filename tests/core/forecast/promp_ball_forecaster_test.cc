// Tests for core/forecast/promp_ball_forecaster.h.
#include "core/forecast/promp_ball_forecaster.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/ball/ball_physics.h"
#include "core/random.h"

namespace ttlab {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr double kDt = 1.0 / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A gun like the world's (models/README.md): muzzle near (0, 1.6, 1.0), towards the robot at
// y < 0, 6 +- 0.3 m/s at 0.35 +- 0.05 rad elevation, +-0.08 rad azimuth, no spin.
BallState gunLaunch(std::mt19937_64& rng, double speed_mps = 6.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double speed = speed_mps + 0.3 * u(rng), el = 0.35 + 0.05 * u(rng), az = 0.08 * u(rng);
  BallState s;
  s.p_W = {0.05 * u(rng), 1.6 + 0.05 * u(rng), 1.0 + 0.03 * u(rng)};
  s.v_W = speed * Eigen::Vector3d(std::sin(az) * std::cos(el), -std::cos(az) * std::cos(el),
                                  std::sin(el));
  return s;
}

struct TestFlight {
  SampledTrajectory observed;  // t0_s = launch
  SampledTrajectory truth;
};

// 1.2 s of flight at 180 Hz (the floor is ignored), seen with `noise_m` and 5% missing frames.
TestFlight simulateFlight(std::mt19937_64& rng, double noise_m, double speed_mps = 6.0) {
  FlightOptions options;
  options.duration_s = 1.2;
  options.stop_at_floor = false;
  const Flight f =
      simulateBallFlight(BallParams{}, TableGeometry{}, tableSurface(), gunLaunch(rng, speed_mps),
                         options);
  TestFlight out;
  out.observed.dt_s = out.truth.dt_s = kDt;
  std::normal_distribution<double> noise(0.0, noise_m);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const FlightSample& s : f.samples) {
    out.truth.p_WBall_m.push_back(s.state.p_W);
    Eigen::Vector3d p = s.state.p_W + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    if (unit(rng) < 0.05) p = Eigen::Vector3d::Constant(kNaN);
    out.observed.p_WBall_m.push_back(p);
  }
  return out;
}

class BallProMPForecasterTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto rng = makeRng(7, {1});
    std::vector<SampledTrajectory> train;
    for (int i = 0; i < 80; ++i) train.push_back(simulateFlight(rng, 0.01).observed);
    model_ = new BallProMPForecaster(BallProMPForecaster::train(train, BallProMPConfig{}, &report_));
  }
  static void TearDownTestSuite() {
    delete model_;
    model_ = nullptr;
  }
  static BallProMPForecaster* model_;
  static LearningReport report_;
};

BallProMPForecaster* BallProMPForecasterTest::model_ = nullptr;
LearningReport BallProMPForecasterTest::report_;

TEST_F(BallProMPForecasterTest, LearnsWithAlgorithmOneAndImprovesTheLikelihood) {
  EXPECT_EQ(model_->promp().dofs(), 3);
  EXPECT_EQ(model_->promp().basisSize(), 14);
  ASSERT_GE(report_.log_likelihood.size(), 2u);
  // MAP-EM never decreases the posterior; the likelihood part may wobble by round-off only.
  EXPECT_GT(report_.log_likelihood.back(), report_.log_likelihood.front() + 1e3);
  // The learned noise holds the vision noise (1 cm) and the misfit of 8 basis functions to a
  // bouncing flight: it must exceed the noise but stay at the cm scale, not metres.
  const Eigen::Vector3d sd = model_->promp().noiseCov().diagonal().cwiseSqrt();
  EXPECT_GT(sd.minCoeff(), 0.005);
  EXPECT_LT(sd.maxCoeff(), 0.1) << sd.transpose();
}

// The thesis's test (2.2.3): the first 160 ms of observations -> the rest of the flight. We
// score the time the robot hits (0.55-0.65 s after the launch, past the bounce).
TEST_F(BallProMPForecasterTest, ConditioningOnTheFirstObservationsPredictsTheHittingRegion) {
  auto rng = makeRng(7, {2});
  const int n_obs = 29;  // 0 .. 160 ms
  double err_prior = 0.0, err_post = 0.0;
  int inside = 0, count = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const TestFlight f = simulateFlight(rng, 0.01);
    const std::vector<BallObservation> obs = f.observed.observations(n_obs);
    const ForecastGrid grid{f.observed.time(99), kDt, 18};  // 0.55 .. 0.65 s
    const BallForecast fc = model_->forecast(obs, grid, 0, rng);
    std::vector<BallObservation> first3;
    for (const BallObservation& o : obs) {
      if (o.valid() && first3.size() < 3) first3.push_back(o);
    }
    const BallForecast prior = model_->forecast(first3, grid, 0, rng);
    for (int k = 0; k < grid.num_steps; ++k) {
      const Eigen::Vector3d truth = f.truth.p_WBall_m[99 + k];
      const Eigen::Vector3d r = truth - fc.mean_WBall_m[k];
      err_post += r.norm();
      err_prior += (truth - prior.mean_WBall_m[k]).norm();
      inside += r.dot(fc.cov_WBall_m2[k].ldlt().solve(r)) < 11.34;  // 99% of chi2(3)
      ++count;
    }
  }
  err_post /= count;
  err_prior /= count;
  // Thesis: ~10 cm at 1.2 s on real data. Our flights have no spin and 1 cm noise, so the
  // conditioned model must do better than 5 cm where the robot hits, and clearly better than
  // the three-observation (almost prior) forecast.
  EXPECT_LT(err_post, 0.05);
  EXPECT_LT(err_post, 0.6 * err_prior) << "prior " << err_prior << " posterior " << err_post;
  // Calibration: a Gaussian model of a smooth misfit is not exact, so ask for 80% (not 99%)
  // of the truths inside the 99% ellipsoid.
  EXPECT_GT(static_cast<double>(inside) / count, 0.8) << inside << "/" << count;
}

// Section 2.2.3's size, K = 8: the thesis measured ~10 cm on real flights at 1.2 s; on our
// spin-free flights it must reach that where the robot hits (measured: ~7 cm).
TEST(BallProMPForecasterKTest, EightBasisFunctionsReachTheThesisAccuracy) {
  auto rng = makeRng(8, {1});
  std::vector<SampledTrajectory> train;
  for (int i = 0; i < 80; ++i) train.push_back(simulateFlight(rng, 0.01).observed);
  BallProMPConfig config;
  config.basis = {.num_rbf = 6, .rbf_width = 0.1, .poly_degree = 1};
  const BallProMPForecaster model = BallProMPForecaster::train(train, config);
  ASSERT_EQ(model.promp().basisSize(), 8);
  double err = 0.0;
  int count = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const TestFlight f = simulateFlight(rng, 0.01);
    const ForecastGrid grid{f.observed.time(99), kDt, 18};
    const BallForecast fc = model.forecast(f.observed.observations(29), grid, 0, rng);
    for (int k = 0; k < grid.num_steps; ++k, ++count) {
      err += (f.truth.p_WBall_m[99 + k] - fc.mean_WBall_m[k]).norm();
    }
  }
  EXPECT_LT(err / count, 0.10);
}

TEST_F(BallProMPForecasterTest, EstimatesAnUnknownLaunchTime) {
  auto rng = makeRng(7, {3});
  for (int trial = 0; trial < 10; ++trial) {
    const TestFlight f = simulateFlight(rng, 0.01);
    // The clock starts 3.7 s before the launch and the ball is first seen 40 ms after it.
    const double t_launch = 3.7;
    std::vector<BallObservation> obs;
    for (int k = 7; k < 30; ++k) obs.push_back({t_launch + f.observed.time(k), f.observed.p_WBall_m[k]});
    // Only identifiable up to the gun's spread: the muzzle's +-5 cm along y at ~6 m/s is
    // +-8 ms, its +-0.3 m/s of speed another ~2 ms at 40 ms; 20 ms bounds both.
    EXPECT_NEAR(model_->estimateLaunchTime(obs), t_launch, 0.02) << "trial " << trial;
  }
}

TEST_F(BallProMPForecasterTest, GatesAGrossOutlier) {
  auto rng = makeRng(7, {4});
  const TestFlight f = simulateFlight(rng, 0.01);
  std::vector<BallObservation> obs = f.observed.observations(30);
  const ForecastGrid grid{f.observed.time(100), kDt, 10};
  const BallForecast clean = model_->forecast(obs, grid, 0, rng);
  obs[20].p_WBall_m += Eigen::Vector3d(0.0, 0.0, 0.8);
  const BallForecast dirty = model_->forecast(obs, grid, 0, rng);
  for (int k = 0; k < grid.num_steps; ++k) {
    // The outlier is rejected and the launch time searched again without it, so the forecast
    // is the clean one (1 cm: far below the 80 cm the outlier would pull).
    EXPECT_LT((clean.mean_WBall_m[k] - dirty.mean_WBall_m[k]).norm(), 0.01) << k;
  }
}

TEST_F(BallProMPForecasterTest, SamplesMatchTheMarginals) {
  auto rng = makeRng(7, {5});
  const TestFlight f = simulateFlight(rng, 0.01);
  const ForecastGrid grid{f.observed.time(30), kDt, 60};
  const int n = 4000;
  const BallForecast fc = model_->forecast(f.observed.observations(30), grid, n, rng);
  ASSERT_EQ(fc.samples_WBall_m.size(), static_cast<std::size_t>(n));
  for (int k : {0, 30, 59}) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& s : fc.samples_WBall_m) mean += s[k];
    mean /= n;
    const Eigen::Vector3d sd = fc.cov_WBall_m2[k].diagonal().cwiseSqrt();
    // The sample mean is within 4 standard errors of the marginal mean (fails 1 in ~16000 per
    // axis by chance; the seed is fixed).
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(mean[d], fc.mean_WBall_m[k][d], 4.0 * sd[d] / std::sqrt(n)) << k << "," << d;
    }
  }
}

TEST_F(BallProMPForecasterTest, RejectsUnusableInput) {
  auto rng = makeRng(7, {6});
  const TestFlight f = simulateFlight(rng, 0.01);
  const std::vector<BallObservation> obs = f.observed.observations(20);
  EXPECT_THAT(
      [&] { model_->forecast(std::vector<BallObservation>(obs.begin(), obs.begin() + 2),
                             ForecastGrid{0.2, kDt, 5}, 0, rng); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("2 valid observations, expected >= 3")));
  // 1.2 s span: a grid that reaches 1.5 s after the launch is outside the model.
  EXPECT_THAT([&] { model_->forecast(obs, ForecastGrid{1.0, kDt, 90}, 0, rng); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("the model covers phases up to 1")));
  const ProMP two_dofs(BasisFunctions(), 2);
  EXPECT_THAT([&] { BallProMPForecaster(two_dofs, BallProMPConfig{}); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("the ProMP has 2 DoFs, expected 3 (ball positions)")));
}

}  // namespace
}  // namespace ttlab
