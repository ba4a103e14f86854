#include "core/kinematics/box_overlap.h"

#include <gtest/gtest.h>

#include <random>

namespace ttlab {
namespace {

const Eigen::AlignedBox3d kTable(Eigen::Vector3d(-0.7625, -1.37, 0.735),
                                 Eigen::Vector3d(0.7625, 1.37, 0.76));

OrientedBox blade(const Eigen::Vector3d& centre, const Eigen::Matrix3d& R) {
  OrientedBox b;
  b.X_FB.linear() = R;
  b.X_FB.translation() = centre;
  b.half_extents_m = Eigen::Vector3d(0.0674, 0.0674, 0.005);
  return b;
}

TEST(BoxOverlapTest, AxisAlignedCases) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  EXPECT_TRUE(boxesOverlap(blade({0.0, 0.0, 0.76}, I), kTable));          // resting on it
  EXPECT_TRUE(boxesOverlap(blade({0.0, 0.0, 0.7649}, I), kTable));         // 0.1 mm into it
  EXPECT_FALSE(boxesOverlap(blade({0.0, 0.0, 0.7651}, I), kTable));        // 0.1 mm above
  EXPECT_FALSE(boxesOverlap(blade({0.0, -1.4375, 0.75}, I), kTable));      // beyond the end line
  EXPECT_TRUE(boxesOverlap(blade({0.0, -1.4373, 0.75}, I), kTable));
}

// The blade as it was when a 5.7 m/s stroke clipped the table's end face before the hit
// (development seed 7777): centre 4 cm beyond the end line and 5 cm above the surface, handle up,
// face normal (0.06, -0.89, -0.45). Its lower corner reaches over the end face; 2 cm further back
// or 3 cm higher it does not.
TEST(BoxOverlapTest, BladeAtTheEndLine) {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0.12, -0.45, 0.89).normalized();  // towards the handle
  const Eigen::Vector3d y(-0.99, -0.11, 0.08);
  R.col(1) = (y - y.dot(R.col(0)) * R.col(0)).normalized();
  R.col(2) = R.col(0).cross(R.col(1));
  // The logged axes were rounded to 2 decimals: the rebuilt normal agrees to within 1%.
  ASSERT_GT(R.col(2).dot(Eigen::Vector3d(0.06, -0.89, -0.45).normalized()), 0.99);
  EXPECT_TRUE(boxesOverlap(blade({-0.062, -1.405, 0.808}, R), kTable));
  EXPECT_FALSE(boxesOverlap(blade({-0.062, -1.425, 0.808}, R), kTable));
  EXPECT_FALSE(boxesOverlap(blade({-0.062, -1.405, 0.838}, R), kTable));
}

// Boxes whose only separating axis is a cross product of edges: two edges crossing at right
// angles above a corner of the aligned box, 1 mm apart. The face-normal tests alone would call
// them overlapping.
TEST(BoxOverlapTest, EdgeEdgeSeparation) {
  const Eigen::AlignedBox3d cube(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1));
  OrientedBox b;
  b.half_extents_m = Eigen::Vector3d(1.0, 1.0, 1.0);
  // Rotate so that one edge of b points along x + y ... diagonal, approaching the cube's top edge.
  b.X_FB.linear() = (Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitX()) *
                     Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()))
                        .toRotationMatrix();
  // Along the direction (0, 1, 1)/sqrt 2 (the cube's edge x = const, y = z = 1 faces it), b's
  // nearest edge lies sqrt(2) from its centre, the cube's sqrt(2) from its own.
  const Eigen::Vector3d n = Eigen::Vector3d(0, 1, 1).normalized();
  b.X_FB.translation() = (2.0 * std::sqrt(2.0) + 0.001) * n;
  EXPECT_FALSE(boxesOverlap(b, cube));
  b.X_FB.translation() = (2.0 * std::sqrt(2.0) - 0.001) * n;
  EXPECT_TRUE(boxesOverlap(b, cube));
}

// Against a brute-force check on random boxes: a point of the oriented box (dense grid over its
// volume) inside the aligned box proves overlap, so the SAT must never answer "disjoint" then;
// and boxes the SAT calls overlapping must come close on the grid (within its spacing), else the
// SAT answers "overlap" for boxes that are apart.
TEST(BoxOverlapTest, AgreesWithPointSampling) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0), h(0.05, 0.6);
  const Eigen::AlignedBox3d cube(Eigen::Vector3d(-0.5, -0.3, -0.2), Eigen::Vector3d(0.5, 0.3, 0.2));
  int overlaps = 0, disjoint = 0;
  constexpr int kGrid = 24;
  for (int trial = 0; trial < 400; ++trial) {
    OrientedBox b;
    b.X_FB.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    b.X_FB.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
    b.half_extents_m = Eigen::Vector3d(h(rng), h(rng), h(rng));
    double nearest = 1e9;
    bool inside = false;
    for (int i = 0; i <= kGrid; ++i) {
      for (int j = 0; j <= kGrid; ++j) {
        for (int k = 0; k <= kGrid; ++k) {
          const Eigen::Vector3d s =
              (2.0 * Eigen::Vector3d(i, j, k) / kGrid - Eigen::Vector3d::Ones()).cwiseProduct(b.half_extents_m);
          const Eigen::Vector3d p = b.X_FB * s;
          inside = inside || cube.contains(p);
          nearest = std::min(nearest, cube.exteriorDistance(p));
        }
      }
    }
    const bool sat = boxesOverlap(b, cube);
    const double spacing = 2.0 * b.half_extents_m.norm() / kGrid;
    if (inside) EXPECT_TRUE(sat) << "trial " << trial;
    if (sat) EXPECT_LE(nearest, spacing) << "trial " << trial;  // tolerance: one grid cell
    (sat ? overlaps : disjoint) += 1;
  }
  EXPECT_GT(overlaps, 50);  // both answers exercised
  EXPECT_GT(disjoint, 50);
}

TEST(BoxOverlapTest, InflatedGrowsEveryAxis) {
  const OrientedBox b = inflated(blade({0, 0, 0}, Eigen::Matrix3d::Identity()), 0.02);
  EXPECT_DOUBLE_EQ(b.half_extents_m.x(), 0.0874);
  EXPECT_DOUBLE_EQ(b.half_extents_m.z(), 0.025);
}

}  // namespace
}  // namespace ttlab
