// Per-axis affine map between positions in metres (world frame W) and the normalised units the
// learned forecasters work in: u = (p - offset_m) ./ scale_m. Invariant: scale_m > 0 per axis.
#pragma once

#include <Eigen/Core>

namespace ttlab {

struct PositionScaling {
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d scale_m = Eigen::Vector3d::Ones();

  Eigen::Vector3d toNet(const Eigen::Vector3d& p_m) const {
    return (p_m - offset_m).cwiseQuotient(scale_m);
  }
  Eigen::Vector3d toMetres(const Eigen::Vector3d& u) const {
    return u.cwiseProduct(scale_m) + offset_m;
  }
};

}  // namespace ttlab
