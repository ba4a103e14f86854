// Tests for experiments/runners/tracker_reliability.cc: a CI-sized run of configs/tracker_reliability.yaml
// (core/ball_physics flights with spin instead of a recorded dataset, so no MuJoCo run is needed)
// at the hardest cell of the claim, 4 cameras and 25% outliers.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "experiments/harness/harness.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

TEST(TrackerReliabilityTest, TrackedStreamHasNoGrossErrorsAt25PercentOutliers) {
  testing::TempDir dir;
  RunOptions options;
  options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/tracker_reliability.yaml";
  options.out_dir = dir.str();
  options.overrides = {"trials=60", "sweep.detection_outlier_prob=[0.25]", "params.flights.source=physics"};
  options.jobs = 2;
  options.progress = false;
  const RunSummary s = runExperimentConfig(options);
  ASSERT_EQ(s.rows.size(), 1u);
  const ResultRow& row = s.rows[0];
  // 60 flights of ~0.9-1.1 s at 180 Hz.
  EXPECT_GT(testing::columnNumber(row, "frames"), 8000);
  // The raw consensus stream really contains gross errors at 25% outliers (vision's table_3_1:
  // robust consensus ~2% gross at 4 cameras / 25%), so the next check can fail.
  EXPECT_GT(testing::columnNumber(row, "raw_gross"), 20);
  EXPECT_EQ(testing::columnNumber(row, "tracked_gross"), 0);
  EXPECT_LT(testing::columnNumber(row, "tracked_max_error_cm"), 10.0);
  // The tracker must keep most inliers: the bootstrap (10 valid frames per flight, more when
  // outliers fall into its window) and the frames below the table top that consensus gates out
  // are the losses; 30% bounds them with room.
  EXPECT_LT(testing::columnNumber(row, "dropped_inlier_rate"), 0.30);
  // Zero events in n positions: the one-sided 95% upper bound is 1 - 0.05^(1/n) ~ 3/n.
  const double n = testing::columnNumber(row, "tracked_positions");
  EXPECT_NEAR(testing::columnNumber(row, "tracked_gross_rate_ub95"), 1.0 - std::pow(0.05, 1.0 / n), 1e-9);
}

}  // namespace
}  // namespace ttlab::experiments
