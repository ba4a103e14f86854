// Order statistics of a sample: the linear-interpolated quantile and the median (for an even
// count, the mean of the two middle values). One definition for core's fits and the harness's
// reports. NaN inputs must be filtered by the caller.
#pragma once

#include <vector>

namespace ttlab {

// q in [0, 1]; std::invalid_argument for an empty sample or q outside [0, 1].
double quantile(std::vector<double> x, double q);
double median(std::vector<double> x);

}  // namespace ttlab
