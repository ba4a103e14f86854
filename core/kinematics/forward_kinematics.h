// Forward-kinematics interface used by the task-space ProMP operators (thesis section 2.3.2):
// the world position p_W of one task point (e.g. the racket centre) and its Jacobian
// J_W = d p_W / d q for joint positions q, and the pose X_WT of the task frame T attached there
// (the policy's keep-out check places the racket's geometry with it). Units: metres, radians.
// Implementations must be thread-compatible (const calls from many threads) and must not
// allocate in positionJacobian, which runs inside the conditioning hot path.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ttlab {

class ForwardKinematics {
 public:
  virtual ~ForwardKinematics() = default;

  // Number of joints (entries of q).
  virtual int dofs() const = 0;

  // q: joint positions (dim dofs()); p_W: task point in world W; J_W: 3 x dofs().
  virtual void positionJacobian(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Vector3d& p_W,
                                Eigen::Ref<Eigen::Matrix3Xd> J_W) const = 0;

  // X_WT for joint positions q (dim dofs()); its translation is positionJacobian's p_W.
  virtual Eigen::Isometry3d taskPose(const Eigen::Ref<const Eigen::VectorXd>& q) const = 0;
};

}  // namespace ttlab
