// Tests for experiments/lab/policy_vision.h.
#include "experiments/lab/policy_vision.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/random.h"
#include "sim/episode.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

struct Flight {
  std::vector<BallObservation> released;  // in release order
  std::vector<double> poll_times_s;       // when each became available to poll()
  int frames = 0;
  int positions = 0;
  int gross = 0;
  double mean_error_m = 0.0;
};

// One ordinary gun ball with the robot parked, observed through `config`; polled every step.
Flight observeOneBall(const PolicyVisionConfig& config, std::uint64_t seed,
                      const std::string& video = "") {
  sim::EpisodeConfig episode_config;
  episode_config.park_robot = true;
  episode_config.max_duration_s = 1.2;
  episode_config.run_full_duration = true;
  sim::Episode episode(episode_config);
  std::mt19937_64 rng = makeRng(seed, {});
  episode.reset(rng);
  PolicyVision vision(config);
  vision.prepare(rng);
  VisionObserver observer(vision, rng(), video);
  episode.setFrameCallback([&](const sim::CameraFrame& f, const sim::World& w) { observer.onFrame(f, w); });
  Flight flight;
  while (episode.step()) {
    observer.setNow(episode.world().time());
    const std::size_t before = flight.released.size();
    observer.poll(&flight.released);
    for (std::size_t i = before; i < flight.released.size(); ++i) {
      flight.poll_times_s.push_back(episode.world().time());
    }
  }
  // The episode's last step shows a frame too; collect it.
  observer.setNow(episode.world().time() + 1.0);
  observer.poll(&flight.released);
  while (flight.poll_times_s.size() < flight.released.size()) {
    flight.poll_times_s.push_back(episode.world().time() + 1.0);
  }
  flight.frames = observer.frames();
  flight.positions = observer.positions();
  flight.gross = observer.grossErrors();
  flight.mean_error_m = observer.meanErrorM();
  return flight;
}

PolicyVisionConfig geometric(double miss, double outliers) {
  PolicyVisionConfig c;
  c.mode = VisionMode::kGeometric;
  c.detection_miss_prob = miss;
  c.detection_outlier_prob = outliers;
  return c;
}

TEST(PolicyVision, GeometricCleanDetectionsGiveCentimetrePositionsInTimeOrder) {
  const Flight f = observeOneBall(geometric(0.0, 0.0), 3);
  // 1.2 s at 180 Hz = 216 frames (+-1 for where the clock's first frame falls).
  EXPECT_NEAR(f.frames, 216, 1);
  // Every frame is released exactly once, in time order (the track holds to the end).
  ASSERT_EQ(static_cast<int>(f.released.size()), f.frames);
  for (std::size_t i = 1; i < f.released.size(); ++i) {
    EXPECT_GT(f.released[i].t_s, f.released[i - 1].t_s);
  }
  // All but the tracker's 10-frame bootstrap (and a bounce it may briefly reject) carry a
  // position: the ball is in all 4 cameras for the whole flight.
  EXPECT_GE(f.positions, f.frames - 30);
  // 1.3 px at ~490 px focal length and 3-5 m depth: ~1 cm per camera, less after 4-view
  // triangulation (README table 3.1: 0.9 cm median at 4 cameras); 2 cm bounds the mean.
  EXPECT_LT(f.mean_error_m, 0.02);
  EXPECT_EQ(f.gross, 0);
}

TEST(PolicyVision, OutliersAndMissedDetectionsDoNotReachThePolicy) {
  // 20% missed and 20% random-pixel detections per camera: consensus fails or is fooled in some
  // frames; the tracker's gate must keep every > 10 cm error out (thesis 3.3.1's rates go to 50%).
  int frames = 0, positions = 0, gross = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Flight f = observeOneBall(geometric(0.2, 0.2), seed);
    frames += f.frames;
    positions += f.positions;
    gross += f.gross;
  }
  EXPECT_EQ(gross, 0);
  // Most frames still give a position (P(>= 2 of 4 good) = 0.87 at 0.64 per camera).
  EXPECT_GT(positions, frames / 2);
}

TEST(PolicyVision, LatencyDelaysEveryObservation) {
  PolicyVisionConfig c = geometric(0.0, 0.0);
  c.latency_s = 0.05;
  const Flight f = observeOneBall(c, 4);
  ASSERT_FALSE(f.released.empty());
  for (std::size_t i = 0; i < f.released.size(); ++i) {
    // Available no earlier than frame time + latency (1 ms physics step of slack below).
    EXPECT_GE(f.poll_times_s[i], f.released[i].t_s + 0.05 - 1e-9) << i;
  }
}

TEST(PolicyVision, TruthNoiseIsTheCentrePlusNoise) {
  PolicyVisionConfig c;
  c.noise_m = 0.005;
  c.miss_prob = 0.0;
  const Flight f = observeOneBall(c, 5);
  EXPECT_EQ(f.positions, f.frames);
  // E|n| for isotropic 3D noise of 5 mm is 8.0 mm; 216 samples: +-1 mm.
  EXPECT_NEAR(f.mean_error_m, 0.008, 0.001);
}

TEST(PolicyVision, RenderedFramesWithTheTrainedDetectorTrackTheBall) {
  PolicyVisionConfig c;
  c.mode = VisionMode::kRendered;
  c.train_frames = 20;
  testing::TempDir dir;
  const std::string video = dir / "episode.mp4";
  const Flight f = observeOneBall(c, 6, video);
  // The detector finds the ball in most frames (fig 3.4: 91% of errors below 1 cm); the rendered
  // state is up to one 1 ms step after the frame time (~6 mm at 6 m/s), so the bound is 3 cm.
  EXPECT_GT(f.positions, f.frames / 2);
  EXPECT_LT(f.mean_error_m, 0.03);
  EXPECT_EQ(f.gross, 0);
  // The video exists and is not empty.
  EXPECT_GT(testing::slurp(video).size(), 10000u);
}

}  // namespace
}  // namespace ttlab::experiments
