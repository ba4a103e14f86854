#include "sim/world.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>

#include "core/check.h"

namespace ttlab::sim {

std::string defaultModelsDir() { return TTLAB_MODELS_DIR; }
namespace {

constexpr const char* kArmPrefix[2] = {"a_", "b_"};

// mjVFS holds 2000 file slots of 1000-character names: far too large for the stack.
struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

Eigen::Isometry3d poseFrom(const mjtNum* pos, const mjtNum* mat) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pos[0], pos[1], pos[2]);
  X.linear() = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(mat);
  return X;
}

Eigen::Matrix3d ballRotation(const mjtNum* quat) {
  return Eigen::Quaterniond(quat[0], quat[1], quat[2], quat[3]).normalized().toRotationMatrix();
}

// The scene with the config's cameras.xml (if any) in a virtual file system beside it.
mjModel* loadScene(const WorldConfig& config) {
  constexpr const char* kWhere = "World";
  const std::string scene = config.models_dir + "/scene.xml";
  std::unique_ptr<mjVFS, VfsDeleter> vfs;
  if (!config.cameras_mjcf.empty()) {
    vfs.reset(new mjVFS);
    mj_defaultVFS(vfs.get());
    const int size = static_cast<int>(config.cameras_mjcf.size());
    TTLAB_CHECK(mj_makeEmptyFileVFS(vfs.get(), "cameras.xml", size) == 0, kWhere,
                "could not add cameras.xml to the virtual file system");
    const int index = mj_findFileVFS(vfs.get(), "cameras.xml");
    std::memcpy(vfs->filedata[index], config.cameras_mjcf.data(), config.cameras_mjcf.size());
  }
  char error[1024] = "";
  mjModel* model = mj_loadXML(scene.c_str(), vfs.get(), error, sizeof(error));
  if (!model) throw std::runtime_error("World: cannot load " + scene + ": " + error);
  return model;
}

}  // namespace

World::World(const WorldConfig& config) : config_(config) {
  constexpr const char* kWhere = "World";
  TTLAB_CHECK(config.timestep_s > 0.0 && config.timestep_s <= 0.005, kWhere, "timestep_s is ",
              config.timestep_s, ", expected in (0, 0.005]");
  TTLAB_CHECK(config.max_relative_speed_mps > 0.0, kWhere, "max_relative_speed_mps is ",
              config.max_relative_speed_mps, ", expected > 0");
  config.ball.validate(kWhere);
  model_ = loadScene(config);
  data_ = mj_makeData(model_);

  model_->opt.timestep = config.timestep_s;
  ball_ = config.ball;
  // Without aerodynamics the ball flies in vacuum, also in the impact propagation below.
  if (!config.aerodynamics) ball_.air_density_kg_m3 = 0.0;
  ball_.gravity_W = Eigen::Vector3d(model_->opt.gravity[0], model_->opt.gravity[1],
                                    model_->opt.gravity[2]);

  ball_body_ = id(mjOBJ_BODY, "ball");
  ball_geom_ = id(mjOBJ_GEOM, "ball_geom");
  const int ball_joint = id(mjOBJ_JOINT, "ball_free");
  ball_qpos_ = model_->jnt_qposadr[ball_joint];
  ball_dof_ = model_->jnt_dofadr[ball_joint];
  table_geom_ = id(mjOBJ_GEOM, "table_top");
  net_geom_ = id(mjOBJ_GEOM, "net");
  floor_geom_ = id(mjOBJ_GEOM, "floor");
  gun_body_ = id(mjOBJ_BODY, "gun");
  gun_mocap_ = model_->body_mocapid[gun_body_];
  home_key_ = id(mjOBJ_KEY, "home");

  // Ball mass and radius come from the model, so the impulse model and MuJoCo agree.
  ball_.mass_kg = model_->body_mass[ball_body_];
  ball_.radius_m = model_->geom_size[3 * ball_geom_];
  ball_.inertia_factor = model_->body_inertia[3 * ball_body_] / (ball_.mass_kg * ball_.radius_m * ball_.radius_m);
  const double margin = 1.2 * config.max_relative_speed_mps * config.timestep_s;
  model_->geom_margin[ball_geom_] = margin;
  model_->geom_gap[ball_geom_] = margin;

  for (int a = 0; a < 2; ++a) arms_[a] = findArm(kArmPrefix[a]);
  step_events_.reserve(4);
  resetHome();
  table_height_m_ = data_->geom_xpos[3 * table_geom_ + 2] + model_->geom_size[3 * table_geom_ + 2];
}

