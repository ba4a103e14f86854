// Tests for experiments/lab/policy_forecasters.h (LatticeForecaster and the recorded flights; the
// factory runs in table_tennis_ball_models_test.cc).
#include "experiments/lab/policy_forecasters.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "sim/episode.h"

namespace ttlab::experiments {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// A model whose forecast is linear in time: mean (t, 2t, 3t), covariance (1 + t) I, every sample
// the mean. It checks that it is asked only for lattice times from the first observation.
class LinearModel final : public BallForecaster {
 public:
  std::string name() const override { return "linear"; }
  BallForecast forecast(std::span<const BallObservation> observations, const ForecastGrid& grid,
                        int num_samples, std::mt19937_64&) const override {
    const double origin = observations.front().t_s;
    const double k0 = (grid.t0_s - origin) / kDt;
    EXPECT_NEAR(k0, std::round(k0), 1e-9) << "grid not on the lattice";
    EXPECT_NEAR(grid.dt_s, kDt, 1e-15);
    last_samples = num_samples;
    BallForecast f;
    for (int k = 0; k < grid.num_steps; ++k) {
      const double t = grid.time(k);
      f.t_s.push_back(t);
      f.mean_WBall_m.push_back(Eigen::Vector3d(t, 2 * t, 3 * t));
      f.cov_WBall_m2.push_back((1 + t) * Eigen::Matrix3d::Identity());
    }
    f.samples_WBall_m.assign(num_samples, f.mean_WBall_m);
    return f;
  }
  static constexpr double kDt = 0.01;
  mutable int last_samples = 0;
};

TEST(LatticeForecasterTest, InterpolatesTheModelsLatticeToAnyGridInsideItsHorizon) {
  auto model = std::make_shared<LinearModel>();
  const LatticeForecaster lattice(model, LinearModel::kDt, 100, 30);
  const std::vector<BallObservation> obs = {{0.5, Eigen::Vector3d::Zero()}};
  std::mt19937_64 rng(1);
  const ForecastGrid grid{0.5137, 0.003, 20};
  const BallForecast f = lattice.forecast(obs, grid, 2, rng);
  EXPECT_EQ(model->last_samples, 30);  // moments from model_samples, whatever is asked
  ASSERT_EQ(f.numSteps(), 20);
  ASSERT_EQ(f.samples_WBall_m.size(), 2u);
  for (int k = 0; k < 20; ++k) {
    const double t = grid.time(k);
    // Linear interpolation of a linear function is exact up to round-off.
    EXPECT_NEAR(f.t_s[k], t, 1e-12);
    EXPECT_LT((f.mean_WBall_m[k] - Eigen::Vector3d(t, 2 * t, 3 * t)).norm(), 1e-12) << k;
    EXPECT_NEAR(f.cov_WBall_m2[k](1, 1), 1 + t, 1e-12) << k;
    EXPECT_LT((f.samples_WBall_m[1][k] - f.mean_WBall_m[k]).norm(), 1e-12) << k;
  }
}

TEST(LatticeForecasterTest, RejectsAGridBeyondTheHorizon) {
  auto model = std::make_shared<LinearModel>();
  const LatticeForecaster lattice(model, LinearModel::kDt, 100, 30);
  const std::vector<BallObservation> obs = {{0.5, Eigen::Vector3d::Zero()}};
  std::mt19937_64 rng(1);
  // Step 99 (1.49 s) is the last the model covers; 1.495 s needs step 100.
  EXPECT_NO_THROW(lattice.forecast(obs, ForecastGrid{1.4, 0.01, 10}, 0, rng));
  EXPECT_THAT([&] { lattice.forecast(obs, ForecastGrid{1.4, 0.005, 20}, 0, rng); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("the linear covers steps [0, 100)")));
  EXPECT_THAT([&] { lattice.forecast(obs, ForecastGrid{0.4, 0.01, 5}, 0, rng); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("from the first observation at 0.5 s")));
}

// Valid entries of recorded flights and the highest entry's z (the ball is cut below min_z_m).
std::pair<int, double> validEntries(const std::vector<SampledTrajectory>& flights) {
  int valid = 0;
  double min_z = 1e9;
  for (const SampledTrajectory& f : flights) {
    for (const Eigen::Vector3d& p : f.p_WBall_m) {
      if (!std::isfinite(p.x())) continue;
      ++valid;
      min_z = std::min(min_z, p.z());
    }
  }
  return {valid, min_z};
}

TEST(RecordGunFlightsTest, FlightsAreSeenThroughTheCellsVision) {
  const sim::EpisodeConfig episode;
  PolicyVisionConfig geometric;
  geometric.mode = VisionMode::kGeometric;
  geometric.detection_miss_prob = 0.05;
  geometric.detection_outlier_prob = 0.05;
  const PolicyVision seen(geometric);
  const auto flights = recordGunFlights(episode, seen, 2, 1.0, 0.6, 5);
  ASSERT_EQ(flights.size(), 2u);
  ASSERT_EQ(flights[0].size(), 181);  // 1 s at 180 Hz from the launch, both ends
  const auto [valid, min_z] = validEntries(flights);
  // The cameras see the ball over most of its flight above the table (consensus and tracker drop
  // some frames: at least half of the 2 x 181 entries; measured 320).
  EXPECT_GT(valid, 181);
  // Entries only while the true ball is above 0.6 m, up to the vision's error (1.3 px ~ 1 cm).
  EXPECT_GT(min_z, 0.55);
  // Every detection dropped: the cameras report nothing, so nothing is recorded. The truth + noise
  // stand-in the flights came from before ignores the cameras and would record positions here.
  geometric.detection_miss_prob = 1.0;
  const PolicyVision blind(geometric);
  EXPECT_EQ(validEntries(recordGunFlights(episode, blind, 2, 1.0, 0.6, 5)).first, 0);
  PolicyVisionConfig truth;
  truth.detection_miss_prob = 1.0;  // a geometric key: ignored in truth_noise mode
  const PolicyVision stand_in(truth);
  EXPECT_GT(validEntries(recordGunFlights(episode, stand_in, 2, 1.0, 0.6, 5)).first, 181);
}

}  // namespace
}  // namespace ttlab::experiments
