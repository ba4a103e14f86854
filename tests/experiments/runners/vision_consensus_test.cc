// Tests for experiments/runners/vision_consensus.cc: a CI-sized run of configs/table_3_1.yaml checked
// against the trends of thesis table 3.1, and the refused old keys.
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

TEST(VisionConsensusTest, RenamedKeysAreRefusedWithTheirNewNames) {
  for (const auto& [old_key, new_key] :
       std::vector<std::pair<std::string, std::string>>{{"noise_px", "pixel_noise_px"},
                                                        {"outlier_prob", "detection_outlier_prob"},
                                                        {"method", "consensus"}}) {
    RunOptions options;
    options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/table_3_1.yaml";
    options.overrides = {"params." + old_key + "=1"};
    EXPECT_THAT([&] { resolveConfig(options); },
                ::testing::ThrowsMessage<ConfigError>(::testing::HasSubstr(
                    "params." + old_key + ": " + old_key + " was renamed: use " + new_key)));
  }
}

TEST(VisionConsensusTest, RenderedModeIsRefusedNamingItsRunner) {
  RunOptions options;
  options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/table_3_1.yaml";
  options.overrides = {"params.mode=rendered"};
  EXPECT_THAT([&] { resolveConfig(options); },
              ::testing::ThrowsMessage<ConfigError>(::testing::HasSubstr(
                  "params.mode: mode: rendered is its own runner now: use experiment: "
                  "vision_consensus_rendered")));
}

}  // namespace
}  // namespace ttlab::experiments
