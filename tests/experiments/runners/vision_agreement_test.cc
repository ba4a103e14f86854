// Tests for experiments/runners/vision_agreement.cc: a CI-sized run of
// configs/vision_agreement.yaml on two MuJoCo spin flights recorded here with `ttlab record`
// (configs/record_spin.yaml's gun), every third frame: the geometric row recovers the parameters
// it was simulated with, the rendered row shows the detector's measured behaviour, per-frame
// records do not depend on the thread count, and the params are strict.
#include <cmath>
#include <map>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "experiments/harness/csv.h"
#include "experiments/harness/harness.h"
#include "experiments/harness/params.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

const std::string kSource = TTLAB_TEST_SOURCE_DIR;
const std::string kConfig = kSource + "/configs/vision_agreement.yaml";

// Records `flights` launches of configs/record_spin.yaml into dir/ds.
std::string recordSpinFlights(const testing::TempDir& dir, int flights) {
  const std::string text = std::regex_replace(testing::slurp(kSource + "/configs/record_spin.yaml"),
                                              std::regex("trajectories: [0-9]+"),
                                              "trajectories: " + std::to_string(flights));
  testing::writeText(dir / "record.yaml", text);
  const testing::CommandResult r =
      testing::runTtlab("record " + (dir / "record.yaml") + " --out " + (dir / "ds"));
  EXPECT_EQ(r.code, 0) << r.output;
  return dir / "ds";
}

RunSummary run(const std::string& dataset, const std::string& classifier,
               const std::string& out_dir, int trials, const std::string& pipelines, int jobs) {
  RunOptions options;
  options.config_path = kConfig;
  options.out_dir = out_dir;
  options.overrides = {"trials=" + std::to_string(trials), "params.recorded=" + dataset,
                       "params.frame_stride=3", "params.classifier=" + classifier,
                       "sweep.pipeline=" + pipelines};
  options.jobs = jobs;
  options.progress = false;
  return runExperimentConfig(options);
}

// trials.csv rows of one pipeline by trial index.
std::map<std::string, std::vector<std::string>> trialRows(const std::string& out_dir,
                                                          const std::string& pipeline) {
  const CsvTable t = readCsvFile(out_dir + "/trials.csv");
  const int p = t.column("pipeline"), trial = t.column("trial");
  EXPECT_GE(p, 0);
  EXPECT_GE(trial, 0);
  std::map<std::string, std::vector<std::string>> rows;
  for (const auto& row : t.rows) {
    if (row[p] == pipeline) rows[row[trial]] = row;
  }
  return rows;
}

using testing::columnNumber;

void expectGeometricRecoversItsParameters(const ResultRow& geometric) {
  // The geometric row measures what it simulated (1.3 px, 5% outliers, 5% misses). ~520 in-view
  // camera-frames: the per-axis sigma is estimated to ~3% (1 sd), so 0.15 px is > 3 sd; the
  // outlier and miss estimates have sds of ~0.01 and ~0.016, so 0.04 and 0.06 are ~4 sd.
  EXPECT_NEAR(columnNumber(geometric, "fit_pixel_noise_px"), 1.3, 0.15);
  EXPECT_NEAR(columnNumber(geometric, "fit_detection_outlier_prob"), 0.05, 0.04);
  EXPECT_NEAR(columnNumber(geometric, "fit_detection_miss_prob"), 0.05, 0.06);
  // No bias was simulated: 0.15 px is > 5 sd of a mean of ~500 draws with sd 1.3 px.
  EXPECT_NEAR(columnNumber(geometric, "px_bias_u_px"), 0.0, 0.15);
  EXPECT_NEAR(columnNumber(geometric, "px_bias_v_px"), 0.0, 0.15);
  // Median of a 2D Gaussian's radius: 1.177 sigma = 1.53 px (same 10% tolerance as sigma).
  EXPECT_NEAR(columnNumber(geometric, "px_error_median"), 1.177 * 1.3, 0.15);
}

void expectRenderedShowsTheDetector(const ResultRow& rendered, const ResultRow& geometric) {
  // The rendered detector (full run: 0.26 px median error, 89% of the in-view views found): its
  // median pixel error is below the ball radius (~4 px) and below the geometric noise; it finds
  // the ball in most views. The bounds fail if the detector is untrained, mis-aligned with the
  // cameras, or firing on the scene while the ball is visible.
  EXPECT_LT(columnNumber(rendered, "px_error_median"), 1.0);
  EXPECT_LT(columnNumber(rendered, "px_sigma_axis"), columnNumber(geometric, "px_sigma_axis"));
  EXPECT_GT(columnNumber(rendered, "detection_rate"), 0.8);
  // Its outliers are the parked racket when the ball is hidden (README): far fewer than the
  // views, 0.25 bounds the full run's 0.072 with room for two flights.
  EXPECT_LT(columnNumber(rendered, "outlier_rate"), 0.25);
  EXPECT_TRUE(std::isnan(columnNumber(geometric, "hidden_rate")));
  EXPECT_GE(columnNumber(rendered, "hidden_rate"), 0.0);
  // 3D: most frames above the table give a position (the gate removes those below z = 0.76 m in
  // both pipelines), at the centimetre level.
  for (const ResultRow* row : {&rendered, &geometric}) {
    EXPECT_GT(columnNumber(*row, "position_rate"), 0.5);
    EXPECT_LT(columnNumber(*row, "error_median_cm"), 2.0);
    EXPECT_LE(columnNumber(*row, "position_rate_ci95_lo"), columnNumber(*row, "position_rate"));
    EXPECT_GE(columnNumber(*row, "position_rate_ci95_hi"), columnNumber(*row, "position_rate"));
  }
  EXPECT_LT(columnNumber(rendered, "error_median_cm"), columnNumber(geometric, "error_median_cm"));
}

