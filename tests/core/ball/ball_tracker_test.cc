// Tests for core/ball/ball_tracker.h.
#include "core/ball/ball_tracker.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/random.h"

namespace ttlab {
namespace {

BallState launch(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BallState s;
  s.p_W = {0.3 * u(rng), -1.6, 1.0 + 0.1 * u(rng)};
  s.v_W = {0.4 * u(rng), 4.5 + 0.7 * u(rng), 1.0 + 0.5 * u(rng)};
  return s;
}

std::shared_ptr<const BallForecaster> fastPhysics() {
  // Fits over 20 frames keep the per-frame cost small enough for a unit test.
  PhysicsForecasterConfig config;
  config.fit.fit_points = 20;
  return std::make_shared<PhysicsForecaster>(config);
}

// A consensus stream: per frame 1 cm noise, 10% missing, 10% gross outliers anywhere around the
// table, 5% "chance-consistent" outliers 10-25 cm from the ball (two wrong detections that agree,
// which consensus accepts). The tracker must let none of them through.
TEST(BallTrackerTest, RejectsChanceConsistentOutliers) {
  auto rng = makeRng(1, {});
  std::normal_distribution<double> noise(0.0, 0.01);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int frames = 0, gross_accepted = 0, gross_in_stream = 0, inliers = 0, inliers_accepted = 0;
  for (int flight = 0; flight < 20; ++flight) {
    FlightOptions o;
    o.duration_s = 0.9;
    o.stop_at_floor = false;
    const Flight f = simulateBallFlight(BallParams{}, TableGeometry{}, tableSurface(), launch(rng), o);
    BallTracker tracker(fastPhysics());
    for (const FlightSample& s : f.samples) {
      ++frames;
      const double r = unit(rng);
      BallObservation z{s.t_s, s.state.p_W + Eigen::Vector3d(noise(rng), noise(rng), noise(rng))};
      if (r < 0.1) {
        z.p_WBall_m.setConstant(std::numeric_limits<double>::quiet_NaN());
      } else if (r < 0.2) {
        z.p_WBall_m = {unit(rng) * 1.6 - 0.8, unit(rng) * 3.0 - 1.5, 0.76 + unit(rng)};
      } else if (r < 0.25) {
        const Eigen::Vector3d dir =
            Eigen::Vector3d(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5).normalized();
        z.p_WBall_m = s.state.p_W + (0.10 + 0.15 * unit(rng)) * dir;
      }
      const bool gross = z.valid() && (z.p_WBall_m - s.state.p_W).norm() > 0.10;
      gross_in_stream += gross;
      const BallTracker::Decision d = tracker.update(z, rng);
      if (d == BallTracker::Decision::kAccepted) gross_accepted += gross;
      if (z.valid() && !gross) {
        ++inliers;
        inliers_accepted += d == BallTracker::Decision::kAccepted;
      }
    }
    for (const BallObservation& a : tracker.trajectory()) {
      const int k = static_cast<int>(std::lround(a.t_s / o.sample_dt_s));
      EXPECT_LT((a.p_WBall_m - f.samples[k].state.p_W).norm(), 0.10) << "flight " << flight;
    }
  }
  ASSERT_GT(frames, 3000);
  EXPECT_GT(gross_in_stream, 0.12 * frames);  // the stream really is dirty
  EXPECT_EQ(gross_accepted, 0);
  // Dropped inliers: the bootstrap (>= 10 valid frames of ~160, longer when outliers fall into
  // its window) and the 0.1% of the gate; 15% bounds both (measured: ~12%).
  const double dropped_rate = 1.0 - double(inliers_accepted) / inliers;
  EXPECT_LT(dropped_rate, 0.15);
  RecordProperty("dropped_inlier_rate", std::to_string(dropped_rate));
}

TEST(BallTrackerTest, RestartsAfterLosingTheBall) {
  auto rng = makeRng(2, {});
  BallTrackerConfig config;
  config.lost_after = 5;
  BallTracker tracker(fastPhysics(), config);
  FlightOptions o;
  o.duration_s = 0.3;
  const Flight f = simulateBallFlight(BallParams{}, TableGeometry{}, tableSurface(), launch(rng), o);
  for (const auto& s : f.samples) tracker.update({s.t_s, s.state.p_W}, rng);
  ASSERT_TRUE(tracker.tracking());
  const double t_end = f.samples.back().t_s;
  for (int k = 1; k <= 6; ++k) tracker.update({t_end + k / 180.0, Eigen::Vector3d::Constant(NAN)}, rng);
  EXPECT_FALSE(tracker.tracking());
}

TEST(BallTrackerTest, GateIsTheForecastUpdateGatesWith) {
  // gate(t) is the forecaster's N(m, C) from the accepted trajectory plus noise_std_m^2 I, and
  // update() of a frame at t decides by it: a tracker asked for the gate first (as the rendered
  // observer does, to place its regions) makes exactly the decisions of one that is not, over a
  // stream with outliers, and its gate is recomputed once the trajectory grows. Exact equality:
  // both run the same forecast on the same data.
  auto rng = makeRng(3, {});
  std::normal_distribution<double> noise(0.0, 0.01);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  FlightOptions o;
  o.duration_s = 0.6;
  const Flight f = simulateBallFlight(BallParams{}, TableGeometry{}, tableSurface(), launch(rng), o);
  BallTracker asked(fastPhysics()), plain(fastPhysics());
  std::mt19937_64 rng_asked(5), rng_plain(5);
  int gated = 0, rejected = 0;
  for (const FlightSample& s : f.samples) {
    BallObservation z{s.t_s, s.state.p_W + Eigen::Vector3d(noise(rng), noise(rng), noise(rng))};
    if (unit(rng) < 0.15) z.p_WBall_m += Eigen::Vector3d(0.0, 0.0, 0.2);  // an outlier
    if (asked.tracking()) {
      const BallTracker::Gate& g = asked.gate(z.t_s);
      std::mt19937_64 unused(0);
      const BallForecast direct = fastPhysics()->forecast(asked.trajectory(),
                                                          ForecastGrid{z.t_s, 1.0, 1}, 0, unused);
      EXPECT_EQ(g.mean_W, direct.mean_WBall_m[0]);
      const double sd = BallTrackerConfig{}.noise_std_m;
      EXPECT_EQ(g.cov_W, direct.cov_WBall_m2[0] + sd * sd * Eigen::Matrix3d::Identity());
      ++gated;
    }
    const BallTracker::Decision a = asked.update(z, rng_asked);
    const BallTracker::Decision b = plain.update(z, rng_plain);
    ASSERT_EQ(a, b) << "t = " << z.t_s;
    rejected += a == BallTracker::Decision::kRejected;
    if (a == BallTracker::Decision::kAccepted || a == BallTracker::Decision::kRejected) {
      EXPECT_EQ(asked.lastMahalanobis2(), plain.lastMahalanobis2());
    }
  }
  EXPECT_GT(gated, 60);
  EXPECT_GT(rejected, 5);  // the outliers reached the gate
  EXPECT_EQ(asked.trajectory().size(), plain.trajectory().size());
}

TEST(BallTrackerTest, GateNeedsATrajectory) {
  BallTracker tracker(fastPhysics());
  EXPECT_THROW(tracker.gate(0.1), std::invalid_argument);
}

TEST(BallTrackerTest, RejectsANullForecaster) {
  try {
    BallTracker tracker(nullptr);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "BallTracker: no forecaster");
  }
}

}  // namespace
}  // namespace ttlab
