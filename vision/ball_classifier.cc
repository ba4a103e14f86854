#include "vision/ball_classifier.h"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "core/check.h"

namespace ttlab::vision {
namespace {

constexpr int kHalf = BallClassifier::kSize / 2;
constexpr int kBlock = 32;  // output pixels per register block (4 x 8 floats)

// Row stride of the padded planes: image width + 4 border columns, rounded up so that a full
// block read past the last output pixel stays inside the buffer.
int paddedStride(int width) { return (width + 2 * kHalf + kBlock + 7) / 8 * 8; }

struct RawWeights {
  float w[BallClassifier::kWeights];  // (ch, dy, dx) order: one plane at a time
  float bias;
};

// Portable kernel: the compiler vectorises the inner loop over the block.
void convolveRowsGeneric(const RawWeights& k, const float* planes, int plane_size, int stride,
                         int width, int row_begin, int row_end, cv::Mat* logit) {
  float acc[kBlock];
  for (int y = row_begin; y < row_end; ++y) {
    float* out = logit->ptr<float>(y);
    for (int x0 = 0; x0 < width; x0 += kBlock) {
      for (int i = 0; i < kBlock; ++i) acc[i] = k.bias;
      int t = 0;
      for (int ch = 0; ch < 3; ++ch) {
        for (int dy = 0; dy < BallClassifier::kSize; ++dy) {
          const float* in = planes + ch * plane_size + (y + dy) * stride + x0;
          for (int dx = 0; dx < BallClassifier::kSize; ++dx, ++t) {
            const float w = k.w[t];
            for (int i = 0; i < kBlock; ++i) acc[i] += w * in[dx + i];
          }
        }
      }
      const int n = std::min(kBlock, width - x0);
      std::copy(acc, acc + n, out + x0);
    }
  }
}

__attribute__((target("avx2,fma"))) void convolveRowsAvx2(const RawWeights& k,
                                                          const float* planes, int plane_size,
                                                          int stride, int width, int row_begin,
                                                          int row_end, cv::Mat* logit) {
  alignas(32) float tail[kBlock];
  for (int y = row_begin; y < row_end; ++y) {
    float* out = logit->ptr<float>(y);
    for (int x0 = 0; x0 < width; x0 += kBlock) {
      __m256 a0 = _mm256_set1_ps(k.bias), a1 = a0, a2 = a0, a3 = a0;
      int t = 0;
      for (int ch = 0; ch < 3; ++ch) {
        for (int dy = 0; dy < BallClassifier::kSize; ++dy) {
          const float* in = planes + ch * plane_size + (y + dy) * stride + x0;
          for (int dx = 0; dx < BallClassifier::kSize; ++dx, ++t) {
            const __m256 w = _mm256_set1_ps(k.w[t]);
            const float* p = in + dx;
            a0 = _mm256_fmadd_ps(w, _mm256_loadu_ps(p), a0);
            a1 = _mm256_fmadd_ps(w, _mm256_loadu_ps(p + 8), a1);
            a2 = _mm256_fmadd_ps(w, _mm256_loadu_ps(p + 16), a2);
            a3 = _mm256_fmadd_ps(w, _mm256_loadu_ps(p + 24), a3);
          }
        }
      }
      if (x0 + kBlock <= width) {
        _mm256_storeu_ps(out + x0, a0);
        _mm256_storeu_ps(out + x0 + 8, a1);
        _mm256_storeu_ps(out + x0 + 16, a2);
        _mm256_storeu_ps(out + x0 + 24, a3);
      } else {
        _mm256_store_ps(tail, a0);
        _mm256_store_ps(tail + 8, a1);
        _mm256_store_ps(tail + 16, a2);
        _mm256_store_ps(tail + 24, a3);
        std::copy(tail, tail + (width - x0), out + x0);
      }
    }
  }
}

bool cpuHasAvx2Fma() {
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
}

double sigmoid(double z) { return z >= 0 ? 1.0 / (1.0 + std::exp(-z)) : std::exp(z) / (1.0 + std::exp(z)); }

// log(1 + exp(z)) without overflow.
double softplus(double z) { return z > 0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z)); }