void expectRegionsLoseNothing(const ResultRow& region, const ResultRow& rendered) {
  // Tracked regions lose nothing: the same frames, the ball inside the region in nearly every
  // in-view camera-frame, the detection rate inside the full path's 95% interval, no more
  // outliers (a region can only remove false detections elsewhere in the image) and the same
  // pixel and 3D errors within 0.1 px and 0.2 cm (identical detections give identical numbers;
  // these bounds leave room for a few frames where the full image's arg-max was elsewhere).
  // Regions render a small part of the pixels.
  EXPECT_EQ(columnNumber(region, "frames"), columnNumber(rendered, "frames"));
  EXPECT_LT(columnNumber(region, "region_miss_rate"), 0.02);
  EXPECT_TRUE(std::isnan(columnNumber(rendered, "region_miss_rate")));
  EXPECT_GE(columnNumber(region, "detection_rate"), columnNumber(rendered, "detection_rate_ci95_lo"));
  EXPECT_LE(columnNumber(region, "detection_rate"), columnNumber(rendered, "detection_rate_ci95_hi"));
  EXPECT_LE(columnNumber(region, "outlier_rate"), columnNumber(rendered, "outlier_rate"));
  EXPECT_NEAR(columnNumber(region, "px_error_median"), columnNumber(rendered, "px_error_median"), 0.1);
  EXPECT_NEAR(columnNumber(region, "error_median_cm"), columnNumber(rendered, "error_median_cm"), 0.2);
  EXPECT_LT(columnNumber(region, "px_per_image"), 0.25 * columnNumber(rendered, "px_per_image"));
  EXPECT_EQ(columnNumber(rendered, "px_per_image"), 640.0 * 480.0);
  // Re-acquisition is counted per camera; both rendered paths see the same events (the same
  // frames, hidden and out-of-view marks).
  EXPECT_EQ(columnNumber(region, "reacquire_events"), columnNumber(rendered, "reacquire_events"));
}

TEST(VisionAgreementTest, GeometricRecoversItsParametersAndRenderedShowsTheDetector) {
  testing::TempDir dir;
  const std::string dataset = recordSpinFlights(dir, 2);
  // The detector of prepare() with train_frames 6 (`ttlab train detector --source rendered`
  // writes the same classifier), trained once for both runs below.
  const testing::CommandResult trained = testing::runTtlab(
      "train detector --source rendered --train 6 --test 1 --seed 1 --out " + (dir / "ball.txt"));
  ASSERT_EQ(trained.code, 0) << trained.output;
  // Every third frame of 270 slots: 90 per flight, 2 flights (~140 frames with the ball before
  // the floor, ~560 rendered images).
  const RunSummary s =
      run(dataset, dir / "ball.txt", dir / "out", 180, "[rendered, rendered_region, geometric]", 2);
  ASSERT_EQ(s.rows.size(), 3u);
  const ResultRow& rendered = s.rows[0];
  const ResultRow& region = s.rows[1];
  const ResultRow& geometric = s.rows[2];
  ASSERT_EQ(testing::columnText(rendered, "pipeline"), "rendered");
  ASSERT_EQ(testing::columnText(region, "pipeline"), "rendered_region");
  ASSERT_EQ(testing::columnText(geometric, "pipeline"), "geometric");
  // Same flights and frames, same cameras.
  EXPECT_EQ(columnNumber(rendered, "flights"), 2.0);
  EXPECT_GT(columnNumber(rendered, "frames"), 100.0);
  EXPECT_EQ(columnNumber(rendered, "frames"), columnNumber(geometric, "frames"));
  EXPECT_EQ(columnNumber(rendered, "in_view_rate"), columnNumber(geometric, "in_view_rate"));
  EXPECT_GT(columnNumber(rendered, "in_view_rate"), 0.8);

  expectGeometricRecoversItsParameters(geometric);
  expectRenderedShowsTheDetector(rendered, geometric);
  expectRegionsLoseNothing(region, rendered);

  // Thread count: the first 30 rendered frames again on one thread (one OSMesa context instead
  // of two) give the same per-frame records, digit for digit.
  const RunSummary one = run(dataset, dir / "ball.txt", dir / "one", 30, "[rendered]", 1);
  ASSERT_EQ(one.rows.size(), 1u);
  const auto a = trialRows(dir / "out", "rendered");
  const auto b = trialRows(dir / "one", "rendered");
  ASSERT_EQ(b.size(), 30u);
  for (const auto& [trial, row] : b) {
    ASSERT_TRUE(a.count(trial)) << trial;
    EXPECT_EQ(a.at(trial), row) << "trial " << trial;
  }
}

TEST(VisionAgreementTest, ParamsAreStrict) {
  RunOptions options;
  options.config_path = kConfig;
  options.overrides = {"params.vision.rig=rig.yaml"};
  EXPECT_THROW(resolveConfig(options), ConfigError);
  options.overrides = {"params.pixel_noise_px=1.0"};  // belongs under vision:
  EXPECT_THROW(resolveConfig(options), ConfigError);
  options.overrides = {"sweep.pipeline=[truth]"};
  EXPECT_THROW(resolveConfig(options), ConfigError);
}

}  // namespace
}  // namespace ttlab::experiments
