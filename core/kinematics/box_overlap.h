// Overlap of a box in any orientation with an axis-aligned box, by the separating-axis theorem:
// two convex boxes are disjoint iff their projections onto one of 15 axes (the 3 + 3 face normals
// and their 9 cross products) are disjoint. Used to keep a planned stroke's racket out of the
// table and the net before it is executed (policies/promp_policy.h).
//
// Units: metres. Frames: both boxes in the same frame (W in the policy); an OrientedBox's pose
// X_FB places its centre and axes in the frame F it is given in. Touching boxes overlap.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ttlab {

struct OrientedBox {
  Eigen::Isometry3d X_FB = Eigen::Isometry3d::Identity();  // centre and axes in frame F
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Zero();  // along the box's own axes, >= 0
};

// True if `box` and `aligned` share a point. `aligned` must not be empty.
bool boxesOverlap(const OrientedBox& box, const Eigen::AlignedBox3d& aligned);

// `box` with every half extent grown by margin_m (>= 0): a conservative stand-in for the set of
// points within margin_m of it.
OrientedBox inflated(OrientedBox box, double margin_m);

}  // namespace ttlab
