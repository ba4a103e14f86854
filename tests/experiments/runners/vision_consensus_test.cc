// Tests for experiments/runners/vision_experiments.cc: a CI-sized run of configs/table_3_1.yaml checked
// against the trends of thesis table 3.1, and configs/table_3_2.yaml's supporters.
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "experiments/harness/harness.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

struct Cell {
  double error_cm, error_median_cm, gross, failure, fewer_than_two;
};

class Table31Test : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    testing::TempDir dir;
    RunOptions options;
    options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/table_3_1.yaml";
    options.out_dir = dir.str();
    // 2000 trials: a rate near 0.31 has a standard error of 0.010.
    options.overrides = {"trials=2000"};
    options.jobs = 2;
    options.progress = false;
    summary_ = new RunSummary(runExperimentConfig(options));
    for (const ResultRow& row : summary_->rows) {
      const std::string key = testing::columnText(row, "consensus") + "/" + std::to_string(static_cast<int>(testing::columnNumber(row, "cameras"))) + "/" + std::to_string(static_cast<int>(std::lround(100 * testing::columnNumber(row, "detection_outlier_prob"))));
      cells_[key] = {testing::columnNumber(row, "error_cm"), testing::columnNumber(row, "error_median_cm"),
                     testing::columnNumber(row, "gross_error_rate"), testing::columnNumber(row, "failure_rate"),
                     testing::columnNumber(row, "fewer_than_two_inliers_rate")};
    }
  }
  static void TearDownTestSuite() { delete summary_; }
  static const Cell& cell(const std::string& method, int cameras, int outlier_percent) {
    return cells_.at(method + "/" + std::to_string(cameras) + "/" + std::to_string(outlier_percent));
  }
  static RunSummary* summary_;
  static std::map<std::string, Cell> cells_;
};
RunSummary* Table31Test::summary_ = nullptr;
std::map<std::string, Cell> Table31Test::cells_;

TEST_F(Table31Test, HasEveryCellAndTheThesisColumns) {
  ASSERT_EQ(summary_->rows.size(), 40u);
  std::vector<std::string> names;
  for (const auto& [k, v] : summary_->rows[0].columns) names.push_back(k);
  const std::vector<std::string> expected = {"consensus", "cameras", "detection_outlier_prob", "trials",
                                             "error_cm", "error_std_cm", "error_median_cm",
                                             "gross_error_rate", "failure_rate"};
  ASSERT_GE(names.size(), expected.size());
  EXPECT_EQ(std::vector<std::string>(names.begin(), names.begin() + expected.size()), expected);
}

TEST_F(Table31Test, ErrorAndFailureFallAsCamerasRise) {
  for (const std::string method : {"alg7", "robust"}) {
    for (int p : {1, 5, 10, 25, 50}) {
      const int cams[] = {4, 8, 15, 30};
      for (int k = 0; k + 1 < 4; ++k) {
        const Cell& a = cell(method, cams[k], p);
        const Cell& b = cell(method, cams[k + 1], p);
        // Medians of 2000 errors have ~3% relative noise; more cameras must beat that margin.
        EXPECT_LT(b.error_median_cm, a.error_median_cm * 0.97) << method << " p_o " << p << "% " << cams[k + 1] << " cameras";
        // Failure rates that are both ~0 may tie; allow 2 trials (0.001) of noise.
        EXPECT_LE(b.failure, a.failure + 0.001) << method << " p_o " << p << "% " << cams[k + 1] << " cameras";
      }
      // Means are dominated by rare gross errors (the thesis's own 4 -> 8 cameras at 50% rises),
      // so compare the ends only.
      EXPECT_LT(cell(method, 30, p).error_cm, cell(method, 4, p).error_cm) << method << " " << p;
    }
  }
}

TEST_F(Table31Test, FourCamerasAtHalfOutliersMatchTheThesis) {
  for (const std::string method : {"alg7", "robust"}) {
    const Cell& c = cell(method, 4, 50);
    // Binomial: P(fewer than 2 of 4 are the ball) = 5/16 = 0.3125; 4 standard errors.
    EXPECT_NEAR(c.fewer_than_two, 0.3125, 0.04) << method;
    // Thesis 37.7%. Ours sits lower (about 0.27-0.30): consensus accepts some pairs of outliers
    // that agree by chance, which the thesis's rate (above its own 31% bound) does not show.
    EXPECT_NEAR(c.failure, 0.377, 0.13) << method;
    EXPECT_LT(c.failure, c.fewer_than_two + 0.03) << method;
  }
}

TEST_F(Table31Test, RobustHasFewerGrossErrorsThanAlgorithm7) {
  double alg7 = 0.0, robust = 0.0;
  for (int cameras : {4, 8, 15, 30}) {
    for (int p : {1, 5, 10, 25, 50}) {
      alg7 += cell("alg7", cameras, p).gross;
      robust += cell("robust", cameras, p).gross;
      // Per cell, allow 3 trials (0.0015) of noise.
      EXPECT_LE(cell("robust", cameras, p).gross, cell("alg7", cameras, p).gross + 0.0015) << cameras << " " << p;
    }
  }
  EXPECT_LT(robust, 0.7 * alg7);
}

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

TEST(VisionConsensusTest, RenamedKeysAreRefusedWithTheirNewNames) {
  for (const auto& [old_key, new_key] :
       std::vector<std::pair<std::string, std::string>>{{"noise_px", "pixel_noise_px"},
                                                        {"outlier_prob", "detection_outlier_prob"},
                                                        {"method", "consensus"}}) {
    RunOptions options;
    options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/table_3_2.yaml";
    options.overrides = {"params." + old_key + "=1"};
    EXPECT_THAT([&] { resolveConfig(options); },
                ::testing::ThrowsMessage<ConfigError>(::testing::HasSubstr(
                    "params." + old_key + ": " + old_key + " was renamed: use " + new_key)));
  }
}

}  // namespace
}  // namespace ttlab::experiments
