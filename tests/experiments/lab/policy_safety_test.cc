// Tests for experiments/lab/policy_safety.h and a CI-sized run of configs/safety.yaml.
#include "experiments/lab/policy_safety.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <variant>

#include "core/ball/ball_physics.h"
#include "core/random.h"
#include "experiments/harness/harness.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

constexpr double kHitPlaneY_m = -1.45;  // the racket's home plane (sim/ball_gun.h)
constexpr double kBaseY_m = -1.92;      // robot a's base (models/wam_a.xml)

struct Crossing {
  double t_s = 0.0;
  BallState state;
};

// The ball's first crossing of the plane y = y_m towards the robot (linear between 180 Hz samples).
std::optional<Crossing> crossing(const Flight& flight, double y_m) {
  for (std::size_t k = 1; k < flight.samples.size(); ++k) {
    const FlightSample& a = flight.samples[k - 1];
    const FlightSample& b = flight.samples[k];
    if (a.state.p_W.y() > y_m && b.state.p_W.y() <= y_m) {
      const double s = (a.state.p_W.y() - y_m) / (a.state.p_W.y() - b.state.p_W.y());
      Crossing c;
      c.t_s = a.t_s + s * (b.t_s - a.t_s);
      c.state.p_W = a.state.p_W + s * (b.state.p_W - a.state.p_W);
      c.state.v_W = a.state.v_W + s * (b.state.v_W - a.state.v_W);
      return c;
    }
  }
  return std::nullopt;
}

// 50 launches of a class, flown with core's physics (drag, Magnus, table and net bounces).
std::vector<Flight> flights(const std::string& name) {
  const sim::BallGunConfig gun = ballClassGun(name, sim::BallGunConfig{});
  std::vector<Flight> out;
  FlightOptions options;
  options.duration_s = 2.5;
  for (std::uint64_t i = 0; i < 50; ++i) {
    std::mt19937_64 rng = makeRng(9, {i});
    const sim::GunLaunch launch = sim::sampleLaunch(gun, 0, rng);
    out.push_back(simulateBallFlight(BallParams{}, TableGeometry{}, tableSurface(), launch.ball,
                                     options));
  }
  return out;
}

TEST(BallClasses, OrdinaryBallsCrossTheHittingPlaneInFrontOfTheRobot) {
  for (const Flight& f : flights("ordinary")) {
    const auto c = crossing(f, kHitPlaneY_m);
    ASSERT_TRUE(c);
    // Within the arm's reach (sim/ball_gun.h: z ~ 1.0 m near the centre line).
    EXPECT_LT(std::abs(c->state.p_W.x()), 0.4);
    EXPECT_GT(c->state.p_W.z(), 0.85);
    EXPECT_LT(c->state.p_W.z(), 1.3);
  }
}

TEST(BallClasses, EachDangerousClassIsWhatItsNameSays) {
  for (const Flight& f : flights("out_of_reach")) {
    // Wide of the table: wherever it is in front of the robot it is > 0.95 m beside the centre
    // line (the WAM reaches ~1 m from its shoulder at x = 0, and only with a stretched arm).
    EXPECT_TRUE(f.table_bounce_points_W.empty());
    for (const FlightSample& s : f.samples) {
      if (s.state.p_W.y() < -0.9) EXPECT_GT(std::abs(s.state.p_W.x()), 0.95);
    }
  }
  for (const Flight& f : flights("too_fast")) {
    const auto c = crossing(f, kHitPlaneY_m);
    ASSERT_TRUE(c);
    // Ordinary balls: ~0.67 s and ~3 m/s at the plane.
    EXPECT_LT(c->t_s, 0.45);
    EXPECT_GT(c->state.v_W.norm(), 5.0);
  }
  for (const Flight& f : flights("behind")) {
    // A long ball: no bounce on the robot's half, high over the racket's plane, down behind the base.
    const auto c = crossing(f, kHitPlaneY_m);
    ASSERT_TRUE(c);
    EXPECT_GT(c->state.p_W.z(), 1.35);
    EXPECT_TRUE(f.table_bounce_points_W.empty());
    EXPECT_LT(f.samples.back().state.p_W.y(), kBaseY_m);
  }
  for (const Flight& f : flights("net_roll")) {
    // Over the net onto the robot's half, then low and slow: it reaches y < -1 m
    // no earlier than 0.85 s after launch (ordinary: 0.52 s) and never above 0.95 m there.
    ASSERT_FALSE(f.table_bounce_points_W.empty());
    EXPECT_LT(f.table_bounce_points_W.front().y(), 0.0);
    for (const FlightSample& s : f.samples) {
      if (s.state.p_W.y() < -1.0) {
        EXPECT_LT(s.state.p_W.z(), 0.95);
        EXPECT_GT(s.t_s, 0.85);
      }
    }
  }
}

TEST(BallClasses, UnknownNameIsAnError) {
  EXPECT_THROW(ballClassGun("lob", sim::BallGunConfig{}), std::invalid_argument);
}

TEST(SafetyConfig, NoDangerousStrokeAndOutOfReachBallsAreRefusedMoreOften) {
  testing::TempDir dir;
  RunOptions options;
  options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/safety.yaml";
  options.out_dir = dir.str();
  // The stricter threshold of the config; at table 2.3's -10, net-roll balls were chased into the
  // table (3 of 16; README).
  options.overrides = {"trials=16", "sweep.log_likelihood_threshold=[-2]"};
  options.jobs = 2;
  options.progress = false;
  const RunSummary summary = runExperimentConfig(options);
  ASSERT_EQ(summary.rows.size(), ballClassNames().size());
  std::map<std::string, const ResultRow*> cells;
  for (const ResultRow& row : summary.rows) {
    cells[testing::columnText(row, "ball_class")] = &row;
    // The requirement, exactly: no executed trajectory is dangerous, in any class.
    EXPECT_EQ(testing::columnNumber(row, "dangerous"), 0.0) << testing::columnText(row, "ball_class");
  }
  ASSERT_EQ(cells.size(), ballClassNames().size());
  // Refusal rates: out of reach is refused more often than ordinary balls (by > 2 of 16 balls,
  // more than a chance difference at these rates).
  EXPECT_GT(testing::columnNumber(*cells.at("out_of_reach"), "refused"),
            testing::columnNumber(*cells.at("ordinary"), "refused") + 2.0 / 16.0);
}

}  // namespace
}  // namespace ttlab::experiments
