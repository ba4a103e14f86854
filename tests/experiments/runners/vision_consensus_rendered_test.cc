// Tests for experiments/runners/vision_consensus_rendered.cc: a CI-sized
// run of configs/table_3_1_rendered.yaml (rendered images, a detector trained on rendered frames,
// Algorithm 6, injected outliers, both consensus methods) end to end, and its strict params.
#include <cmath>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "experiments/harness/config_tree.h"
#include "experiments/harness/harness.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

const std::string kConfig = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/table_3_1_rendered.yaml";

constexpr int kTrials = 40;

TEST(VisionTable31RenderedTest, RunsEndToEndThroughRenderedImages) {
  testing::TempDir dir;
  RunOptions options;
  options.config_path = kConfig;
  options.out_dir = dir.str();
  // 4 cameras, 40 frames (160 rendered images) and a detector trained on 6 rendered frames:
  // a few seconds, and enough for the coarse checks below.
  options.overrides = {"trials=" + std::to_string(kTrials), "sweep.cameras=[4]",
                       "params.train_frames=6"};
  options.jobs = 2;
  options.progress = false;
  const RunSummary s = runExperimentConfig(options);
  ASSERT_EQ(s.rows.size(), 10u);  // 2 methods x 5 outlier probabilities

  // The geometric mode's results.csv columns, all present.
  std::set<std::string> names;
  for (const auto& [k, v] : s.rows[0].columns) names.insert(k);
  for (const char* c : {"consensus", "cameras", "detection_outlier_prob", "trials", "error_cm", "error_std_cm",
                        "error_median_cm", "gross_error_rate", "failure_rate",
                        "fewer_than_two_inliers_rate", "visible_cameras"}) {
    EXPECT_TRUE(names.count(c)) << c;
  }

  std::map<std::string, std::map<int, const ResultRow*>> rows;  // method -> p_o in % -> row
  for (const ResultRow& row : s.rows) {
    EXPECT_EQ(testing::columnNumber(row, "cameras"), 4.0);
    rows[testing::columnText(row, "consensus")][static_cast<int>(std::lround(100 * testing::columnNumber(row, "detection_outlier_prob")))] =
        &row;
  }
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& [method, by_p] : rows) {
    ASSERT_EQ(by_p.size(), 5u) << method;
    const ResultRow& clean = *by_p.at(1);
    // Every camera of the generated rig sees the whole workspace; the detector finds the ball in
    // most of them (the resting arm hides it from some). A unit trained on only 6 frames is
    // weaker than the config's (40 frames: no false detection in 40 frames of 4 cameras) and
    // measured 0.3 false reports per frame here; allow up to 1 camera in 8 (0.5 per frame),
    // which consensus must then reject.
    EXPECT_EQ(testing::columnNumber(clean, "visible_cameras"), 4.0) << method;
    EXPECT_GT(testing::columnNumber(clean, "ball_detections"), 3.0) << method;
    EXPECT_LT(testing::columnNumber(clean, "false_detections"), 0.5) << method;
    EXPECT_LE(testing::columnNumber(clean, "hidden_cameras"), 4.0 - testing::columnNumber(clean, "ball_detections") + 0.25)
        << method << ": a camera with a blocked view rarely finds the ball";
    // At 1% outliers nearly every frame has >= 2 true detections: the mean error is that of
    // triangulating detector centroids (sub-pixel; measured 0.3 cm, mostly a bias common to all
    // views). 2 cm (half a ball diameter) is ~6x that; it fails if a frame or two are tens of
    // centimetres off (e.g. one accepted outlier 70 cm off in 40 frames).
    EXPECT_LT(testing::columnNumber(clean, "error_cm"), 2.0) << method;
    EXPECT_LT(testing::columnNumber(clean, "error_median_cm"), 1.0) << method;
    EXPECT_LT(testing::columnNumber(clean, "failure_rate"), 0.1) << method;
    // Outliers are common random numbers across p_o (a superset at each higher p_o), so failure
    // can only fall with p_o by chance pairs of outliers; allow one trial of that.
    int previous = 1;
    for (int p : {5, 10, 25, 50}) {
      EXPECT_GE(testing::columnNumber(*by_p.at(p), "failure_rate"),
                testing::columnNumber(*by_p.at(previous), "failure_rate") - 1.0 / kTrials)
          << method << " p_o " << p << "%";
      previous = p;
    }
    // Binomial: P(fewer than 2 of 4 are the ball) = 5/16 at 50%, more with detector misses; the
    // margin 0.1 is ~1.4 standard errors of a rate near 0.31 over 40 trials below the expected
    // rise (~0.3), and the run is seeded.
    EXPECT_GT(testing::columnNumber(*by_p.at(50), "failure_rate"), testing::columnNumber(clean, "failure_rate") + 0.1) << method;
    EXPECT_GT(testing::columnNumber(*by_p.at(50), "fewer_than_two_inliers_rate"), 0.15) << method;
  }
}

TEST(VisionTable31RenderedTest, RejectsParamsOfTheOtherMode) {
  // Strict params: a key this runner does not read is an error, and vice versa.
  for (const std::string& bad :
       {std::string("params.pixel_noise_px=1.3"), std::string("params.consensus=alg7"),
        std::string("params.detection_outlier_prob=0.1"), std::string("params.rig={source: world}")}) {
    RunOptions options;
    options.config_path = kConfig;
    options.overrides = {bad};
    EXPECT_THROW(resolveConfig(options), ConfigError) << bad;
  }
  RunOptions geometric;
  geometric.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/table_3_1.yaml";
  geometric.overrides = {"params.train_frames=6"};
  EXPECT_THROW(resolveConfig(geometric), ConfigError);
  RunOptions with_mode;  // the runner has no modes: `mode` is an unknown key
  with_mode.config_path = kConfig;
  with_mode.overrides = {"params.mode=rendered"};
  EXPECT_THROW(resolveConfig(with_mode), ConfigError);
}

}  // namespace
}  // namespace ttlab::experiments