void checkImage(const cv::Mat& rgb, const char* where) {
  TTLAB_CHECK(rgb.type() == CV_8UC3, where, "image type is ", rgb.type(), ", expected CV_8UC3 (",
              CV_8UC3, ")");
  TTLAB_CHECK(rgb.rows >= 1 && rgb.cols >= 1, where, "image is empty");
}

// Minimum squared distance (in radii of the nearest ball, as a fraction) -> label class.
// Returns +1 positive, -1 negative, 0 ignored.
int labelOf(const std::vector<BallLabel>& balls, double u, double v, const TrainingOptions& o) {
  int label = -1;
  for (const BallLabel& b : balls) {
    const double d = std::hypot(u - b.u_px, v - b.v_px);
    if (d < o.inner_fraction * b.radius_px) return 1;
    if (d <= o.outer_fraction * b.radius_px) label = 0;
  }
  return label;
}

}  // namespace

BallClassifier::BallClassifier(const std::array<double, kWeights>& weights, double bias)
    : weights_(weights), bias_(bias) {
  for (double w : weights) TTLAB_CHECK(std::isfinite(w), "BallClassifier", "a weight is not finite");
  TTLAB_CHECK(std::isfinite(bias), "BallClassifier", "bias is ", bias, ", expected finite");
}

double BallClassifier::logitAt(const cv::Mat& rgb, int row, int col) const {
  checkImage(rgb, "BallClassifier::logitAt");
  double z = bias_;
  for (int dy = 0; dy < kSize; ++dy) {
    const int r = std::clamp(row + dy - kHalf, 0, rgb.rows - 1);
    for (int dx = 0; dx < kSize; ++dx) {
      const int c = std::clamp(col + dx - kHalf, 0, rgb.cols - 1);
      const cv::Vec3b& px = rgb.at<cv::Vec3b>(r, c);
      for (int ch = 0; ch < 3; ++ch) {
        z += weights_[(dy * kSize + dx) * 3 + ch] * (px[ch] - 127.5) / 127.5;
      }
    }
  }
  return z;
}

void BallClassifier::logitImage(const cv::Mat& rgb, cv::Mat* logit,
                                std::vector<float>* padded) const {
  checkImage(rgb, "BallClassifier::logitImage");
  const int width = rgb.cols;
  const int height = rgb.rows;
  const int stride = paddedStride(width);
  const int plane_size = stride * (height + 2 * kHalf);
  if (padded->size() < static_cast<std::size_t>(3 * plane_size)) padded->assign(3 * plane_size, 0.0f);
  logit->create(height, width, CV_32F);

  // Fold x = (I - 127.5) / 127.5 into the weights: logit = b' + sum w' I.
  RawWeights k;
  double bias = bias_;
  for (int ch = 0; ch < 3; ++ch) {
    for (int dy = 0; dy < kSize; ++dy) {
      for (int dx = 0; dx < kSize; ++dx) {
        const double w = weights_[(dy * kSize + dx) * 3 + ch];
        k.w[(ch * kSize + dy) * kSize + dx] = static_cast<float>(w / 127.5);
        bias -= w;
      }
    }
  }
  k.bias = static_cast<float>(bias);

  // De-interleave into three planes with replicated borders.
  float* planes = padded->data();
  for (int y = 0; y < height + 2 * kHalf; ++y) {
    const std::uint8_t* src = rgb.ptr<std::uint8_t>(std::clamp(y - kHalf, 0, height - 1));
    float* r = planes + y * stride;
    float* g = r + plane_size;
    float* b = g + plane_size;
    for (int x = 0; x < width; ++x) {
      r[x + kHalf] = src[3 * x];
      g[x + kHalf] = src[3 * x + 1];
      b[x + kHalf] = src[3 * x + 2];
    }
    for (int x = 0; x < kHalf; ++x) {
      r[x] = src[0];
      g[x] = src[1];
      b[x] = src[2];
      r[width + kHalf + x] = src[3 * (width - 1)];
      g[width + kHalf + x] = src[3 * (width - 1) + 1];
      b[width + kHalf + x] = src[3 * (width - 1) + 2];
    }
  }
  if (cpuHasAvx2Fma()) {
    convolveRowsAvx2(k, planes, plane_size, stride, width, 0, height, logit);
  } else {
    convolveRowsGeneric(k, planes, plane_size, stride, width, 0, height, logit);
  }
}

