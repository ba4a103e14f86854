#include "core/sampling/lloyd.h"

#include <limits>

#include "core/check.h"

namespace ttlab {
namespace {

void checkRectangle(const char* where, double width_m, double height_m, int count, int grid) {
  TTLAB_CHECK(width_m > 0.0 && height_m > 0.0, where, "rectangle is ", width_m, " x ", height_m,
              " m, expected positive sides");
  TTLAB_CHECK(count >= 1, where, "count is ", count, ", expected >= 1");
  TTLAB_CHECK(grid >= 2, where, "grid is ", grid, ", expected >= 2");
}

Eigen::Vector2d gridPoint(double width_m, double height_m, int grid, int i, int j) {
  return Eigen::Vector2d((i + 0.5) * width_m / grid, (j + 0.5) * height_m / grid);
}

int nearest(const Eigen::Matrix2Xd& points, const Eigen::Vector2d& p) {
  int best = 0;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < points.cols(); ++k) {
    const double d2 = (points.col(k) - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = k;
    }
  }
  return best;
}

}  // namespace

Eigen::Matrix2Xd lloydRectangle(double width_m, double height_m, int count, std::mt19937_64& rng,
                                const LloydOptions& options) {
  checkRectangle("lloydRectangle", width_m, height_m, count, options.grid);
  std::uniform_real_distribution<double> ux(0.0, width_m), uy(0.0, height_m);
  Eigen::Matrix2Xd points(2, count);
  for (int k = 0; k < count; ++k) {
    const double x = ux(rng);
    points.col(k) = Eigen::Vector2d(x, uy(rng));
  }
  Eigen::Matrix2Xd sums(2, count);
  Eigen::VectorXd weights(count);
  for (int it = 0; it < options.max_iterations; ++it) {
    sums.setZero();
    weights.setZero();
    for (int i = 0; i < options.grid; ++i) {
      for (int j = 0; j < options.grid; ++j) {
        const Eigen::Vector2d p = gridPoint(width_m, height_m, options.grid, i, j);
        const int k = nearest(points, p);
        sums.col(k) += p;
        weights[k] += 1.0;
      }
    }
    double moved = 0.0;
    for (int k = 0; k < count; ++k) {
      // A point that owns no sample (possible only with more points than samples) stays put.
      if (weights[k] == 0.0) continue;
      const Eigen::Vector2d centroid = sums.col(k) / weights[k];
      moved = std::max(moved, (centroid - points.col(k)).norm());
      points.col(k) = centroid;
    }
    if (moved <= options.tolerance_m) break;
  }
  return points;
}

Eigen::Matrix2Xd farthestPoints(const Eigen::Ref<const Eigen::Matrix2Xd>& fixed, double width_m,
                                double height_m, int count, int grid) {
  checkRectangle("farthestPoints", width_m, height_m, count, grid);
  TTLAB_CHECK(fixed.allFinite(), "farthestPoints", "fixed points must be finite");
  // Squared distance of every grid point to the nearest fixed or chosen point.
  Eigen::VectorXd d2 = Eigen::VectorXd::Constant(grid * grid, std::numeric_limits<double>::infinity());
  auto update = [&](const Eigen::Vector2d& q) {
    for (int i = 0; i < grid; ++i)
      for (int j = 0; j < grid; ++j)
        d2[i * grid + j] = std::min(d2[i * grid + j],
                                    (gridPoint(width_m, height_m, grid, i, j) - q).squaredNorm());
  };
  for (int k = 0; k < fixed.cols(); ++k) update(fixed.col(k));
  Eigen::Matrix2Xd chosen(2, count);
  for (int c = 0; c < count; ++c) {
    Eigen::Index best = 0;
    d2.maxCoeff(&best);  // the first maximum in index order
    const int i = static_cast<int>(best) / grid, j = static_cast<int>(best) % grid;
    chosen.col(c) = gridPoint(width_m, height_m, grid, i, j);
    update(chosen.col(c));
  }
  return chosen;
}

Eigen::VectorXi farthestFirstOrder(const Eigen::Ref<const Eigen::Matrix2Xd>& points, int first) {
  const int n = static_cast<int>(points.cols());
  TTLAB_CHECK(first >= 0 && first < n, "farthestFirstOrder", "first is ", first, ", expected in [0, ",
              n, ")");
  Eigen::VectorXi order(n);
  Eigen::VectorXd d2 = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  std::vector<char> taken(n, 0);
  int next = first;
  for (int c = 0; c < n; ++c) {
    order[c] = next;
    taken[next] = 1;
    int best = -1;
    for (int k = 0; k < n; ++k) {
      if (taken[k]) continue;
      d2[k] = std::min(d2[k], (points.col(k) - points.col(next)).squaredNorm());
      if (best < 0 || d2[k] > d2[best]) best = k;
    }
    next = best;
  }
  return order;
}

}  // namespace ttlab
