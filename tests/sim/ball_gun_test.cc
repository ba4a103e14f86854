// Tests for sim/ball_gun.h.
#include "sim/ball_gun.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/random.h"

namespace ttlab::sim {
namespace {

using Eigen::Vector3d;

TEST(BallGun, SameSeedSameLaunchAndDrawsStayInTheirRanges) {
  const BallGunConfig config;
  std::mt19937_64 a = makeRng(5, {0}), b = makeRng(5, {0}), c = makeRng(6, {0});
  const GunLaunch la = sampleLaunch(config, 0, a), lb = sampleLaunch(config, 0, b);
  const GunLaunch lc = sampleLaunch(config, 0, c);
  EXPECT_EQ(la.ball.v_W, lb.ball.v_W);
  EXPECT_EQ(la.ball.w_W, lb.ball.w_W);
  EXPECT_NE(la.ball.v_W, lc.ball.v_W);
  std::mt19937_64 rng = makeRng(9, {1});
  double speed_sum = 0.0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const GunLaunch l = sampleLaunch(config, 0, rng);
    const double speed = l.ball.v_W.norm();
    speed_sum += speed;
    EXPECT_GE(speed, 5.7 - 1e-12);
    EXPECT_LE(speed, 6.3 + 1e-12);
    EXPECT_LE(std::abs(l.ball.p_W.x()), 0.05 + 1e-12);
    EXPECT_NEAR(l.ball.p_W.y(), 1.6, 0.05 + 1e-12);
    EXPECT_LT(l.ball.v_W.y(), 0.0);  // towards robot a
    const double elevation = std::asin(l.ball.v_W.z() / speed);
    EXPECT_NEAR(elevation, 0.35, 0.05 + 1e-9);
    // The gun's x axis is the launch direction.
    EXPECT_LT((l.q_WGun * Vector3d::UnitX() - l.ball.v_W / speed).norm(), 1e-9);
  }
  // Uniform on [5.7, 6.3]: sd 0.173, the mean of 2000 has sd 0.0039; 0.02 is 5 sd.
  EXPECT_NEAR(speed_sum / n, 6.0, 0.02);
}

TEST(BallGun, ServingRobotBMirrorsThroughTheNetPlane) {
  const BallGunConfig config;
  std::mt19937_64 a = makeRng(3, {0}), b = makeRng(3, {0});
  const GunLaunch la = sampleLaunch(config, 0, a), lb = sampleLaunch(config, 1, b);
  EXPECT_DOUBLE_EQ(lb.ball.p_W.y(), -la.ball.p_W.y());
  EXPECT_DOUBLE_EQ(lb.ball.v_W.y(), -la.ball.v_W.y());
  EXPECT_DOUBLE_EQ(lb.ball.v_W.x(), la.ball.v_W.x());
  EXPECT_DOUBLE_EQ(lb.ball.v_W.z(), la.ball.v_W.z());
}

TEST(BallGun, TopspinDipsTheBall) {
  BallGunConfig config;
  config.topspin_radps = Distribution::fixed(50.0);
  config.sidespin_radps = Distribution::fixed(0.0);
  for (int target : {0, 1}) {
    std::mt19937_64 rng = makeRng(1, {2});
    const GunLaunch l = sampleLaunch(config, target, rng);
    EXPECT_NEAR(l.ball.w_W.norm(), 50.0, 1e-9);
    EXPECT_LT(liftAcceleration(BallParams{}, l.ball.v_W, l.ball.w_W).z(), 0.0);
  }
}

TEST(BallGun, LaunchesLandOnTheServedHalf) {
  // Every default launch first bounces on robot a's half of the table (core's flight model).
  const BallGunConfig config;
  const TableGeometry table;
  std::mt19937_64 rng = makeRng(11, {0});
  for (int i = 0; i < 200; ++i) {
    const GunLaunch l = sampleLaunch(config, 0, rng);
    const Flight flight = simulateBallFlight(BallParams{}, table, tableSurface(), l.ball);
    ASSERT_FALSE(flight.table_bounce_points_W.empty()) << i;
    EXPECT_LT(flight.table_bounce_points_W[0].y(), -0.2) << i;
    EXPECT_FALSE(flight.hit_net) << i;
  }
}

TEST(BallGun, BadDistributionsAreNamed) {
  BallGunConfig config;
  config.speed_mps = Distribution::uniform(6.0, -1.0);
  EXPECT_THAT([&] { config.validate(); }, testing::ThrowsMessage<std::invalid_argument>(
                                              "BallGunConfig: speed_mps spread is -1, expected >= 0"));
  std::mt19937_64 rng = makeRng(1, {0});
  EXPECT_THAT([&] { sampleLaunch(BallGunConfig{}, 2, rng); },
              testing::ThrowsMessage<std::invalid_argument>("sampleLaunch: target is 2, expected 0 or 1"));
}

}  // namespace
}  // namespace ttlab::sim
