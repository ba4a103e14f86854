// Summary statistics and confidence intervals for experiment reports.
// Intervals are two-sided at `level` (default 95%). NaN inputs must be filtered by the caller.
#pragma once

#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "core/order_statistics.h"

namespace ttlab::experiments {

struct Interval {
  double lo = 0.0;
  double hi = 0.0;
};

double mean(const std::vector<double>& x);
// Sample standard deviation (n - 1); 0 for fewer than two values.
double stddev(const std::vector<double>& x);
// median and the linear-interpolated quantile (core/order_statistics.h).
using ::ttlab::median;
using ::ttlab::quantile;

// Two-sided Student-t quantile t_{1-(1-level)/2, dof}; dof >= 1.
double studentTQuantile(double level, double dof);
// Standard normal quantile.
double normalQuantile(double p);

// Mean +- t * s / sqrt(n). A single value gives a degenerate interval at that value.
Interval meanInterval(const std::vector<double>& x, double level = 0.95);
// Wilson score interval for `successes` out of `n` (n >= 1).
Interval wilsonInterval(std::int64_t successes, std::int64_t n, double level = 0.95);
// Percentile bootstrap of the mean of resamples of size `sample_size` (the whole sample if 0).
std::vector<double> bootstrapMeans(const std::vector<double>& x, int resamples,
                                   std::size_t sample_size, std::mt19937_64& rng);

}  // namespace ttlab::experiments
