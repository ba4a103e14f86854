#include "sim/coffee_world.h"

#include <array>
#include <stdexcept>

#include "core/check.h"

namespace ttlab::sim {
namespace {

// Bean grid in the spoon frame S (m): 2 along the handle, 4 across, just above the floor (x = 0).
constexpr std::array<double, 2> kBeanGridZ{0.183, 0.197};
constexpr std::array<double, 4> kBeanGridY{-0.018, -0.006, 0.006, 0.018};
constexpr double kBeanStartX = 0.0045;
constexpr double kBeanJitter = 0.002;

Eigen::Isometry3d poseFrom(const mjtNum* pos, const mjtNum* mat) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pos[0], pos[1], pos[2]);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = mat[3 * r + c];
  return X;
}

bool below(const mjModel* m, int body, int ancestor) {
  for (int b = body; b > 0; b = m->body_parentid[b]) {
    if (b == ancestor) return true;
  }
  return false;
}

}  // namespace

CoffeeWorld::CoffeeWorld(const CoffeeWorldConfig& config) {
  constexpr const char* kWhere = "CoffeeWorld";
  TTLAB_CHECK(config.timestep_s > 0.0 && config.timestep_s <= 0.002, kWhere, "timestep_s is ",
              config.timestep_s, ", expected in (0, 0.002] (the beans' contacts)");
  const std::string path = config.models_dir + "/" + config.scene_file;
  char error[1024] = "";
  model_ = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (!model_) throw std::runtime_error("CoffeeWorld: cannot load " + path + ": " + error);
  data_ = mj_makeData(model_);
  model_->opt.timestep = config.timestep_s;

  for (int j = 0; j < kArmDofs; ++j) {
    const std::string n = std::to_string(j + 1);
    arm_.joint[j] = id(mjOBJ_JOINT, "a_j" + n);
    arm_.qpos_adr[j] = model_->jnt_qposadr[arm_.joint[j]];
    arm_.dof_adr[j] = model_->jnt_dofadr[arm_.joint[j]];
    arm_.actuator[j] = id(mjOBJ_ACTUATOR, "a_m" + n);
    arm_.q_min_rad[j] = model_->jnt_range[2 * arm_.joint[j]];
    arm_.q_max_rad[j] = model_->jnt_range[2 * arm_.joint[j] + 1];
    arm_.torque_limit_nm[j] = model_->actuator_ctrlrange[2 * arm_.actuator[j] + 1];
  }
  arm_.base_body = id(mjOBJ_BODY, "a_base");
  arm_.flange_site = id(mjOBJ_SITE, "a_flange");
  racket_body_ = id(mjOBJ_BODY, "a_racket");
  arm_.racket_body = racket_body_;
  spoon_body_ = id(mjOBJ_BODY, "spoon");
  const int spoon_joint = id(mjOBJ_JOINT, "spoon_free");
  spoon_qpos_ = model_->jnt_qposadr[spoon_joint];
  spoon_dof_ = model_->jnt_dofadr[spoon_joint];
  lip_site_ = id(mjOBJ_SITE, "spoon_lip");
  bowl_site_ = id(mjOBJ_SITE, "spoon_bowl");
  spoon_floor_geom_ = id(mjOBJ_GEOM, "spoon_floor");
  machine_body_ = id(mjOBJ_BODY, "machine");
  machine_mocap_ = model_->body_mocapid[machine_body_];
  grinder_mocap_ = model_->body_mocapid[id(mjOBJ_BODY, "grinder")];
  machine_ball_geom_ = id(mjOBJ_GEOM, "machine_ball");
  chamber_floor_geom_ = id(mjOBJ_GEOM, "chamber_floor");
  opening_site_ = id(mjOBJ_SITE, "chamber_opening");
  const int wall = id(mjOBJ_GEOM, "chamber_wall0");  // the wall piece on the +x axis
  chamber_inner_radius_m_ = model_->geom_pos[3 * wall] - model_->geom_size[3 * wall];
  for (int i = 0;; ++i) {
    const std::string name = "bean" + std::to_string(i);
    if (mj_name2id(model_, mjOBJ_BODY, name.c_str()) < 0) break;
    const int joint = id(mjOBJ_JOINT, name + "_free");
    bean_qpos_.push_back(model_->jnt_qposadr[joint]);
    bean_dof_.push_back(model_->jnt_dofadr[joint]);
    bean_geom_.push_back(id(mjOBJ_GEOM, name + "_geom"));
  }
  std::vector<int> bean_bodies;
  for (int i = 0; i < numBeans(); ++i) {
    bean_bodies.push_back(id(mjOBJ_BODY, "bean" + std::to_string(i)));
  }
  if (mj_name2id(model_, mjOBJ_BODY, "grounds0") >= 0) {
    grinder_ = std::make_unique<CoffeeGrinder>(model_, bean_bodies, config.grinder);
  }
  TTLAB_CHECK(!bean_qpos_.empty(), kWhere, "no bodies bean0, bean1, ... in ", path);
  TTLAB_CHECK(numBeans() <= static_cast<int>(kBeanGridZ.size() * kBeanGridY.size()), kWhere,
              numBeans(), " beans do not fit the scoop's start grid");

  const int table = id(mjOBJ_BODY, "coffee_table");
  const int grinder = id(mjOBJ_BODY, "grinder");
  arm_geom_.assign(model_->ngeom, 0);
  obstacle_geom_.assign(model_->ngeom, 0);
  for (int g = 0; g < model_->ngeom; ++g) {
    const int b = model_->geom_bodyid[g];
    if (model_->geom_contype[g] == 0 && model_->geom_conaffinity[g] == 0) {
      // The racket's blade discs would show where the scoop is: hide them.
      if (b == racket_body_ && model_->geom_type[g] == mjGEOM_CYLINDER) model_->geom_rgba[4 * g + 3] = 0;
      continue;
    }
    if (below(model_, b, arm_.base_body) || b == spoon_body_) {
      arm_geom_[g] = 1;
      arm_.collision_geoms.push_back(g);
    }
    if (b == 0 || b == table || b == grinder || b == machine_body_) obstacle_geom_[g] = 1;
  }
}