ArmIds World::findArm(const std::string& p) const {
  ArmIds ids;
  for (int j = 0; j < kArmDofs; ++j) {
    const std::string n = std::to_string(j + 1);
    ids.joint[j] = id(mjOBJ_JOINT, p + "j" + n);
    ids.qpos_adr[j] = model_->jnt_qposadr[ids.joint[j]];
    ids.dof_adr[j] = model_->jnt_dofadr[ids.joint[j]];
    ids.actuator[j] = id(mjOBJ_ACTUATOR, p + "m" + n);
    ids.q_min_rad[j] = model_->jnt_range[2 * ids.joint[j]];
    ids.q_max_rad[j] = model_->jnt_range[2 * ids.joint[j] + 1];
    ids.torque_limit_nm[j] = model_->actuator_ctrlrange[2 * ids.actuator[j] + 1];
  }
  ids.base_body = id(mjOBJ_BODY, p + "base");
  ids.racket_body = id(mjOBJ_BODY, p + "racket");
  ids.racket_face_geom = id(mjOBJ_GEOM, p + "racket_face");
  ids.racket_site = id(mjOBJ_SITE, p + "racket_center");
  ids.flange_site = id(mjOBJ_SITE, p + "flange");
  // Every colliding geom on a body below the base.
  for (int g = 0; g < model_->ngeom; ++g) {
    if (model_->geom_contype[g] == 0 && model_->geom_conaffinity[g] == 0) continue;
    for (int b = model_->geom_bodyid[g]; b > 0; b = model_->body_parentid[b]) {
      if (b == ids.base_body) {
        ids.collision_geoms.push_back(g);
        break;
      }
    }
  }
  return ids;
}

World::~World() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

int World::id(mjtObj type, const std::string& name) const {
  const int i = mj_name2id(model_, type, name.c_str());
  TTLAB_CHECK(i >= 0, "World", "models/scene.xml has no ", mju_type2Str(type), " named '", name, "'");
  return i;
}

const ArmIds& World::arm(int i) const {
  TTLAB_CHECK(i == 0 || i == 1, "World::arm", "arm is ", i, ", expected 0 or 1");
  return arms_[i];
}

void World::resetHome() {
  mj_resetDataKeyframe(model_, data_, home_key_);
  step_events_.clear();
  mj_forward(model_, data_);
  step_start_ball_ = ball();
  step_start_time_ = data_->time;
}

ArmVector World::homeQ(int a) const {
  const ArmIds& ids = arm(a);
  ArmVector q;
  for (int j = 0; j < kArmDofs; ++j) q[j] = model_->key_qpos[home_key_ * model_->nq + ids.qpos_adr[j]];
  return q;
}

void World::forward() { mj_forward(model_, data_); }

BallState World::ball() const {
  BallState s;
  const mjtNum* q = data_->qpos + ball_qpos_;
  const mjtNum* v = data_->qvel + ball_dof_;
  s.p_W = Eigen::Vector3d(q[0], q[1], q[2]);
  s.v_W = Eigen::Vector3d(v[0], v[1], v[2]);
  // A free joint's angular velocity is in the body frame.
  s.w_W = ballRotation(q + 3) * Eigen::Vector3d(v[3], v[4], v[5]);
  return s;
}

void World::setBall(const BallState& s) {
  TTLAB_CHECK(s.p_W.allFinite() && s.v_W.allFinite() && s.w_W.allFinite(), "World::setBall",
              "ball state is not finite");
  writeBall(s);
  // A ball placed by hand starts a new history: ballAt(time()) is this state.
  step_start_ball_ = s;
  step_start_time_ = data_->time;
  step_events_.clear();
}

void World::writeBall(const BallState& s) {
  mjtNum* q = data_->qpos + ball_qpos_;
  mjtNum* v = data_->qvel + ball_dof_;
  for (int i = 0; i < 3; ++i) {
    q[i] = s.p_W[i];
    v[i] = s.v_W[i];
  }
  const Eigen::Vector3d w_B = ballRotation(q + 3).transpose() * s.w_W;
  for (int i = 0; i < 3; ++i) v[3 + i] = w_B[i];
}