std::string BallClassifier::toText() const {
  std::ostringstream out;
  out.precision(17);
  out << "ttlab-ball-classifier 1\n" << bias_ << "\n";
  for (double w : weights_) out << w << "\n";
  return out.str();
}

BallClassifier BallClassifier::fromText(const std::string& text, const std::string& source) {
  std::istringstream file(text);
  std::string magic;
  std::getline(file, magic);
  if (magic != "ttlab-ball-classifier 1") {
    throw std::runtime_error(source + ":1: expected \"ttlab-ball-classifier 1\", got \"" +
                             magic.substr(0, 80) + "\"");
  }
  auto read = [&](int line) {
    std::string value;
    if (!std::getline(file, value)) {
      throw std::runtime_error(source + ":" + std::to_string(line) +
                               ": missing value (expected 76)");
    }
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (end == value.c_str() || *end != '\0' || !std::isfinite(v)) {
      throw std::runtime_error(source + ":" + std::to_string(line) +
                               ": expected a finite number, got \"" + value.substr(0, 80) + "\"");
    }
    return v;
  };
  const double bias = read(2);
  std::array<double, kWeights> w;
  for (int i = 0; i < kWeights; ++i) w[i] = read(3 + i);
  std::string rest;
  while (std::getline(file, rest)) {
    if (!rest.empty()) {
      throw std::runtime_error(source + ":" + std::to_string(kWeights + 3) +
                               ": unexpected text after the 76 values");
    }
  }
  return BallClassifier(w, bias);
}

BallClassifier BallClassifier::loadText(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path + ": cannot open classifier file");
  std::ostringstream text;
  text << file.rdbuf();
  return fromText(text.str(), path);
}

namespace {

// Training examples as raw patches (75 bytes each) with a label and an importance weight.
struct PatchSet {
  std::vector<std::array<std::uint8_t, BallClassifier::kWeights>> patches;
  std::vector<double> y, weight;
  int positives = 0, negatives = 0;

