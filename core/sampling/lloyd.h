// Point patterns on a rectangle for generalization experiments (thesis section 2.4.2, fig. 2.9):
// Lloyd's algorithm for points that cover the rectangle evenly, and greedy farthest points for
// points far from a given set.
//
// Lloyd's algorithm (Lloyd 1982, "Least squares quantization in PCM"): start from `count` points
// drawn uniformly in the rectangle, then repeat — assign every sample of a fine grid (the uniform
// density, grid x grid cell centres) to its nearest point, move each point to the centroid of its
// samples — until no point moves more than `tolerance_m` or `max_iterations` is reached. The
// result is a centroidal Voronoi tessellation of the discretised rectangle; deterministic given
// the rng.
//
// Units: metres; points are columns (x, y) in the rectangle's frame, origin at a corner,
// x in [0, width_m], y in [0, height_m].
#pragma once

#include <Eigen/Core>
#include <random>

namespace ttlab {

struct LloydOptions {
  int grid = 200;            // samples per side of the rectangle
  int max_iterations = 500;
  double tolerance_m = 1e-7;
};

// Throws std::invalid_argument for a non-positive size, count < 1 or grid < 2.
Eigen::Matrix2Xd lloydRectangle(double width_m, double height_m, int count, std::mt19937_64& rng,
                                const LloydOptions& options = {});

// `count` points of the grid (grid x grid cell centres of the rectangle) chosen one at a time,
// each the grid point farthest from `fixed` and the points chosen before it (ties: the first in
// row-major grid order), so they are far from `fixed` and spread among themselves.
Eigen::Matrix2Xd farthestPoints(const Eigen::Ref<const Eigen::Matrix2Xd>& fixed, double width_m,
                                double height_m, int count, int grid = 200);

// Indices of `points` in farthest-first order: `first`, then each time the point farthest from
// those already taken (ties: the lowest index).
Eigen::VectorXi farthestFirstOrder(const Eigen::Ref<const Eigen::Matrix2Xd>& points, int first);

}  // namespace ttlab