ArmVector World::armQ(int a) const {
  const ArmIds& ids = arm(a);
  ArmVector q;
  for (int j = 0; j < kArmDofs; ++j) q[j] = data_->qpos[ids.qpos_adr[j]];
  return q;
}

ArmVector World::armQd(int a) const {
  const ArmIds& ids = arm(a);
  ArmVector qd;
  for (int j = 0; j < kArmDofs; ++j) qd[j] = data_->qvel[ids.dof_adr[j]];
  return qd;
}

void World::setArmState(int a, const ArmVector& q, const ArmVector& qd) {
  const ArmIds& ids = arm(a);
  TTLAB_CHECK(q.allFinite() && qd.allFinite(), "World::setArmState", "arm state is not finite");
  for (int j = 0; j < kArmDofs; ++j) {
    data_->qpos[ids.qpos_adr[j]] = q[j];
    data_->qvel[ids.dof_adr[j]] = qd[j];
  }
}

void World::setArmTorque(int a, const ArmVector& tau) {
  const ArmIds& ids = arm(a);
  TTLAB_CHECK(tau.allFinite(), "World::setArmTorque", "torque is not finite");
  for (int j = 0; j < kArmDofs; ++j) data_->ctrl[ids.actuator[j]] = tau[j];
}

Eigen::Isometry3d World::racketPose(int a) const {
  const int s = arm(a).racket_site;
  return poseFrom(data_->site_xpos + 3 * s, data_->site_xmat + 9 * s);
}

Eigen::Isometry3d World::flangePose(int a) const {
  const int s = arm(a).flange_site;
  return poseFrom(data_->site_xpos + 3 * s, data_->site_xmat + 9 * s);
}

Eigen::Isometry3d World::basePose(int a) const {
  const int b = arm(a).base_body;
  return poseFrom(data_->xpos + 3 * b, data_->xmat + 9 * b);
}

std::vector<OrientedBox> World::racketCollisionBoxes(int a) const {
  const ArmIds& ids = arm(a);
  const Eigen::Isometry3d X_RW = racketPose(a).inverse();
  std::vector<OrientedBox> boxes;
  for (int g : ids.collision_geoms) {
    if (model_->geom_bodyid[g] != ids.racket_body) continue;
    const mjtNum* size = model_->geom_size + 3 * g;
    OrientedBox box;
    box.X_FB = X_RW * poseFrom(data_->geom_xpos + 3 * g, data_->geom_xmat + 9 * g);
    switch (model_->geom_type[g]) {
      case mjGEOM_BOX: box.half_extents_m = Eigen::Vector3d(size[0], size[1], size[2]); break;
      case mjGEOM_CAPSULE: box.half_extents_m = Eigen::Vector3d(size[0], size[0], size[1] + size[0]); break;
      case mjGEOM_SPHERE: box.half_extents_m = Eigen::Vector3d::Constant(size[0]); break;
      default:
        throw std::runtime_error(checkMessage("World::racketCollisionBoxes: racket geom ", g,
                                              " has type ", model_->geom_type[g],
                                              ", expected a box, capsule or sphere"));
    }
    boxes.push_back(box);
  }
  return boxes;
}

std::vector<Eigen::AlignedBox3d> World::tableAndNetBoxes() const {
  std::vector<Eigen::AlignedBox3d> boxes;
  for (int g : {table_geom_, net_geom_}) {
    const Eigen::Isometry3d X_WG = poseFrom(data_->geom_xpos + 3 * g, data_->geom_xmat + 9 * g);
    TTLAB_CHECK(model_->geom_type[g] == mjGEOM_BOX && X_WG.linear().isIdentity(1e-9),
                "World::tableAndNetBoxes", "geom ", g, " is not an axis-aligned box");
    const Eigen::Vector3d half(model_->geom_size[3 * g], model_->geom_size[3 * g + 1],
                               model_->geom_size[3 * g + 2]);
    boxes.emplace_back(X_WG.translation() - half, X_WG.translation() + half);
  }
  return boxes;
}

Eigen::Isometry3d World::flangeToRacket(int a) const {
  // Both sites are fixed to link 7 (the racket body is welded to it), so the relative pose is
  // the same in any configuration; computed from the current kinematics.
  return flangePose(a).inverse() * racketPose(a);
}