CoffeeWorld::~CoffeeWorld() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

int CoffeeWorld::id(mjtObj type, const std::string& name) const {
  const int i = mj_name2id(model_, type, name.c_str());
  if (i < 0) throw std::runtime_error("CoffeeWorld: the model has no " + name);
  return i;
}

void CoffeeWorld::reset(const ArmVector& q_rad, const Eigen::Vector3d& p_WMachine,
                        const Eigen::Vector3d& p_WGrinder, std::mt19937_64& rng) {
  TTLAB_CHECK(q_rad.allFinite() && (q_rad.array() >= arm_.q_min_rad.array()).all() &&
                  (q_rad.array() <= arm_.q_max_rad.array()).all(),
              "CoffeeWorld::reset", "q_rad = ", q_rad.transpose(), " is outside the joint limits");
  TTLAB_CHECK(p_WMachine.allFinite() && p_WGrinder.allFinite(), "CoffeeWorld::reset",
              "object positions must be finite");
  mj_resetData(model_, data_);
  for (int j = 0; j < kArmDofs; ++j) data_->qpos[arm_.qpos_adr[j]] = q_rad[j];
  for (int k = 0; k < 3; ++k) {
    data_->mocap_pos[3 * machine_mocap_ + k] = p_WMachine[k];
    data_->mocap_pos[3 * grinder_mocap_ + k] = p_WGrinder[k];
  }
  mj_kinematics(model_, data_);
  // The spoon where the weld holds it: its frame on the racket frame.
  const Eigen::Isometry3d X_WS =
      poseFrom(data_->xpos + 3 * racket_body_, data_->xmat + 9 * racket_body_);
  const Eigen::Quaterniond q_WS(X_WS.linear());
  for (int k = 0; k < 3; ++k) data_->qpos[spoon_qpos_ + k] = X_WS.translation()[k];
  data_->qpos[spoon_qpos_ + 3] = q_WS.w();
  data_->qpos[spoon_qpos_ + 4] = q_WS.x();
  data_->qpos[spoon_qpos_ + 5] = q_WS.y();
  data_->qpos[spoon_qpos_ + 6] = q_WS.z();
  std::uniform_real_distribution<double> jitter(-kBeanJitter, kBeanJitter);
  for (int i = 0; i < numBeans(); ++i) {
    const Eigen::Vector3d p_S(kBeanStartX, kBeanGridY[i % 4] + jitter(rng),
                              kBeanGridZ[i / 4] + jitter(rng));
    const Eigen::Vector3d p_W = X_WS * p_S;
    for (int k = 0; k < 3; ++k) data_->qpos[bean_qpos_[i] + k] = p_W[k];
    // Bean axis (its capsule's z) along the handle.
    data_->qpos[bean_qpos_[i] + 3] = q_WS.w();
    data_->qpos[bean_qpos_[i] + 4] = q_WS.x();
    data_->qpos[bean_qpos_[i] + 5] = q_WS.y();
    data_->qpos[bean_qpos_[i] + 6] = q_WS.z();
  }
  if (grinder_) grinder_->reset(data_);
  mj_forward(model_, data_);
}

