// Tests for experiments/runners/vision_racket_tracking.cc: configs/fig_3_4.yaml at CI size.
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "experiments/harness/harness.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

// configs/fig_3_4.yaml at CI size: rendered frames, a classifier trained on 6 rendered frames.
TEST(VisionRacketTrackingTest, TracksTheBallOnTheRacketThroughRenderedImages) {
  testing::TempDir dir;
  RunOptions options;
  options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/fig_3_4.yaml";
  options.out_dir = dir.str();
  options.overrides = {"trials=6", "params.train_frames=6"};
  options.jobs = 1;
  options.progress = false;
  const RunSummary s = runExperimentConfig(options);
  std::map<std::string, double> total_fraction;
  int summaries = 0;
  for (const ResultRow& row : s.rows) {
    const std::string method = testing::columnText(row, "method");
    if (std::isnan(testing::columnNumber(row, "bin_lo_cm"))) {
      ++summaries;
      if (method != "rtblob") {
        // Ours on clean rendered frames: every frame found, each within a ball diameter (4 cm).
        EXPECT_EQ(testing::columnNumber(row, "failure_rate"), 0.0) << method;
        EXPECT_LT(testing::columnNumber(row, "error_max_cm"), 4.0) << method;
      }
    } else {
      total_fraction[method] += testing::columnNumber(row, "fraction");
    }
  }
  EXPECT_EQ(summaries, 3);
  // Histogram fractions of reported positions sum to one (float rounding only).
  for (const auto& [method, f] : total_fraction) EXPECT_NEAR(f, 1.0, 1e-9) << method;
}

}  // namespace
}  // namespace ttlab::experiments
