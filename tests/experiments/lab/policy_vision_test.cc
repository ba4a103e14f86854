// Tests for experiments/lab/policy_vision.h.
#include "experiments/lab/policy_vision.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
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
  int region_frames = 0;
  int full_frames = 0;
  double rendered_pixels = 0.0;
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
  flight.region_frames = observer.regionFrames();
  flight.full_frames = observer.fullFrames();
  flight.rendered_pixels = observer.renderedPixels();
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

TEST(PolicyVision, GateRegionHoldsTheProjectedGateEllipsoid) {
  // A ceiling camera 3 m above the point, a correlated 3D covariance: every point on the gate
  // ellipsoid's surface must project inside the region shrunk by the ball's image radius and the
  // margin. Tolerance 0.5 px: the region comes from the projection linearised at the mean, and the
  // ellipsoid (+-12 cm at 3 m) bends the projection by well under that.
  const vision::Camera camera(
      "c", vision::Intrinsics::fromFovy(0.8, 640, 480),
      vision::lookAt(Eigen::Vector3d(1.0, -2.0, 4.0), Eigen::Vector3d(0.0, 0.0, 1.0)));
  const Eigen::Vector3d mean_W(0.2, -0.3, 1.2);
  Eigen::Matrix3d cov_W;
  cov_W << 4e-4, 1e-4, 0.0, 1e-4, 2e-4, -5e-5, 0.0, -5e-5, 9e-4;
  const double chi2 = 16.27, radius_m = 0.02, margin_px = 3.0;
  const sim::PixelRect r = gateRegion(camera, mean_W, cov_W, chi2, radius_m, margin_px, 4);
  ASSERT_FALSE(r.empty());
  const double radius_px = camera.intrinsics().fy_px * radius_m / camera.depth(mean_W);
  const Eigen::Matrix3d L = cov_W.llt().matrixL();
  double max_u = -1e9, min_u = 1e9, max_v = -1e9, min_v = 1e9;
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j <= 20; ++j) {
      const double theta = M_PI * j / 20.0, phi = 2.0 * M_PI * i / 40.0;
      const Eigen::Vector3d unit(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                 std::cos(theta));
      const Eigen::Vector2d uv = *camera.project(mean_W + std::sqrt(chi2) * (L * unit));
      max_u = std::max(max_u, uv.x());
      min_u = std::min(min_u, uv.x());
      max_v = std::max(max_v, uv.y());
      min_v = std::min(min_v, uv.y());
    }
  }
  const double inner = radius_px + margin_px;
  EXPECT_GE(min_u - inner, r.left_px - 0.5);
  EXPECT_LE(max_u + inner, r.left_px + r.width_px - 1 + 0.5);
  EXPECT_GE(min_v - inner, r.top_px - 0.5);
  EXPECT_LE(max_v + inner, r.top_px + r.height_px - 1 + 0.5);
  // And it is the box of that ellipsoid, not the whole image: within 2 px (rounding to whole
  // pixels plus the linearisation) on each side.
  EXPECT_LE(min_u - inner, r.left_px + 2.0);
  EXPECT_GE(max_v + inner, r.top_px + r.height_px - 1 - 2.0);
  // A mean behind the camera gives no region; min_px bounds the size from below.
  EXPECT_TRUE(gateRegion(camera, Eigen::Vector3d(2.0, -4.0, 7.0), cov_W, chi2, radius_m, 0.0, 4).empty());
  const sim::PixelRect small =
      gateRegion(camera, mean_W, Eigen::Matrix3d::Zero(), chi2, 0.0, 0.0, 30);
  EXPECT_GE(small.width_px, 30);
  EXPECT_GE(small.height_px, 30);
}

TEST(PolicyVision, TrackedRegionsSeeWhatFullFramesSee) {
  // The same flight and seed through full frames and through tracked regions: the regions must
  // render far fewer pixels and still give the same positions. Tolerances: the region path may
  // miss at most 2 of the full path's positions (a false detection elsewhere in a full image can
  // win the arg-max over a weak ball; inside a region it cannot), positions present in both agree
  // within 1 mm (the same detector on the same pixels; an edge pixel flip moves a ~5 px blob's
  // centroid by < 0.2 px, ~1 mm at 3 m).
  PolicyVisionConfig full;
  full.mode = VisionMode::kRendered;
  full.train_frames = 20;
  full.regions = false;
  PolicyVisionConfig regions = full;
  regions.regions = true;
  const Flight a = observeOneBall(full, 6);
  const Flight b = observeOneBall(regions, 6);
  EXPECT_EQ(a.region_frames, 0);
  EXPECT_GT(b.region_frames, b.frames / 2);
  EXPECT_EQ(b.region_frames + b.full_frames, b.frames);
  EXPECT_LT(b.rendered_pixels, 0.5 * a.rendered_pixels);
  EXPECT_GE(b.positions, a.positions - 2);
  EXPECT_EQ(b.gross, 0);
  ASSERT_EQ(a.released.size(), b.released.size());
  double max_difference_m = 0.0;
  for (std::size_t i = 0; i < a.released.size(); ++i) {
    EXPECT_EQ(a.released[i].t_s, b.released[i].t_s);
    if (a.released[i].valid() && b.released[i].valid()) {
      max_difference_m = std::max(max_difference_m,
                                  (a.released[i].p_WBall_m - b.released[i].p_WBall_m).norm());
    }
  }
  EXPECT_LT(max_difference_m, 0.001);
  RecordProperty("region_vs_full_max_position_difference_m", std::to_string(max_difference_m));
  std::printf("regions: %d region frames of %d, pixels %.3g vs %.3g, positions %d vs %d, max diff %.2e m\n",
              b.region_frames, b.frames, b.rendered_pixels, a.rendered_pixels, b.positions,
              a.positions, max_difference_m);
}

}  // namespace
}  // namespace ttlab::experiments
