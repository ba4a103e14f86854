// Joint-space controller of one simulated WAM, as on the real robots (thesis section 1.1):
// inverse dynamics of the desired trajectory plus PD feedback, run at 500 Hz,
//   tau = ID(q_d, qd_d, qdd_d) + Kp (q_d - q) + Kd (qd_d - qd),   clipped at the torque limits.
// ID is MuJoCo's mj_inverse on a private copy of the model with contacts and constraints disabled
// (a robot's inverse-dynamics model knows its links, not what they touch) and a private mjData
// (the desired arm state, everything else copied from the world), so it includes the rotor
// armature, gravity and Coriolis terms, and skips collision detection (most of mj_inverse's cost).
//
// Units: rad, rad/s, rad/s^2, N m; gains N m/rad and N m s/rad. Joint order 1..7.
#pragma once

#include <mujoco/mujoco.h>

#include "sim/world.h"

namespace ttlab::sim {

struct ArmGains {
  // Defaults in the spirit of libbarrett's joint-position gains, scaled to the link inertias:
  // critically damped enough for dt = 2 ms with the model's armature.
  ArmVector kp = (ArmVector() << 900, 1500, 400, 400, 30, 30, 6).finished();
  ArmVector kd = (ArmVector() << 30, 40, 10, 10, 0.6, 0.6, 0.06).finished();
};

struct DesiredJoints {
  ArmVector q_rad = ArmVector::Zero();
  ArmVector qd_radps = ArmVector::Zero();
  ArmVector qdd_radps2 = ArmVector::Zero();
};

struct ControlOutput {
  ArmVector tau_nm = ArmVector::Zero();            // clipped, as applied
  ArmVector tau_requested_nm = ArmVector::Zero();  // before clipping
  bool clipped = false;                            // some |tau_requested| exceeded its limit
};

class ArmController {
 public:
  ArmController(const World& world, int arm, const ArmGains& gains = {});
  // The same controller for a WAM in another scene (sim/coffee_world.h), given its ids in `model`.
  ArmController(const mjModel* model, const ArmIds& ids, const ArmGains& gains = {});
  ~ArmController();
  ArmController(const ArmController&) = delete;
  ArmController& operator=(const ArmController&) = delete;

  // Computes the torque for the world's current measured state and writes it to the arm's
  // actuators. Allocates nothing.
  ControlOutput update(World& world, const DesiredJoints& desired);
  // For the second constructor: `model` is the one it was built from, `data` its state.
  ControlOutput update(const mjModel* model, mjData* data, const DesiredJoints& desired);
  int arm() const { return arm_; }

 private:
  int arm_;
  ArmIds ids_;
  ArmGains gains_;
  mjModel* inverse_model_ = nullptr;
  mjData* inverse_ = nullptr;
};

}  // namespace ttlab::sim