void World::setGunPose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  const Eigen::Quaterniond u = q.normalized();
  for (int i = 0; i < 3; ++i) data_->mocap_pos[3 * gun_mocap_ + i] = p[i];
  data_->mocap_quat[4 * gun_mocap_ + 0] = u.w();
  data_->mocap_quat[4 * gun_mocap_ + 1] = u.x();
  data_->mocap_quat[4 * gun_mocap_ + 2] = u.y();
  data_->mocap_quat[4 * gun_mocap_ + 3] = u.z();
}

void World::step() {
  const mjModel* m = model_;
  mjData* d = data_;
  step_events_.clear();
  mj_step1(m, d);

  const BallState s0 = ball();
  step_start_ball_ = s0;
  step_start_time_ = d->time;
  mjtNum* xfrc = d->xfrc_applied + 6 * ball_body_;
  const Eigen::Vector3d f = ball_.mass_kg * (dragAcceleration(ball_, s0.v_W) +
                                             liftAcceleration(ball_, s0.v_W, s0.w_W));
  for (int i = 0; i < 3; ++i) xfrc[i] = f[i];
  const std::optional<Impact> impact =
      config_.impulse_contacts ? earliestImpact(s0) : std::nullopt;
  mj_step2(m, d);
  if (impact) applyImpact(*impact, s0);
}

bool World::impulseSurface(int geom, Surface* surface, int* arm) const {
  *arm = -1;
  if (geom == table_geom_) {
    *surface = Surface::kTable;
  } else if (geom == net_geom_) {
    *surface = Surface::kNet;
  } else if (geom == arms_[0].racket_face_geom || geom == arms_[1].racket_face_geom) {
    *surface = Surface::kRacket;
    *arm = geom == arms_[0].racket_face_geom ? 0 : 1;
  } else {
    return false;
  }
  return true;
}

std::optional<World::Impact> World::earliestImpact(const BallState& s0) const {
  const mjModel* m = model_;
  mjData* d = data_;
  const double dt = m->opt.timestep;
  std::optional<Impact> earliest;
  const Eigen::Vector3d a0 = flightAcceleration(ball_, s0.v_W, s0.w_W);
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    int other = -1;
    double sign = 1.0;  // frame normal points from geom1 to geom2
    if (con.geom2 == ball_geom_) {
      other = con.geom1;
    } else if (con.geom1 == ball_geom_) {
      other = con.geom2;
      sign = -1.0;
    } else {
      continue;
    }
    Surface surface;
    int arm_index = -1;
    if (!impulseSurface(other, &surface, &arm_index)) continue;
    const Eigen::Vector3d n_W = sign * Eigen::Vector3d(con.frame[0], con.frame[1], con.frame[2]);
    // Velocity of the surface material at the contact point.
    mjtNum vel[6];
    mj_objectVelocity(m, d, mjOBJ_GEOM, other, vel, 0);
    const Eigen::Vector3d p_surface = s0.p_W - (ball_.radius_m + con.dist) * n_W;
    const Eigen::Vector3d p_geom(d->geom_xpos[3 * other], d->geom_xpos[3 * other + 1],
                                 d->geom_xpos[3 * other + 2]);
    const Eigen::Vector3d w_geom(vel[0], vel[1], vel[2]);
    const Eigen::Vector3d v_geom(vel[3], vel[4], vel[5]);
    Eigen::Vector3d u = v_geom + w_geom.cross(p_surface - p_geom);
    const double v_n = (s0.v_W - u).dot(n_W);
    if (v_n > -config_.min_impact_speed_mps) continue;
    // Gap over the step: dist + v_n t + a_n t^2 / 2 (the surface's own acceleration over one
    // step is negligible next to the ball's). Its first root, in the form that stays exact as
    // a_n -> 0: t = 2 dist / (-v_n + sqrt(v_n^2 - 2 a_n dist)).
    const double a_n = a0.dot(n_W);
    double tau = 0.0;
    if (con.dist > 0.0) {
      const double disc = v_n * v_n - 2.0 * a_n * con.dist;
      if (disc < 0.0) continue;  // decelerated away before touching
      tau = 2.0 * con.dist / (-v_n + std::sqrt(disc));
    }
    if (tau > dt) continue;
    if (earliest && tau >= earliest->tau_s) continue;
    // The material point the ball meets at tau was at x - u tau at the step's start; its
    // velocity there (a spinning racket's point velocities differ across the blade).
    const Eigen::Vector3d p_meet = s0.p_W + s0.v_W * tau + 0.5 * a0 * tau * tau - ball_.radius_m * n_W;
    u = v_geom + w_geom.cross(p_meet - u * tau - p_geom);
    Impact impact;
    impact.tau_s = tau;
    impact.event.surface = surface;
    impact.event.arm = arm_index;
    impact.event.n_W = n_W;
    impact.event.approach_speed_mps = -v_n;
    impact.u_W = u;
    earliest = impact;
  }
  return earliest;
}