  double totalWeight() const {
    double total = 0.0;
    for (double w : weight) total += w;
    return total;
  }
  // log(positive weight / negative weight): the bias before any pixel is seen.
  double priorLogOdds() const {
    double pos_weight = 0.0;
    for (std::size_t i = 0; i < weight.size(); ++i) pos_weight += weight[i] * y[i];
    return std::log(pos_weight / (totalWeight() - pos_weight));
  }
};

PatchSet collectPatches(const std::vector<LabelledImage>& images, const TrainingOptions& options,
                        std::mt19937_64& rng) {
  PatchSet set;
  std::vector<std::array<std::uint8_t, BallClassifier::kWeights>>& patches = set.patches;
  std::vector<double>& y = set.y;
  std::vector<double>& weight = set.weight;
  auto addPatch = [&](const cv::Mat& rgb, int row, int col, double label, double w) {
    std::array<std::uint8_t, BallClassifier::kWeights> p;
    for (int dy = 0; dy < BallClassifier::kSize; ++dy) {
      const int r = std::clamp(row + dy - kHalf, 0, rgb.rows - 1);
      for (int dx = 0; dx < BallClassifier::kSize; ++dx) {
        const int c = std::clamp(col + dx - kHalf, 0, rgb.cols - 1);
        const cv::Vec3b& px = rgb.at<cv::Vec3b>(r, c);
        for (int ch = 0; ch < 3; ++ch) p[(dy * BallClassifier::kSize + dx) * 3 + ch] = px[ch];
      }
    }
    patches.push_back(p);
    y.push_back(label);
    weight.push_back(w);
  };
  int& positives = set.positives;
  int& negatives = set.negatives;
  for (const LabelledImage& im : images) {
    checkImage(im.rgb, "trainBallClassifier");
    // Positives: every pixel of every ball's inner disc.
    for (const BallLabel& b : im.balls) {
      const int r0 = std::max(0, static_cast<int>(std::floor(b.v_px - b.radius_px)));
      const int r1 = std::min(im.rgb.rows - 1, static_cast<int>(std::ceil(b.v_px + b.radius_px)));
      const int c0 = std::max(0, static_cast<int>(std::floor(b.u_px - b.radius_px)));
      const int c1 = std::min(im.rgb.cols - 1, static_cast<int>(std::ceil(b.u_px + b.radius_px)));
      for (int r = r0; r <= r1; ++r) {
        for (int c = c0; c <= c1; ++c) {
          if (labelOf(im.balls, c, r, options) == 1) {
            addPatch(im.rgb, r, c, 1.0, 1.0);
            ++positives;
          }
        }
      }
    }
    // Negatives: uniform ones stand for every negative pixel of the image (importance weight),
    // hard ones near the balls are extra examples of the rim and its surroundings.
    std::uniform_int_distribution<int> row(0, im.rgb.rows - 1), col(0, im.rgb.cols - 1);
    const double per_uniform = static_cast<double>(im.rgb.rows) * im.rgb.cols /
                               std::max(1, options.negatives_per_image);
    for (int k = 0; k < options.negatives_per_image; ++k) {
      const int r = row(rng), c = col(rng);
      if (labelOf(im.balls, c, r, options) != -1) continue;
      addPatch(im.rgb, r, c, 0.0, per_uniform);
      ++negatives;
    }
    for (const BallLabel& b : im.balls) {
      std::uniform_real_distribution<double> offset(-4.0 * b.radius_px - 3, 4.0 * b.radius_px + 3);
      for (int k = 0; k < options.hard_negatives_per_image; ++k) {
        const int r = static_cast<int>(std::lround(b.v_px + offset(rng)));
        const int c = static_cast<int>(std::lround(b.u_px + offset(rng)));
        if (r < 0 || c < 0 || r >= im.rgb.rows || c >= im.rgb.cols) continue;
        if (labelOf(im.balls, c, r, options) != -1) continue;
        addPatch(im.rgb, r, c, 0.0, 1.0);
        ++negatives;
      }
    }
  }
  TTLAB_CHECK(positives > 0 && negatives > 0, "trainBallClassifier", "got ", positives,
              " positive and ", negatives, " negative pixels, expected both > 0");

  return set;
}

// Newton's method with backtracking on the weighted logistic loss; returns the 75 weights, then
// the bias. Appends each iteration's loss to report->loss.
Eigen::VectorXd fitLogistic(const PatchSet& set, const TrainingOptions& options,
                            TrainingReport* report) {
  constexpr int D = BallClassifier::kWeights + 1;  // + bias feature
  const auto& patches = set.patches;
  const std::vector<double>& y = set.y;
  const std::vector<double>& weight = set.weight;
  const int n = static_cast<int>(patches.size());
  const double total_weight = set.totalWeight();
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(D);  // 75 weights, then the bias
  theta(D - 1) = set.priorLogOdds();

  constexpr int kChunk = 4096;
  Eigen::MatrixXd X(kChunk, D);
  auto fillChunk = [&](int begin, int count) {
    for (int i = 0; i < count; ++i) {
      const auto& p = patches[begin + i];
      for (int k = 0; k < BallClassifier::kWeights; ++k) X(i, k) = (p[k] - 127.5) / 127.5;
      X(i, D - 1) = 1.0;
    }
  };
  // Mean weighted cross-entropy + l2/2 |w|^2 (bias not regularised).
  auto loss = [&](const Eigen::VectorXd& t) {
    double sum = 0.0;
    for (int begin = 0; begin < n; begin += kChunk) {
      const int count = std::min(kChunk, n - begin);
      fillChunk(begin, count);
      const Eigen::VectorXd z = X.topRows(count) * t;
      for (int i = 0; i < count; ++i) {
        sum += weight[begin + i] * (softplus(z(i)) - y[begin + i] * z(i));
      }
    }
    return sum / total_weight + 0.5 * options.l2 * t.head(D - 1).squaredNorm();
  };
  TrainingReport& rep = *report;
  double current = loss(theta);
  rep.loss.push_back(current);
  for (int it = 0; it < options.max_iterations; ++it) {
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(D, D);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(D);
    Eigen::VectorXd s(kChunk);
    for (int begin = 0; begin < n; begin += kChunk) {
      const int count = std::min(kChunk, n - begin);
      fillChunk(begin, count);
      const Eigen::VectorXd z = X.topRows(count) * theta;
      Eigen::VectorXd r(count);
      for (int i = 0; i < count; ++i) {
        const double p = sigmoid(z(i));
        r(i) = weight[begin + i] * (p - y[begin + i]);
        s(i) = std::sqrt(weight[begin + i] * p * (1.0 - p));
      }
      g.noalias() += X.topRows(count).transpose() * r;
      const Eigen::MatrixXd Xs = s.head(count).asDiagonal() * X.topRows(count);
      H.selfadjointView<Eigen::Lower>().rankUpdate(Xs.transpose());
    }
    H = H.selfadjointView<Eigen::Lower>();
    g /= total_weight;
    H /= total_weight;
    g.head(D - 1) += options.l2 * theta.head(D - 1);
    H.diagonal().head(D - 1).array() += options.l2;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
    Eigen::VectorXd step = -ldlt.solve(g);
    if (ldlt.info() != Eigen::Success || !step.allFinite()) break;
    // Backtracking: Newton steps on a convex loss rarely need it, far from the optimum they can.
    double next = loss(theta + step);
    int halvings = 0;
    while (!(next <= current) && halvings < 20) {
      step *= 0.5;
      next = loss(theta + step);
      ++halvings;
    }
    if (!(next <= current)) break;
    theta += step;
    const double improvement = current - next;
    current = next;
    rep.loss.push_back(current);
    if (improvement < 1e-9 * std::max(1.0, current)) break;
  }
  return theta;
}

}  // namespace

