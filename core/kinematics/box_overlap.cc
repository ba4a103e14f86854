#include "core/kinematics/box_overlap.h"

#include <cmath>

namespace ttlab {

bool boxesOverlap(const OrientedBox& box, const Eigen::AlignedBox3d& aligned) {
  const Eigen::Vector3d a = 0.5 * aligned.sizes();  // the aligned box's half extents
  const Eigen::Vector3d& b = box.half_extents_m;
  const Eigen::Matrix3d R = box.X_FB.linear();       // column j: the box's axis j in F
  const Eigen::Vector3d t = box.X_FB.translation() - aligned.center();
  // Near-parallel axes make a cross product nearly zero; the epsilon keeps such an axis from
  // separating boxes that touch (the usual guard, e.g. Ericson, Real-Time Collision Detection 4.4).
  const Eigen::Matrix3d absR = R.cwiseAbs().array() + 1e-12;
  for (int i = 0; i < 3; ++i) {  // the aligned box's face normals
    if (std::abs(t(i)) > a(i) + absR.row(i).dot(b)) return false;
  }
  for (int j = 0; j < 3; ++j) {  // the box's face normals
    if (std::abs(R.col(j).dot(t)) > absR.col(j).dot(a) + b(j)) return false;
  }
  for (int i = 0; i < 3; ++i) {  // e_i x R_j
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = a(i1) * absR(i2, j) + a(i2) * absR(i1, j);
      const double rb = b(j1) * absR(i, j2) + b(j2) * absR(i, j1);
      if (std::abs(t(i2) * R(i1, j) - t(i1) * R(i2, j)) > ra + rb) return false;
    }
  }
  return true;
}

OrientedBox inflated(OrientedBox box, double margin_m) {
  box.half_extents_m.array() += margin_m;
  return box;
}

}  // namespace ttlab