void World::applyImpact(const Impact& impact, const BallState& s0) {
  const double dt = model_->opt.timestep;
  const double tau = impact.tau_s;
  ContactEvent event = impact.event;
  const Eigen::Vector3d a0 = flightAcceleration(ball_, s0.v_W, s0.w_W);
  BallState at = s0;
  at.p_W = s0.p_W + s0.v_W * tau + 0.5 * a0 * tau * tau;
  at.v_W = s0.v_W + a0 * tau;
  const SurfaceParams& params = event.surface == Surface::kTable ? config_.table
                                : event.surface == Surface::kNet ? config_.net
                                                                  : config_.racket;
  const BounceResult result = bounce(ball_, params, at, event.n_W, impact.u_W);
  const BallState& out = result.state;
  const double rest = dt - tau;
  const Eigen::Vector3d a1 = flightAcceleration(ball_, out.v_W, out.w_W);
  BallState end = out;
  end.p_W = out.p_W + out.v_W * rest + 0.5 * a1 * rest * rest;
  end.v_W = out.v_W + a1 * rest;
  writeBall(end);
  event.t_s = data_->time - dt + tau;
  event.p_WBall = at.p_W;
  event.before = at;
  event.after = out;
  event.rolling = result.rolling;
  step_events_.push_back(event);
}

BallState World::ballAt(double t_s) const {
  const double t1 = data_->time;
  TTLAB_CHECK(t_s >= step_start_time_ - 1e-12 && t_s <= t1 + 1e-12, "World::ballAt", "t_s = ", t_s,
              " is outside the last step [", step_start_time_, ", ", t1, "]");
  // Segment start: the step's start, or the impact if it happened before t_s.
  BallState a = step_start_ball_;
  double ta = step_start_time_;
  if (!step_events_.empty() && step_events_.front().t_s <= t_s) {
    a = step_events_.front().after;
    ta = step_events_.front().t_s;
  }
  const BallState b = ball();
  const double span = t1 - ta;
  const double tau = std::clamp(t_s - ta, 0.0, std::max(span, 0.0));
  if (span <= 0.0) return b;
  const Eigen::Vector3d acc = (b.v_W - a.v_W) / span;
  const Eigen::Vector3d parabola_end = a.p_W + a.v_W * span + 0.5 * acc * span * span;
  BallState out;
  out.p_W = a.p_W + a.v_W * tau + 0.5 * acc * tau * tau + (tau / span) * (b.p_W - parabola_end);
  out.v_W = a.v_W + acc * tau;
  out.w_W = a.w_W;
  return out;
}

bool World::armTouchesTable(int a) const {
  const ArmIds& ids = arm(a);
  for (int c = 0; c < data_->ncon; ++c) {
    const mjContact& con = data_->contact[c];
    if (con.dist > 0.0) continue;
    const int g1 = con.geom1, g2 = con.geom2;
    const bool static1 = g1 == table_geom_ || g1 == net_geom_;
    const bool static2 = g2 == table_geom_ || g2 == net_geom_;
    if (!static1 && !static2) continue;
    const int other = static1 ? g2 : g1;
    if (std::find(ids.collision_geoms.begin(), ids.collision_geoms.end(), other) !=
        ids.collision_geoms.end()) {
      return true;
    }
  }
  return false;
}

bool World::ballOnFloor() const {
  for (int c = 0; c < data_->ncon; ++c) {
    const mjContact& con = data_->contact[c];
    if (con.dist > 0.0) continue;
    if ((con.geom1 == ball_geom_ && con.geom2 == floor_geom_) ||
        (con.geom2 == ball_geom_ && con.geom1 == floor_geom_)) {
      return true;
    }
  }
  return false;
}

int mujocoWarningCount(const mjData& data) {
  int n = 0;
  for (int i = 0; i < mjNWARNING; ++i) n += data.warning[i].number;
  return n;
}

int World::warningCount() const { return mujocoWarningCount(*data_); }

}  // namespace ttlab::sim
