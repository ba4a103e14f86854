// Tests for experiments/runners/vision_consensus_support.cc: configs/table_3_2.yaml's supporters at
// a reduced size, and the refused timing runner and its key.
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

// Table 3.2's frames at 10% outliers: an outlier joins the supporters only if its random pixel
// falls within epsilon (4 px) of the reprojection, about pi 4^2 / (640 x 480) = 1.6e-4 per outlier,
// and a true report leaves them only beyond 3 sigma of the 1.3 px noise, so both means stay far
// below 0.05 per frame (one in 20 frames) unless the consensus mixes them up.
TEST(VisionConsensusSupportTest, SupportersAreTheTrueReports) {
  testing::TempDir dir;
  RunOptions options;
  options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/table_3_2.yaml";
  options.out_dir = dir.str();
  options.overrides = {"trials=400", "sweep.cameras=[8, 30]"};
  options.jobs = 2;
  options.progress = false;
  const RunSummary s = runExperimentConfig(options);
  ASSERT_EQ(s.rows.size(), 4u);
  for (const ResultRow& row : s.rows) {
    const std::string cell = testing::columnText(row, "consensus") + "/" +
                             testing::columnText(row, "cameras");
    // 10% of 8 or 30 reports are outliers: the frames do contain some, so the checks can fail.
    EXPECT_GT(testing::columnNumber(row, "outliers"), 0.3) << cell;
    EXPECT_LT(testing::columnNumber(row, "outliers_kept"), 0.05) << cell;
    EXPECT_LT(testing::columnNumber(row, "inliers_dropped"), 0.05 * testing::columnNumber(row, "support")) << cell;
    EXPECT_GT(testing::columnNumber(row, "found"), 0.95) << cell;
  }
}

TEST(VisionConsensusSupportTest, TheTimingRunnerAndItsRepeatsAreRefusedNamingTheReplacement) {
  RunOptions options;
  options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/table_3_2.yaml";
  options.overrides = {"experiment=vision_consensus_timing"};
  EXPECT_THAT([&] { resolveConfig(options); },
              ::testing::ThrowsMessage<ConfigError>(::testing::HasSubstr(
                  "experiment \"vision_consensus_timing\" was replaced: its times are "
                  "build/bin/vision_bench (BM_Consensus, BM_ConsensusRobust); use experiment: "
                  "vision_consensus_support")));
  options.overrides = {"params.repeats=200"};
  EXPECT_THAT([&] { resolveConfig(options); },
              ::testing::ThrowsMessage<ConfigError>(::testing::HasSubstr(
                  "params.repeats: timing repeats are build/bin/vision_bench's (BM_Consensus)")));
}

}  // namespace
}  // namespace ttlab::experiments
