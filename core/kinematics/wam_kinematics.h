// Kinematics of the 7-DoF Barrett WAM from the standard Denavit-Hartenberg table published with
// libbarrett (wam7 configuration), in pure Eigen.
//
// Frames: B = DH frame 0, the WAM base (z up along the first joint axis, at the shoulder
// height where joints 1 and 2 intersect). DH frame i (i = 1..7) is attached to link i; joint i
// rotates about z_{i-1}. Frame 7 is the tool plate. T is the task point frame (racket centre or
// end-effector), rigidly attached to frame 7 by the configurable X_7T. W is the world; X_WB places
// the base in it. Each link transform is standard DH:
//   X_{i-1,i} = Rz(q_i + theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i).
// Table (metres, radians): i: a, alpha, d
//   1: 0,      -pi/2, 0        2: 0,     pi/2, 0       3: 0.045, -pi/2, 0.55
//   4: -0.045,  pi/2, 0        5: 0,    -pi/2, 0.30    6: 0,      pi/2, 0
//   7: 0,       0,    0.0609
// with theta offsets 0 (q = 0 is the arm pointing straight up). alpha_7 only orients frame 7,
// never moves the origin of frame 7; X_7T absorbs any tool orientation.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "core/kinematics/forward_kinematics.h"

namespace ttlab {

using Vector7d = Eigen::Matrix<double, 7, 1>;

struct DhLink {
  double a_m;
  double alpha_rad;
  double d_m;
  double theta_offset_rad;
};

struct WamKinematicsConfig {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // base in world
  Eigen::Isometry3d X_7T = Eigen::Isometry3d::Identity();  // task point in tool-plate frame 7
};

class WamKinematics final : public ForwardKinematics {
 public:
  static const std::array<DhLink, 7>& dhTable();

  explicit WamKinematics(const WamKinematicsConfig& config = {});
  const WamKinematicsConfig& config() const { return config_; }

  int dofs() const override { return 7; }

  // X_WT: pose of the task frame T in world for joint positions q (rad).
  Eigen::Isometry3d forward(const Vector7d& q) const;
  // X_W0 .. X_W7: the base and the seven DH link frames in world, then [8] = X_WT.
  std::array<Eigen::Isometry3d, 9> frames(const Vector7d& q) const;
  // p_WT (m) and d p_WT / d q (3 x 7, m/rad).
  Eigen::Vector3d position(const Vector7d& q) const;
  Eigen::Matrix<double, 3, 7> positionJacobian(const Vector7d& q) const;

  // ForwardKinematics: q must have 7 entries, J_W 3 x 7. Allocates nothing.
  void positionJacobian(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Vector3d& p_W,
                        Eigen::Ref<Eigen::Matrix3Xd> J_W) const override;
  // forward(q); q must have 7 entries.
  Eigen::Isometry3d taskPose(const Eigen::Ref<const Eigen::VectorXd>& q) const override;

 private:
  WamKinematicsConfig config_;
};

}  // namespace ttlab
