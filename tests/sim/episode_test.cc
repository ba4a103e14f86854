// Tests for sim/episode.h.
#include "sim/episode.h"

#include <gtest/gtest.h>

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
