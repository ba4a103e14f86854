#include "sim/coffee_grinder.h"

#include <limits>
#include <stdexcept>
#include <string>

namespace ttlab::sim {
namespace {

constexpr double kParkHeight_m = 8.0;    // above the ceiling cameras (models/cameras.xml, 3.5 m)
constexpr double kParkSpacing_m = 0.05;  // far beyond two clumps' or beans' sizes

int lookUp(const mjModel* m, mjtObj type, const std::string& name) {
  const int i = mj_name2id(m, type, name.c_str());
  if (i < 0) throw std::runtime_error("CoffeeGrinder: the model has no " + name);
  return i;
}

}  // namespace

CoffeeGrinder::CoffeeGrinder(const mjModel* model, const std::vector<int>& bean_bodies,
                             const CoffeeGrinderConfig& config)
    : config_(config), model_(model) {
  if (!(config.grind_delay_s >= 0.0) || !(config.release_interval_s > 0.0) ||
      config.grounds_per_bean < 1) {
    throw std::invalid_argument(
        "CoffeeGrinder: grind_delay_s >= 0, release_interval_s > 0 and "
        "grounds_per_bean >= 1 expected");
  }
  mocap_ = model->body_mocapid[lookUp(model, mjOBJ_BODY, "grinder")];
  hopper_site_ = lookUp(model, mjOBJ_SITE, "grinder_hopper_top");
  spout_site_ = lookUp(model, mjOBJ_SITE, "grinder_spout_exit");
  const int wall = lookUp(model, mjOBJ_GEOM, "hopper_wall0");  // the wall piece on the +x axis
  hopper_inner_radius_m_ = model->geom_pos[3 * wall] - model->geom_size[3 * wall];
  const int floor = lookUp(model, mjOBJ_GEOM, "hopper_floor");
  hopper_floor_top_m_ = model->geom_pos[3 * floor + 2] + model->geom_size[3 * floor + 2];
  const auto particle = [&](int body, double row_y) {
    Particle p;
    const int joint = model->body_jntadr[body];
    if (joint < 0 || model->jnt_type[joint] != mjJNT_FREE) {
      throw std::runtime_error(std::string("CoffeeGrinder: body ") +
                               mj_id2name(model, mjOBJ_BODY, body) + " has no free joint");
    }
    p.qpos = model->jnt_qposadr[joint];
    p.dof = model->jnt_dofadr[joint];
    p.park_W =
        Eigen::Vector3d(kParkSpacing_m * static_cast<double>(beans_.size() + grounds_.size()),
                        row_y, kParkHeight_m);
    return p;
  };
  for (int body : bean_bodies) beans_.push_back(particle(body, 0.6));
  for (int k = 0;; ++k) {
    const int body = mj_name2id(model, mjOBJ_BODY, ("grounds" + std::to_string(k)).c_str());
    if (body < 0) break;
    grounds_.push_back(particle(body, 0.5));
  }
  if (grounds_.size() < beans_.size() * static_cast<std::size_t>(config.grounds_per_bean)) {
    throw std::runtime_error("CoffeeGrinder: " + std::to_string(grounds_.size()) + " grounds for " +
                             std::to_string(beans_.size()) + " beans x " +
                             std::to_string(config.grounds_per_bean) + " per bean");
  }
  ready_s_.assign(grounds_.size(), std::numeric_limits<double>::infinity());
}

void CoffeeGrinder::park(mjData* data, Particle& p) const {
  p.parked = true;
  hold(data, p);
}

void CoffeeGrinder::hold(mjData* data, const Particle& p) const {
  for (int k = 0; k < 3; ++k) data->qpos[p.qpos + k] = p.park_W[k];
  data->qpos[p.qpos + 3] = 1.0;
  for (int k = 4; k < 7; ++k) data->qpos[p.qpos + k] = 0.0;
  for (int k = 0; k < 6; ++k) data->qvel[p.dof + k] = 0.0;
}

void CoffeeGrinder::reset(mjData* data) {
  for (Particle& b : beans_) b.parked = false;
  for (Particle& g : grounds_) park(data, g);
  ready_s_.assign(grounds_.size(), std::numeric_limits<double>::infinity());
  beans_ground_ = 0;
  released_ = 0;
  last_release_s_ = -std::numeric_limits<double>::infinity();
  cranking_ = false;
}

void CoffeeGrinder::beforeStep(mjData* data) {
  for (Particle& b : beans_) {
    if (b.parked) continue;
    if (!insideHopper(data, Eigen::Map<const Eigen::Vector3d>(data->qpos + b.qpos))) continue;
    park(data, b);
    for (int j = 0; j < config_.grounds_per_bean; ++j) {
      ready_s_[beans_ground_ * config_.grounds_per_bean + j] = data->time + config_.grind_delay_s;
    }
    ++beans_ground_;
  }
  const bool due = released_ < numGrounds() && data->time >= ready_s_[released_] &&
                   data->time - last_release_s_ >= config_.release_interval_s;
  if (cranking_ && due) {
    Particle& g = grounds_[released_];
    g.parked = false;
    const Eigen::Vector3d p = spoutExit(data);
    for (int k = 0; k < 3; ++k) data->qpos[g.qpos + k] = p[k];
    for (int k = 0; k < 6; ++k) data->qvel[g.dof + k] = 0.0;
    ++released_;
    last_release_s_ = data->time;
  }
  for (const Particle& b : beans_) {
    if (b.parked) hold(data, b);
  }
  for (const Particle& g : grounds_) {
    if (g.parked) hold(data, g);
  }
}

Eigen::Vector3d CoffeeGrinder::groundsPosition(const mjData* data, int k) const {
  if (k < 0 || k >= numGrounds()) {
    throw std::out_of_range("CoffeeGrinder::groundsPosition: clump " + std::to_string(k));
  }
  return Eigen::Map<const Eigen::Vector3d>(data->qpos + grounds_[k].qpos);
}

Eigen::Vector3d CoffeeGrinder::hopperTop(const mjData* data) const {
  return Eigen::Map<const Eigen::Vector3d>(data->mocap_pos + 3 * mocap_) +
         Eigen::Map<const Eigen::Vector3d>(model_->site_pos + 3 * hopper_site_);
}

Eigen::Vector3d CoffeeGrinder::spoutExit(const mjData* data) const {
  return Eigen::Map<const Eigen::Vector3d>(data->mocap_pos + 3 * mocap_) +
         Eigen::Map<const Eigen::Vector3d>(model_->site_pos + 3 * spout_site_);
}

bool CoffeeGrinder::insideHopper(const mjData* data, const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d top = hopperTop(data);
  const double floor_z = data->mocap_pos[3 * mocap_ + 2] + hopper_floor_top_m_;
  return (p_W - top).head<2>().norm() < hopper_inner_radius_m_ && p_W.z() > floor_z &&
         p_W.z() < top.z();
}

}  // namespace ttlab::sim
