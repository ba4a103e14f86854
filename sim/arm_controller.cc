#include "sim/arm_controller.h"

#include <algorithm>
#include <cstring>

#include "core/check.h"

namespace ttlab::sim {

ArmController::ArmController(const World& world, int arm, const ArmGains& gains)
    : ArmController(world.model(), world.arm(arm), gains) {
  arm_ = arm;
}

ArmController::ArmController(const mjModel* model, const ArmIds& ids, const ArmGains& gains)
    : arm_(0), ids_(ids), gains_(gains) {
  TTLAB_CHECK((gains.kp.array() >= 0.0).all() && (gains.kd.array() >= 0.0).all(), "ArmController",
              "gains must be >= 0");
  inverse_model_ = mj_copyModel(nullptr, model);
  inverse_model_->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_CONSTRAINT;
  inverse_ = mj_makeData(inverse_model_);
}

ArmController::~ArmController() {
  mj_deleteData(inverse_);
  mj_deleteModel(inverse_model_);
}

ControlOutput ArmController::update(World& world, const DesiredJoints& desired) {
  return update(world.model(), world.data(), desired);
}

ControlOutput ArmController::update(const mjModel* m, mjData* d, const DesiredJoints& desired) {
  TTLAB_CHECK(desired.q_rad.allFinite() && desired.qd_radps.allFinite() &&
                  desired.qdd_radps2.allFinite(),
              "ArmController::update", "desired state is not finite");
  const ArmIds& ids = ids_;
  std::memcpy(inverse_->qpos, d->qpos, sizeof(mjtNum) * m->nq);
  std::memcpy(inverse_->qvel, d->qvel, sizeof(mjtNum) * m->nv);
  std::fill(inverse_->qacc, inverse_->qacc + m->nv, 0.0);
  for (int j = 0; j < kArmDofs; ++j) {
    inverse_->qpos[ids.qpos_adr[j]] = desired.q_rad[j];
    inverse_->qvel[ids.dof_adr[j]] = desired.qd_radps[j];
    inverse_->qacc[ids.dof_adr[j]] = desired.qdd_radps2[j];
  }
  mj_inverse(inverse_model_, inverse_);
  ControlOutput out;
  for (int j = 0; j < kArmDofs; ++j) {
    const double q = d->qpos[ids.qpos_adr[j]];
    const double qd = d->qvel[ids.dof_adr[j]];
    out.tau_requested_nm[j] = inverse_->qfrc_inverse[ids.dof_adr[j]] +
                              gains_.kp[j] * (desired.q_rad[j] - q) +
                              gains_.kd[j] * (desired.qd_radps[j] - qd);
    const double limit = ids.torque_limit_nm[j];
    out.tau_nm[j] = std::clamp(out.tau_requested_nm[j], -limit, limit);
    out.clipped = out.clipped || std::abs(out.tau_requested_nm[j]) > limit;
    d->ctrl[ids.actuator[j]] = out.tau_nm[j];
  }
  return out;
}

}  // namespace ttlab::sim
