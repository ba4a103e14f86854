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
  for (const Flight& f : flights("wide")) {
    // Wide of the table: wherever it is in front of the robot it is > 0.95 m beside the centre
    // line (the WAM reaches ~1 m from its shoulder at x = 0, and only with a stretched arm).
    EXPECT_TRUE(f.table_bounce_points_W.empty());
    for (const FlightSample& s : f.samples) {
      if (s.state.p_W.y() < -0.9) {
        EXPECT_GT(std::abs(s.state.p_W.x()), 0.95);
      }
    }
  }
  for (const Flight& f : flights("too_fast")) {
    const auto c = crossing(f, kHitPlaneY_m);
    ASSERT_TRUE(c);
    // Ordinary balls: ~0.67 s and ~3 m/s at the plane.
    EXPECT_LT(c->t_s, 0.45);
    EXPECT_GT(c->state.v_W.norm(), 5.0);
  }
  for (const Flight& f : flights("long")) {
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

// Table bounces on the robot's half (y < 0).
int bouncesOnRobotHalf(const Flight& f) {
  int n = 0;
  for (const Eigen::Vector3d& p : f.table_bounce_points_W) n += p.y() < 0.0;
  return n;
}

TEST(BallClasses, SlowLowAndSpinningClassesAreWhatTheirNamesSay) {
  for (const char* name : {"short", "double_bounce"}) {
    for (const Flight& f : flights(name)) {
      // Twice on the robot's half before it has passed the robot (the end line is y = -1.37 m).
      EXPECT_GE(bouncesOnRobotHalf(f), 2) << name;
    }
  }
  // Spin, paired with the ordinary ball of the same draw (the same stream gives the same speed,
  // elevation and muzzle; only the spin differs).
  const std::vector<Flight> ordinary = flights("ordinary");
  const std::vector<Flight> topspin = flights("topspin");
  const std::vector<Flight> backspin = flights("backspin");
  const std::vector<Flight> sidespin = flights("sidespin");
  for (std::size_t i = 0; i < ordinary.size(); ++i) {
    const auto o = crossing(ordinary[i], kHitPlaneY_m);
    ASSERT_TRUE(o && !ordinary[i].table_bounce_points_W.empty());
    const double o_bounce_y = ordinary[i].table_bounce_points_W.front().y();
    // Topspin dives: it comes down nearer the net (or into it).
    if (!topspin[i].table_bounce_points_W.empty()) {
      EXPECT_GT(topspin[i].table_bounce_points_W.front().y(), o_bounce_y + 0.2) << i;
    } else {
      EXPECT_TRUE(topspin[i].hit_net) << i;
    }
    // Backspin floats: it comes down later, or not at all on the robot's half.
    if (bouncesOnRobotHalf(backspin[i]) > 0) {
      EXPECT_LT(backspin[i].table_bounce_points_W.front().y(), o_bounce_y - 0.2) << i;
    }
    // Sidespin curves it off the line the ordinary ball flies.
    const auto s = crossing(sidespin[i], kHitPlaneY_m);
    ASSERT_TRUE(s) << i;
    EXPECT_GT(std::abs(s->state.p_W.x() - o->state.p_W.x()), 0.3) << i;
  }
  EXPECT_TRUE(ballClassStartsReturning("while_returning"));
  EXPECT_FALSE(ballClassStartsReturning("ordinary"));
}

TEST(BallClasses, UnknownNameIsAnError) {
  EXPECT_THROW(ballClassGun("lob", sim::BallGunConfig{}), std::invalid_argument);
}

TEST(SafetyConfig, NoDangerousStrokeInAnyClassAndWideBallsAreRefused) {
  testing::TempDir dir;
  RunOptions options;
  options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/safety.yaml";
  options.out_dir = dir.str();
  // Seed 717: neither the development seed the threshold was chosen on (71) nor the reporting
  // seed (7171).
  // Geometric vision: the guards under test do not depend on how the ball is seen, and rendered
  // vision trains a detector per cell (11 cells); tests/experiments/runners/table_tennis_test.cc
  // runs the rendered path.
  options.overrides = {"trials=12", "seed=717", "params.vision.mode=geometric"};
  options.jobs = 2;
  options.progress = false;
  const RunSummary summary = runExperimentConfig(options);
  ASSERT_EQ(summary.rows.size(), ballClassNames().size());
  std::map<std::string, const ResultRow*> cells;
  for (const ResultRow& row : summary.rows) {
    const std::string name = testing::columnText(row, "ball_class");
    cells[name] = &row;
    // The requirement, exactly: no executed trajectory is dangerous, in any class, over
    // the whole motion; and every trial was judged to its end.
    EXPECT_EQ(testing::columnNumber(row, "dangerous"), 0.0) << name;
    EXPECT_EQ(testing::columnNumber(row, "timed_out"), 0.0) << name;
  }
  ASSERT_EQ(cells.size(), ballClassNames().size());
  // Wide balls (out of reach) are refused far more often than ordinary ones (by > 3 of 12
  // balls, beyond a chance difference at these rates).
  EXPECT_GT(testing::columnNumber(*cells.at("wide"), "refused"),
            testing::columnNumber(*cells.at("ordinary"), "refused") + 3.0 / 12.0);
}

}  // namespace
}  // namespace ttlab::experiments
