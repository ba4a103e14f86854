#include "core/ball/trajectory_cleaning.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <vector>

#include "core/check.h"

namespace ttlab {

SampledTrajectory withoutOutliers(const SampledTrajectory& trajectory,
                                  const TrajectoryCleaningOptions& options, int* dropped) {
  const char* where = "withoutOutliers";
  TTLAB_CHECK(options.half_window_steps >= 1, where, "half_window_steps = ",
              options.half_window_steps, ", expected >= 1");
  TTLAB_CHECK(options.min_neighbours >= 3 && options.min_neighbours <= 2 * options.half_window_steps,
              where, "min_neighbours = ", options.min_neighbours, ", expected in [3, ",
              2 * options.half_window_steps, "] (2 half_window_steps)");
  TTLAB_CHECK(options.max_residual_m > 0, where, "max_residual_m = ", options.max_residual_m,
              ", expected > 0");
  const std::vector<Eigen::Vector3d>& p = trajectory.p_WBall_m;
  const int n = trajectory.size(), W = options.half_window_steps;
  SampledTrajectory out = trajectory;
  int removed = 0;
  // Neighbour offsets (frames from k) and whether each is still in the fit.
  std::vector<int> offset;
  std::vector<char> used;
  offset.reserve(2 * W);
  used.reserve(2 * W);
  for (int k = 0; k < n; ++k) {
    if (!p[k].allFinite()) continue;
    offset.clear();
    for (int j = std::max(0, k - W); j <= std::min(n - 1, k + W); ++j) {
      if (j != k && p[j].allFinite()) offset.push_back(j - k);
    }
    used.assign(offset.size(), 1);
    int count = static_cast<int>(offset.size());
    bool confirmed = false;
    while (count >= options.min_neighbours) {
      // Parabola C^T (1, s, s^2) in the frame offset s (well scaled: |s| <= W).
      Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
      Eigen::Matrix3d AtY = Eigen::Matrix3d::Zero();
      for (std::size_t i = 0; i < offset.size(); ++i) {
        if (!used[i]) continue;
        const double s = offset[i];
        const Eigen::Vector3d a(1.0, s, s * s);
        AtA += a * a.transpose();
        AtY += a * p[k + offset[i]].transpose();
      }
      // >= 3 distinct frames: AtA is positive definite.
      const Eigen::LDLT<Eigen::Matrix3d> ldlt(AtA);
      const Eigen::Matrix3d C = ldlt.solve(AtY);
      int worst = -1;
      double worst_m = options.max_residual_m;
      for (std::size_t i = 0; i < offset.size(); ++i) {
        if (!used[i]) continue;
        const double s = offset[i];
        const Eigen::Vector3d a(1.0, s, s * s);
        // The deleted residual r / (1 - h_i): how far the point is from the fit of the others.
        // A plain residual would let a far point at a window's end pull the parabola onto itself
        // and push the inliers out instead.
        const double h = a.dot(ldlt.solve(a));
        const double r = (p[k + offset[i]] - C.transpose() * a).norm() / std::max(1.0 - h, 1e-3);
        if (r > worst_m) {
          worst_m = r;
          worst = static_cast<int>(i);
        }
      }
      if (worst < 0) {
        // The fit's leverage at k, h = (A^T A)^-1_00: ~0.2 inside the flight, ~2 at its ends
        // where the parabola extrapolates from one side.
        const double leverage = ldlt.solve(Eigen::Vector3d::UnitX())[0];
        confirmed = (p[k] - C.row(0).transpose()).norm() <=
                    options.max_residual_m * std::sqrt(1.0 + leverage);
        break;
      }
      used[worst] = 0;
      --count;
    }
    if (!confirmed) {
      out.p_WBall_m[k].setConstant(std::numeric_limits<double>::quiet_NaN());
      ++removed;
    }
  }
  if (dropped != nullptr) *dropped = removed;
  return out;
}

}  // namespace ttlab
