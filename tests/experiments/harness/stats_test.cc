// Tests for experiments/harness/stats.h against published quantiles and textbook examples.
#include <gtest/gtest.h>

#include <cstdint>

#include "experiments/harness/stats.h"

namespace ttlab::experiments {
namespace {

TEST(StatsTest, QuantilesMatchTables) {
  // Tables give 4-5 digits; 1e-4 is their rounding.
  EXPECT_NEAR(normalQuantile(0.975), 1.95996, 1e-4);
  EXPECT_NEAR(normalQuantile(0.5), 0.0, 1e-12);
  EXPECT_NEAR(studentTQuantile(0.95, 1), 12.7062, 1e-4);
  EXPECT_NEAR(studentTQuantile(0.95, 10), 2.2281, 1e-4);
  EXPECT_NEAR(studentTQuantile(0.99, 30), 2.7500, 1e-4);
  EXPECT_NEAR(studentTQuantile(0.95, 1e6), 1.95996, 1e-4);
}

TEST(StatsTest, SummaryStatistics) {
  const std::vector<double> x = {4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(mean(x), 2.5);
  EXPECT_DOUBLE_EQ(median(x), 2.5);
  EXPECT_NEAR(stddev(x), 1.2909944487358056, 1e-15);
  EXPECT_DOUBLE_EQ(quantile(x, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile(x, 1.0), 4.0);
  EXPECT_THROW(mean({}), std::invalid_argument);
}

TEST(StatsTest, IntervalsMatchWorkedExamples) {
  // Wilson interval for 81/263 (Wilson 1927 / Newcombe 1998 example): [0.2553, 0.3662].
  const Interval w = wilsonInterval(81, 263);
  EXPECT_NEAR(w.lo, 0.2553, 1e-4);
  EXPECT_NEAR(w.hi, 0.3662, 1e-4);
  // Zero successes still give a non-degenerate upper bound (the "rule of three" region).
  EXPECT_GT(wilsonInterval(0, 100).hi, 0.03);
  EXPECT_DOUBLE_EQ(wilsonInterval(0, 100).lo, 0.0);
  // All or none: the bound is exactly 0 or 1 at every n (500 used to print 4.3e-19).
  for (const std::int64_t n : {7, 16, 500, 2000}) {
    EXPECT_EQ(wilsonInterval(0, n).lo, 0.0) << n;
    EXPECT_EQ(wilsonInterval(n, n).hi, 1.0) << n;
  }
  // t interval of {1,2,3,4}: 2.5 +- 3.1824 * 1.29099 / 2.
  const Interval t = meanInterval({1, 2, 3, 4});
  EXPECT_NEAR(t.hi - 2.5, 3.18245 * 1.2909944 / 2.0, 1e-4);
  EXPECT_THROW(wilsonInterval(5, 3), std::invalid_argument);
}

TEST(StatsTest, BootstrapIsSeededAndCentred) {
  std::mt19937_64 a(1);
  std::mt19937_64 b(1);
  const std::vector<double> x = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  const auto ma = bootstrapMeans(x, 2000, 0, a);
  EXPECT_EQ(ma, bootstrapMeans(x, 2000, 0, b));
  // The bootstrap mean of means is within 0.1 of 5.5 (its sd is ~0.02 for 2000 resamples).
  EXPECT_NEAR(mean(ma), 5.5, 0.1);
}

}  // namespace
}  // namespace ttlab::experiments
