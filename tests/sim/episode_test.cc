// Tests for sim/episode.h.
#include "sim/episode.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/random.h"
#include "tests/sim/mujoco_fixture.h"

namespace ttlab::sim {
namespace {

class EpisodeTest : public MujocoTest {};

TEST_F(EpisodeTest, GunLaunchesLandOnTheRobotsHalf) {
  EpisodeConfig config;
  Episode episode(config);
  for (int trial = 0; trial < 10; ++trial) {
    std::mt19937_64 rng = makeRng(21, {static_cast<std::uint64_t>(trial)});
    episode.reset(rng);
    bool landed = false;
    while (!landed && episode.step()) {
      for (const ContactEvent& e : episode.world().stepEvents()) {
        if (e.surface == Surface::kTable) {
          landed = true;
          EXPECT_LT(e.p_WBall.y(), 0.0) << trial;
          EXPECT_LE(std::abs(e.p_WBall.x()), 0.7625) << trial;
          EXPECT_GT(e.approach_speed_mps, 1.0) << trial;
        }
        EXPECT_NE(e.surface, Surface::kNet) << trial;
      }
    }
    EXPECT_TRUE(landed) << trial;
  }
  EXPECT_EQ(episode.world().warningCount(), 0);
}

TEST_F(EpisodeTest, SameSeedSameEpisode) {
  EpisodeConfig config;
  Episode a(config), b(config);
  auto run = [](Episode& e, std::uint64_t seed) {
    std::mt19937_64 rng = makeRng(seed, {0});
    e.reset(rng);
    std::vector<double> trace;
    while (e.step()) {
      const BallState s = e.world().ball();
      trace.insert(trace.end(), {s.p_W.x(), s.p_W.y(), s.p_W.z(), e.world().armQ(0)[1]});
    }
    return std::make_pair(trace, e.judge().outcome());
  };
  const auto [ta, oa] = run(a, 4);
  const auto [tb, ob] = run(b, 4);
  // Bitwise: MuJoCo and the impulse model are deterministic.
  EXPECT_EQ(ta, tb);
  EXPECT_EQ(oa.hit, ob.hit);
  EXPECT_EQ(oa.racket_hits, ob.racket_hits);
  const auto [tc, oc] = run(a, 5);
  EXPECT_NE(ta, tc);
  // Re-running the same instance after another episode gives the first result again.
  const auto [td, od] = run(a, 4);
  EXPECT_EQ(ta, td);
}

TEST_F(EpisodeTest, NoDoubleHitsOverManyGunBalls) {
  // The robot holds its home posture; about half the gun's balls hit its racket. Every hit must
  // be a single racket contact.
  EpisodeConfig config;
  config.world.timestep_s = 0.002;
  Episode episode(config);
  int hits = 0;
  for (int trial = 0; trial < 30; ++trial) {
    std::mt19937_64 rng = makeRng(8, {static_cast<std::uint64_t>(trial)});
    episode.reset(rng);
    const EpisodeOutcome& o = episode.run();
    EXPECT_LE(o.racket_hits, 1) << trial;
    hits += o.hit ? 1 : 0;
    EXPECT_FALSE(o.dangerous()) << trial;
  }
  EXPECT_GE(hits, 5);
}

// A minimum-jerk move from `from` to `to` over [t_start, t_start + T].
DesiredJoints minimumJerk(const ArmVector& from, const ArmVector& to, double t_start, double T,
                          double t) {
  const double s = std::clamp((t - t_start) / T, 0.0, 1.0);
  const ArmVector d = to - from;
  DesiredJoints out;
  out.q_rad = from + s * s * s * (10.0 - 15.0 * s + 6.0 * s * s) * d;
  out.qd_radps = 30.0 * s * s * (1.0 - s) * (1.0 - s) / T * d;
  out.qdd_radps2 = 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / (T * T) * d;
  return out;
}

TEST_F(EpisodeTest, RacketDrivenIntoTheTableAfterACleanReturnIsDangerous) {
  // The thesis's example of a dangerous movement, after the ball's outcome is decided: the racket
  // returns a ball cleanly over the net, and once the ball has landed on the opponent's half the
  // arm folds forward until the racket hits the table. Judging only up to the ball's outcome would
  // call this stroke safe.
  EpisodeConfig config;
  config.max_duration_s = 4.0;
  Episode episode(config);
  std::mt19937_64 rng = makeRng(1, {0});
  episode.reset(rng);
  World& w = episode.world();
  ArmVector q_hit = w.homeQ(0);
  q_hit[5] = -0.6;  // face normal (0, 0.70, 0.71): returns the ball at 45 degrees (judge_test.cc)
  w.setArmState(0, q_hit, ArmVector::Zero());
  w.forward();
  const Eigen::Isometry3d X_WR = w.racketPose(0);
  Eigen::Vector3d n = X_WR.linear().col(2);
  if (n.y() < 0.0) n = -n;
  BallState ball;
  ball.v_W = -5.0 * n;
  ball.p_W = X_WR.translation() + 0.3 * n;
  w.setBall(ball);
  w.forward();
  ArmVector q_table = q_hit;
  q_table[1] = 1.6;  // the shoulder folded forward: the racket rests on the table (judge_test.cc)
  const double t_swing_s = 1.3, swing_s = 0.6;
  episode.setRobotDesired(
      [&](double t) { return minimumJerk(q_hit, q_table, t_swing_s, swing_s, t); },
      [&] { return t_swing_s + swing_s; });
  episode.run();
  const EpisodeOutcome& o = episode.judge().outcome();
  EXPECT_TRUE(o.hit);
  EXPECT_EQ(o.racket_hits, 1);
  EXPECT_TRUE(o.success);
  // The outcome was decided before the swing began, and the fault came after it.
  EXPECT_LT(o.decided_time_s, t_swing_s);
  EXPECT_TRUE(o.dangerous());
  EXPECT_GT(o.table_contact_steps, 0);
  EXPECT_GT(o.first_fault_s, t_swing_s);
  // Judged until the commanded motion ended and the arm rested on the table.
  EXPECT_FALSE(episode.end().timed_out);
  EXPECT_DOUBLE_EQ(episode.end().stroke_end_s, t_swing_s + swing_s);
  EXPECT_GE(episode.end().judged_until_s, t_swing_s + swing_s + config.settle.hold_s - 1e-9);
  EXPECT_LT(episode.end().judged_until_s, config.max_duration_s);
}

TEST_F(EpisodeTest, EndsOnlyOnceTheBallIsDecidedAndTheArmHasSettled) {
  // A command that outlives the ball: a slow move away from home and back, the ball gone long
  // before it ends. The episode ends hold_s after the arm came to rest, not at the ball's outcome.
  EpisodeConfig config;
  Episode episode(config);
  std::mt19937_64 rng = makeRng(3, {0});
  episode.reset(rng);
  const ArmVector home = episode.world().homeQ(0);
  ArmVector away = home;
  away[0] += 0.3;
  episode.setRobotDesired(
      [&](double t) {
        return t < 1.0 ? minimumJerk(home, away, 0.0, 1.0, t) : minimumJerk(away, home, 1.0, 1.0, t);
      },
      [] { return 2.0; });
  episode.run();
  const EpisodeOutcome& o = episode.judge().outcome();
  EXPECT_FALSE(o.dangerous());
  EXPECT_LT(o.decided_time_s, 2.0);
  EXPECT_FALSE(episode.end().timed_out);
  // Settled within 0.2 s of the command's end (a slow move ends well inside the settle speed).
  EXPECT_GE(episode.end().judged_until_s, 2.0 + config.settle.hold_s - 1e-9);
  EXPECT_LT(episode.end().judged_until_s, 2.0 + config.settle.hold_s + 0.2);
}

TEST_F(EpisodeTest, ACommandStillRunningAtTheMaximumDurationIsATimeout) {
  EpisodeConfig config;
  config.max_duration_s = 1.5;
  Episode episode(config);
  std::mt19937_64 rng = makeRng(3, {0});
  episode.reset(rng);
  const ArmVector home = episode.world().homeQ(0);
  ArmVector away = home;
  away[0] += 0.3;
  episode.setRobotDesired([&](double t) { return minimumJerk(home, away, 0.0, 3.0, t); },
                          [] { return 3.0; });
  episode.run();
  EXPECT_TRUE(episode.end().timed_out);
  EXPECT_NEAR(episode.end().judged_until_s, 1.5, 1e-9);
  EXPECT_DOUBLE_EQ(episode.end().stroke_end_s, 3.0);
}

TEST_F(EpisodeTest, ADesiredTrajectoryNeedsItsEnd) {
  Episode episode(EpisodeConfig{});
  EXPECT_THROW(episode.setRobotDesired([](double) { return DesiredJoints{}; }, nullptr),
               std::invalid_argument);
}

TEST_F(EpisodeTest, CameraFramesAreTimestampedAndCarryExactGroundTruth) {
  EpisodeConfig config;
  config.cameras.latency_s = 0.01;
  Episode episode(config);
  std::vector<CameraFrame> frames;
  std::vector<BallState> truth;
  episode.setFrameCallback([&](const CameraFrame& f, const World& w) {
    frames.push_back(f);
    truth.push_back(w.ballAt(f.t_s));
  });
  std::mt19937_64 rng = makeRng(2, {0});
  const GunLaunch launch = episode.reset(rng);
  for (int i = 0; i < 150; ++i) episode.step();  // 0.15 s of free flight before any bounce
  ASSERT_GE(frames.size(), 27u);
  // Free flight is smooth: the interpolated frame states match core's RK4 flight from the launch
  // to within the Euler step's discretisation (1/2 g t dt ~ 1 mm at 0.15 s).
  const BallParams ball;
  for (size_t k = 0; k < frames.size(); ++k) {
    EXPECT_NEAR(frames[k].t_s, k / 180.0, 1e-12);
    EXPECT_NEAR(frames[k].available_s, frames[k].t_s + 0.01, 1e-12);
    BallState s = launch.ball;
    const int n = 100;
    for (int i = 0; i < n && frames[k].t_s > 0; ++i) s = flightStepRk4(ball, s, frames[k].t_s / n);
    EXPECT_LT((truth[k].p_W - s.p_W).norm(), 1.5e-3) << k;
    EXPECT_LT((truth[k].v_W - s.v_W).norm(), 1e-2) << k;
  }
}

}  // namespace
}  // namespace ttlab::sim
