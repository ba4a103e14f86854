#include "experiments/harness/stats.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace ttlab::experiments {

double mean(const std::vector<double>& x) {
  if (x.empty()) throw std::invalid_argument("mean: empty sample");
  return std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}

double stddev(const std::vector<double>& x) {
  if (x.size() < 2) return 0.0;
  const double m = mean(x);
  double ss = 0.0;
  for (double v : x) ss += (v - m) * (v - m);
  return std::sqrt(ss / static_cast<double>(x.size() - 1));
}

namespace {

// Continued fraction of the regularised incomplete beta function (modified Lentz).
double betaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  constexpr double kEps = 1e-15;
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 500; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < kEps) break;
  }
  return h;
}

double regularizedBeta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                           a * std::log(x) + b * std::log1p(-x);
  // The continued fraction converges fast only below the mean; use the symmetry otherwise.
  if (x < (a + 1.0) / (a + b + 2.0)) {
    return std::exp(log_front) * betaContinuedFraction(a, b, x) / a;
  }
  return 1.0 - std::exp(log_front) * betaContinuedFraction(b, a, 1.0 - x) / b;
}

// P(T <= t) for Student's t with `dof` degrees of freedom.
double studentTCdf(double t, double dof) {
  const double x = dof / (dof + t * t);
  const double tail = 0.5 * regularizedBeta(0.5 * dof, 0.5, x);
  return t >= 0.0 ? 1.0 - tail : tail;
}

}  // namespace

double normalQuantile(double p) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("normalQuantile: p must be in (0, 1)");
  // Bisection on erfc keeps this exact to double precision without tabulated coefficients.
  double lo = -40.0;
  double hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double cdf = 0.5 * std::erfc(-mid / std::sqrt(2.0));
    (cdf < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double studentTQuantile(double level, double dof) {
  if (!(level > 0.0 && level < 1.0)) {
    throw std::invalid_argument("studentTQuantile: level must be in (0, 1)");
  }
  if (!(dof >= 1.0)) throw std::invalid_argument("studentTQuantile: dof must be >= 1");
  const double p = 1.0 - (1.0 - level) / 2.0;
  double lo = 0.0;
  double hi = 1.0;
  while (studentTCdf(hi, dof) < p) hi *= 2.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (studentTCdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Interval meanInterval(const std::vector<double>& x, double level) {
  const double m = mean(x);
  if (x.size() < 2) return {m, m};
  const double n = static_cast<double>(x.size());
  const double half = studentTQuantile(level, n - 1.0) * stddev(x) / std::sqrt(n);
  return {m - half, m + half};
}

Interval wilsonInterval(std::int64_t successes, std::int64_t n, double level) {
  if (n < 1 || successes < 0 || successes > n) {
    throw std::invalid_argument("wilsonInterval: need 0 <= successes <= n and n >= 1, got " +
                                std::to_string(successes) + " of " + std::to_string(n));
  }
  const double z = normalQuantile(1.0 - (1.0 - level) / 2.0);
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(successes) / nn;
  const double denom = 1.0 + z * z / nn;
  const double centre = (p + z * z / (2.0 * nn)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z * z / (4.0 * nn * nn)) / denom;
  // At p = 0 (or 1) the bound is exactly 0 (or 1); the formula leaves round-off there (4e-19).
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half),
          successes == n ? 1.0 : std::min(1.0, centre + half)};
}

std::vector<double> bootstrapMeans(const std::vector<double>& x, int resamples,
                                   std::size_t sample_size, std::mt19937_64& rng) {
  if (x.empty()) throw std::invalid_argument("bootstrapMeans: empty sample");
  const std::size_t m = sample_size == 0 ? x.size() : sample_size;
  std::uniform_int_distribution<std::size_t> pick(0, x.size() - 1);
  std::vector<double> out(static_cast<std::size_t>(resamples));
  for (double& value : out) {
    double sum = 0.0;
    for (std::size_t i = 0; i < m; ++i) sum += x[pick(rng)];
    value = sum / static_cast<double>(m);
  }
  return out;
}

}  // namespace ttlab::experiments
