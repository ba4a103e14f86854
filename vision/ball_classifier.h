// The single 5x5 convolutional unit of thesis section 3.2.1: a per-pixel logistic classifier.
//
//   p(ball at pixel (r, c)) = sigmoid(b + sum_{dy, dx, ch} w[dy][dx][ch] * x(r + dy - 2, c + dx - 2, ch))
//   x = (I - 127.5) / 127.5 in [-1, 1]
//
// over the 5x5x3 patch of an 8-bit RGB image (channels in R, G, B order; borders replicated).
// 75 weights + 1 bias, trained by minimising the cross-entropy (Newton's method with L2
// regularisation: the loss is convex, so each Newton step is exact and few are needed) on pixels
// labelled from ball centres and radii.
//
// Fast application (logitImage): the weights are folded into raw-pixel weights and the 75 taps run
// as float multiply-adds over 32 pixels at a time (AVX2+FMA when the CPU has it, plain SSE
// otherwise), on borders replicated once per image. No allocation once a detector has seen an
// image of that size. Logits rather than probabilities go to Algorithm 6: sigmoid is monotone, so
// thresholds map one-to-one (logit(T)) and the 300k exp() calls are saved.
//
// File format (text, toText/fromText): "ttlab-ball-classifier 1", then the bias, then 75 finite
// weights in (dy, dx, ch) order, one per line. Files are written by the caller through
// experiments/harness/atomic_file.h (vision keeps no writer of its own).
#pragma once

#include <array>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace ttlab::vision {

struct BallLabel {
  double u_px = 0.0;  // centre column
  double v_px = 0.0;  // centre row
  double radius_px = 0.0;
};

struct LabelledImage {
  cv::Mat rgb;  // CV_8UC3, R G B
  std::vector<BallLabel> balls;
};

class BallClassifier {
 public:
  static constexpr int kSize = 5;
  static constexpr int kWeights = kSize * kSize * 3;

  BallClassifier() { weights_.fill(0.0); }
  BallClassifier(const std::array<double, kWeights>& weights, double bias);

  const std::array<double, kWeights>& weights() const { return weights_; }
  double bias() const { return bias_; }

  // The logit at one pixel, straight from the definition (reference for tests; slow).
  double logitAt(const cv::Mat& rgb, int row, int col) const;
  // Logits of every pixel into `logit` (CV_32F, same size; reallocated only if the size changes).
  // `padded` is scratch (float planes with replicated borders), reused across calls.
  void logitImage(const cv::Mat& rgb, cv::Mat* logit, std::vector<float>* padded) const;

  std::string toText() const;
  // Throws std::runtime_error "<source>:<line>: <problem>" on anything but the format above.
  static BallClassifier fromText(const std::string& text, const std::string& source);
  static BallClassifier loadText(const std::string& path);

 private:
  std::array<double, kWeights> weights_;
  double bias_ = 0.0;
};

// Which pixels are examples: positive within inner_fraction * radius of a labelled centre,
// negative beyond outer_fraction * radius of every centre, ignored in between (the blurred rim).
struct TrainingOptions {
  double inner_fraction = 0.8;
  double outer_fraction = 1.5;
  int negatives_per_image = 4000;  // uniform over the image
  int hard_negatives_per_image = 1000;  // drawn near the ball (within 4 radii), where errors are
  double l2 = 1e-7;              // on the weights; the mean loss itself is only ~1e-3
  int max_iterations = 30;       // Newton steps
};

struct TrainingReport {
  std::vector<double> loss;  // mean weighted cross-entropy after each iteration (index 0: start)
  int positives = 0;
  int negatives = 0;
};

// Trains on `images` (each may hold zero or more balls). Deterministic given `rng`.
BallClassifier trainBallClassifier(const std::vector<LabelledImage>& images,
                                   const TrainingOptions& options, std::mt19937_64& rng,
                                   TrainingReport* report);

// Pixel-level precision and recall at probability `threshold` over labelled images, with the
// same inner/outer labelling (ignored rim pixels count for neither).
struct PixelMetrics {
  double precision = 0.0;
  double recall = 0.0;
  long true_positives = 0;
  long false_positives = 0;
  long false_negatives = 0;
};
PixelMetrics evaluatePixels(const BallClassifier& classifier,
                            const std::vector<LabelledImage>& images, double threshold,
                            const TrainingOptions& labelling);

}  // namespace ttlab::vision