BallClassifier trainBallClassifier(const std::vector<LabelledImage>& images,
                                   const TrainingOptions& options, std::mt19937_64& rng,
                                   TrainingReport* report) {
  TTLAB_CHECK(!images.empty(), "trainBallClassifier", "no training images");
  TTLAB_CHECK(options.inner_fraction > 0 && options.outer_fraction >= options.inner_fraction,
              "trainBallClassifier", "expected 0 < inner_fraction <= outer_fraction");
  const PatchSet set = collectPatches(images, options, rng);
  TrainingReport local;
  TrainingReport& rep = report != nullptr ? *report : local;
  rep = TrainingReport{};
  rep.positives = set.positives;
  rep.negatives = set.negatives;
  const Eigen::VectorXd theta = fitLogistic(set, options, &rep);
  constexpr int D = BallClassifier::kWeights + 1;
  std::array<double, BallClassifier::kWeights> w;
  for (int k = 0; k < BallClassifier::kWeights; ++k) w[k] = theta(k);
  return BallClassifier(w, theta(D - 1));
}

PixelMetrics evaluatePixels(const BallClassifier& classifier,
                            const std::vector<LabelledImage>& images, double threshold,
                            const TrainingOptions& labelling) {
  TTLAB_CHECK(threshold > 0.0 && threshold < 1.0, "evaluatePixels", "threshold is ", threshold,
              ", expected in (0, 1)");
  const float logit_threshold = static_cast<float>(std::log(threshold / (1.0 - threshold)));
  PixelMetrics m;
  cv::Mat logit;
  std::vector<float> scratch;
  for (const LabelledImage& im : images) {
    classifier.logitImage(im.rgb, &logit, &scratch);
    for (int r = 0; r < logit.rows; ++r) {
      const float* row = logit.ptr<float>(r);
      for (int c = 0; c < logit.cols; ++c) {
        const bool predicted = row[c] > logit_threshold;
        // Labels only matter near balls or where the classifier fires.
        if (!predicted && im.balls.empty()) continue;
        const int label = labelOf(im.balls, c, r, labelling);
        if (label == 1) {
          predicted ? ++m.true_positives : ++m.false_negatives;
        } else if (label == -1 && predicted) {
          ++m.false_positives;
        }
      }
    }
  }
  const long predicted = m.true_positives + m.false_positives;
  const long actual = m.true_positives + m.false_negatives;
  m.precision = predicted > 0 ? static_cast<double>(m.true_positives) / predicted : 1.0;
  m.recall = actual > 0 ? static_cast<double>(m.true_positives) / actual : 1.0;
  return m;
}

}  // namespace ttlab::vision
