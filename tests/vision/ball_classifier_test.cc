// Tests for vision/ball_classifier.h, vision/ball_detector.h and vision/synthetic_images.h.
#include "vision/ball_classifier.h"

#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "core/random.h"
#include "vision/ball_detector.h"
#include "vision/synthetic_images.h"

namespace ttlab::vision {
namespace {

std::vector<LabelledImage> images(int count, std::uint64_t stream, int width = 320, int height = 240) {
  std::mt19937_64 rng = makeRng(5, {stream});
  SyntheticImageOptions o;
  o.width_px = width;
  o.height_px = height;
  std::vector<LabelledImage> out;
  for (int i = 0; i < count; ++i) out.push_back(synthesizeBallImage(o, rng));
  return out;
}

TrainingOptions smallTraining() {
  TrainingOptions o;
  o.negatives_per_image = 1500;
  o.hard_negatives_per_image = 400;
  return o;
}

TEST(BallClassifierTest, FastLogitsEqualTheDefinition) {
  std::array<double, BallClassifier::kWeights> w;
  std::mt19937_64 rng = makeRng(5, {1});
  std::normal_distribution<double> n(0.0, 1.0);
  for (double& x : w) x = n(rng);
  const BallClassifier c(w, 0.3);
  // 37 columns: not a multiple of the 32-pixel block, so the tail path runs too.
  const cv::Mat rgb = images(1, 2, 37, 23)[0].rgb;
  cv::Mat logit;
  std::vector<float> scratch;
  c.logitImage(rgb, &logit, &scratch);
  for (int r = 0; r < rgb.rows; ++r) {
    for (int col = 0; col < rgb.cols; ++col) {
      // Float accumulation of 75 terms of size ~|w| ~ 1: 1e-4 absolute.
      EXPECT_NEAR(logit.at<float>(r, col), c.logitAt(rgb, r, col), 1e-4) << r << "," << col;
    }
  }
}

TEST(BallClassifierTest, TrainingLowersTheLossAndSeparatesTheBall) {
  const std::vector<LabelledImage> train = images(40, 3);
  const std::vector<LabelledImage> test = images(20, 4);
  std::mt19937_64 rng = makeRng(5, {5});
  TrainingReport report;
  const BallClassifier c = trainBallClassifier(train, smallTraining(), rng, &report);
  ASSERT_GE(report.loss.size(), 3u);
  for (std::size_t i = 1; i < report.loss.size(); ++i) {
    EXPECT_LE(report.loss[i], report.loss[i - 1]) << "iteration " << i;
  }
  // From the prior-only model to a fitted one the cross-entropy must fall several-fold.
  EXPECT_LT(report.loss.back(), 0.3 * report.loss.front());
  // Held-out pixels: an orange disc against lab clutter is linearly separable from 5x5 colour.
  const PixelMetrics m = evaluatePixels(c, test, 0.5, smallTraining());
  EXPECT_GT(m.recall, 0.9);
  EXPECT_GT(m.precision, 0.9);

  // Whole detector on held-out images: the centroid lands on the ball.
  BallDetector detector(c);
  int with_ball = 0, found = 0, spurious = 0;
  for (const LabelledImage& im : test) {
    const auto d = detector.detect(im.rgb);
    if (im.balls.empty()) {
      spurious += d.has_value();
      continue;
    }
    ++with_ball;
    if (!d) continue;
    ++found;
    // Within half a radius: the thresholded region is the (shaded) disc, not its exact outline.
    EXPECT_LT(std::hypot(d->u_px - im.balls[0].u_px, d->v_px - im.balls[0].v_px),
              0.5 * im.balls[0].radius_px + 0.5);
  }
  EXPECT_GE(found, with_ball - 1);
  EXPECT_EQ(spurious, 0);
}

TEST(BallClassifierTest, SaveLoadRoundTrip) {
  std::array<double, BallClassifier::kWeights> w;
  for (int i = 0; i < BallClassifier::kWeights; ++i) w[i] = 0.01 * i - 0.3;
  const BallClassifier c(w, -4.25);
  const std::string path = (std::filesystem::temp_directory_path() / "ttlab_classifier_test.txt").string();
  std::ofstream(path, std::ios::binary) << c.toText();
  const BallClassifier back = BallClassifier::loadText(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.bias(), c.bias());
  EXPECT_EQ(back.weights(), c.weights());  // 17 digits round-trip exactly
  EXPECT_THROW(BallClassifier::loadText("/nonexistent/c.txt"), std::runtime_error);
}

TEST(BallClassifierTest, RejectsNonRgbImages) {
  const BallClassifier c;
  cv::Mat logit;
  std::vector<float> scratch;
  EXPECT_THROW(c.logitImage(cv::Mat(4, 4, CV_8UC1), &logit, &scratch), std::invalid_argument);
}

}  // namespace
}  // namespace ttlab::vision
