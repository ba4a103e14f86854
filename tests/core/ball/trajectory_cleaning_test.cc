// Tests for core/ball/trajectory_cleaning.h.
#include "core/ball/trajectory_cleaning.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/ball/ball_physics.h"
#include "core/random.h"

namespace ttlab {
namespace {

using ::testing::HasSubstr;

// 20 gun launches with a table bounce, 200 frames at 180 Hz seen as vision reports them: 1 cm
// noise, 5% missing, 5% gross outliers anywhere around the table, and from frame 170 on (the
// ball gone from view) nothing but an outlier in 10% of the frames.
struct Stream {
  std::vector<SampledTrajectory> seen, truth;
  std::vector<std::vector<char>> outlier;  // [flight][frame]
};

Stream makeStream() {
  auto rng = makeRng(5, {});
  std::uniform_real_distribution<double> u(-1.0, 1.0), unit(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.01);
  Stream s;
  for (int i = 0; i < 20; ++i) {
    BallState b;
    b.p_W = {0.3 * u(rng), 1.6, 1.0 + 0.05 * u(rng)};
    b.v_W = {0.3 * u(rng), -5.6 + 0.3 * u(rng), 2.0 + 0.3 * u(rng)};
    FlightOptions o;
    o.duration_s = 199 / 180.0;
    o.stop_at_floor = false;
    const Flight f = simulateBallFlight(BallParams{}, TableGeometry{}, tableSurface(), b, o);
    SampledTrajectory seen, truth;
    std::vector<char> bad;
    for (std::size_t k = 0; k < f.samples.size(); ++k) {
      const Eigen::Vector3d p = f.samples[k].state.p_W;
      truth.p_WBall_m.push_back(p);
      const double r = unit(rng);
      const bool gone = k >= 170;
      Eigen::Vector3d q = p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      bool is_outlier = false;
      if ((gone && r < 0.1) || (!gone && r < 0.05)) {
        q = Eigen::Vector3d(u(rng), 1.4 * u(rng), 1.0 + 0.5 * u(rng));
        is_outlier = (q - p).norm() > 0.1;
      } else if (gone || r < 0.10) {
        q.setConstant(std::numeric_limits<double>::quiet_NaN());
      }
      seen.p_WBall_m.push_back(q);
      bad.push_back(is_outlier);
    }
    s.seen.push_back(seen);
    s.truth.push_back(truth);
    s.outlier.push_back(bad);
  }
  return s;
}

TEST(TrajectoryCleaningTest, DropsGrossOutliersAndUnconfirmedReportsKeepsTheFlight) {
  const Stream s = makeStream();
  int outliers = 0, outliers_kept = 0, inliers = 0, inliers_dropped = 0, dropped_total = 0;
  for (std::size_t i = 0; i < s.seen.size(); ++i) {
    int dropped = 0;
    const SampledTrajectory clean = withoutOutliers(s.seen[i], {}, &dropped);
    ASSERT_EQ(clean.size(), s.seen[i].size());
    dropped_total += dropped;
    for (int k = 0; k < clean.size(); ++k) {
      if (!s.seen[i].p_WBall_m[k].allFinite()) {
        EXPECT_FALSE(clean.p_WBall_m[k].allFinite());  // nothing is invented
        continue;
      }
      if (s.outlier[i][k]) {
        ++outliers;
        outliers_kept += clean.p_WBall_m[k].allFinite();
      } else if ((s.seen[i].p_WBall_m[k] - s.truth[i].p_WBall_m[k]).norm() < 0.05) {
        ++inliers;
        inliers_dropped += !clean.p_WBall_m[k].allFinite();
        if (clean.p_WBall_m[k].allFinite()) {
          EXPECT_EQ(clean.p_WBall_m[k], s.seen[i].p_WBall_m[k]);  // kept as reported
        }
      }
    }
  }
  // Every outlier more than 10 cm off goes, the isolated ones after frame 170 included (they have
  // no neighbours to confirm them).
  EXPECT_GT(outliers, 200);
  EXPECT_EQ(outliers_kept, 0);
  // Inliers stay, across the bounces and at the flights' ends too: 2 of 3028 went (measured),
  // 0.5% may (an inlier is unconfirmed where gaps and outliers leave fewer than 6 neighbours
  // within 8 frames, or its noise is extreme).
  EXPECT_GT(inliers, 2500);
  EXPECT_LT(inliers_dropped, 0.005 * inliers) << inliers_dropped << " of " << inliers;
  EXPECT_GE(dropped_total, outliers);
}

TEST(TrajectoryCleaningTest, RejectsOptionsOutsideTheirRanges) {
  SampledTrajectory t;
  t.p_WBall_m.assign(10, Eigen::Vector3d::Zero());
  TrajectoryCleaningOptions o;
  o.min_neighbours = 2;
  try {
    withoutOutliers(t, o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("min_neighbours = 2, expected in [3, 16]"));
  }
  o = {};
  o.max_residual_m = 0.0;
  EXPECT_THROW(withoutOutliers(t, o), std::invalid_argument);
}

}  // namespace
}  // namespace ttlab