void CoffeeWorld::step() {
  if (grinder_) grinder_->beforeStep(data_);
  mj_step(model_, data_);
}

ArmVector CoffeeWorld::armQ() const {
  ArmVector q;
  for (int j = 0; j < kArmDofs; ++j) q[j] = data_->qpos[arm_.qpos_adr[j]];
  return q;
}

ArmVector CoffeeWorld::armQd() const {
  ArmVector qd;
  for (int j = 0; j < kArmDofs; ++j) qd[j] = data_->qvel[arm_.dof_adr[j]];
  return qd;
}

Eigen::Isometry3d CoffeeWorld::spoonPose() const {
  return poseFrom(data_->xpos + 3 * spoon_body_, data_->xmat + 9 * spoon_body_);
}

Eigen::Vector3d CoffeeWorld::lipPosition() const {
  return Eigen::Map<const Eigen::Vector3d>(data_->site_xpos + 3 * lip_site_);
}

Eigen::Vector3d CoffeeWorld::lipInFlange() const {
  return Eigen::Map<const Eigen::Vector3d>(model_->site_pos + 3 * lip_site_);
}

Eigen::Vector3d CoffeeWorld::bowlInFlange() const {
  return Eigen::Map<const Eigen::Vector3d>(model_->site_pos + 3 * bowl_site_);
}

Eigen::Isometry3d CoffeeWorld::basePose() const {
  return poseFrom(data_->xpos + 3 * arm_.base_body, data_->xmat + 9 * arm_.base_body);
}

Eigen::Vector3d CoffeeWorld::beanPosition(int i) const {
  TTLAB_CHECK(i >= 0 && i < numBeans(), "CoffeeWorld::beanPosition", "bean ", i, " of ",
              numBeans());
  return Eigen::Map<const Eigen::Vector3d>(data_->qpos + bean_qpos_[i]);
}

Eigen::Vector3d CoffeeWorld::machineOrigin() const {
  return Eigen::Map<const Eigen::Vector3d>(data_->mocap_pos + 3 * machine_mocap_);
}

Eigen::Vector3d CoffeeWorld::machineBallOffset() const {
  return Eigen::Map<const Eigen::Vector3d>(model_->geom_pos + 3 * machine_ball_geom_);
}

Eigen::Vector3d CoffeeWorld::machineBallPosition() const {
  return machineOrigin() + machineBallOffset();
}

Eigen::Vector3d CoffeeWorld::chamberOpening() const {
  return machineOrigin() + Eigen::Map<const Eigen::Vector3d>(model_->site_pos + 3 * opening_site_);
}

double CoffeeWorld::chamberFloorHeight() const {
  const int g = chamber_floor_geom_;
  return machineOrigin().z() + model_->geom_pos[3 * g + 2] + model_->geom_size[3 * g + 2];
}

BeanPlace CoffeeWorld::beanPlace(int i) const { return placeOf(beanPosition(i)); }

BeanPlace CoffeeWorld::placeOf(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d axis = chamberOpening();
  const double r = (p - axis).head<2>().norm();
  if (r < chamber_inner_radius_m_ && p.z() > chamberFloorHeight() && p.z() < axis.z()) {
    return BeanPlace::kChamber;
  }
  const Eigen::Vector3d p_S = spoonPose().inverse() * p;
  const int g = spoon_floor_geom_;
  const double* size = model_->geom_size + 3 * g;
  const double* pos = model_->geom_pos + 3 * g;
  if (p_S.x() > pos[0] - size[0] && p_S.x() < 0.03 && std::abs(p_S.y()) <= size[1] &&
      std::abs(p_S.z() - pos[2]) <= size[2]) {
    return BeanPlace::kSpoon;
  }
  return BeanPlace::kSpilled;
}

int CoffeeWorld::beansInChamber() const {
  int n = 0;
  for (int i = 0; i < numBeans(); ++i) n += beanPlace(i) == BeanPlace::kChamber;
  return n;
}

bool CoffeeWorld::isObstacle(int geom) const { return obstacle_geom_[geom] != 0; }

bool CoffeeWorld::armTouchesObstacle() const {
  for (int c = 0; c < data_->ncon; ++c) {
    const mjContact& con = data_->contact[c];
    if (con.dist > 0.0) continue;  // within the margin, not touching
    if ((arm_geom_[con.geom1] && isObstacle(con.geom2)) ||
        (arm_geom_[con.geom2] && isObstacle(con.geom1))) {
      return true;
    }
  }
  return false;
}

int CoffeeWorld::warningCount() const { return mujocoWarningCount(*data_); }

}  // namespace ttlab::sim
