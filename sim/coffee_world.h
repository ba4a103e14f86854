// The simulated coffee task (thesis section 2.4.2): models/coffee.xml in MuJoCo 2.2.2 — one WAM
// with a spoon welded at its flange, a table, a grinder, the AeroPress "coffee machine" with its
// tracking ball, and beans as free rigid bodies whose contacts MuJoCo resolves. With
// scene_file = "coffee_task.xml" (the whole task, fig. 2.8) the grinder's hopper is open and the
// world runs sim/coffee_grinder.h's mechanism before every step (grinder()).
//
// Frames and units: SI; world frame W of models/README.md (z up). The arm's base is DH frame 0 at
// (0, -1.92, 1.25) facing +y; the table top is the plane z = 0.75 m. The spoon frame S equals the
// flange frame (DH frame 7): z along the handle, x the scoop's floor normal, the lip on the +y wall.
// The machine's origin is the table point below the chamber's axis; the chamber's inside is the
// cylinder of radius chamberInnerRadius() between its floor and its opening.
//
// Invariants: ids are looked up by name once at load; the model is not changed after construction
// (the machine and the grinder are mocap bodies placed through mjData); the hot path allocates
// nothing.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "sim/coffee_grinder.h"
#include "sim/world.h"

namespace ttlab::sim {

struct CoffeeWorldConfig {
  std::string models_dir = defaultModelsDir();  // holds coffee.xml and its includes
  // The scene in models_dir: coffee.xml (table 2.2) or coffee_task.xml (the whole task, with the
  // grinder's mechanism: a scene with bodies grounds0, grounds1, ... gets one).
  std::string scene_file = "coffee.xml";
  double timestep_s = 0.001;
  CoffeeGrinderConfig grinder;
};

// Where a bean is at the end of a trial.
enum class BeanPlace { kChamber, kSpoon, kSpilled };

class CoffeeWorld {
 public:
  explicit CoffeeWorld(const CoffeeWorldConfig& config = {});
  ~CoffeeWorld();
  CoffeeWorld(const CoffeeWorld&) = delete;
  CoffeeWorld& operator=(const CoffeeWorld&) = delete;

  const mjModel* model() const { return model_; }
  mjData* data() { return data_; }
  const mjData* data() const { return data_; }
  const ArmIds& arm() const { return arm_; }
  int numBeans() const { return static_cast<int>(bean_qpos_.size()); }

  // Time 0, the arm at rest at q_rad, the spoon at its flange, the machine's origin at
  // p_WMachine, the grinder's at p_WGrinder, the beans lying in the scoop in a 2 x 4 grid (each
  // shifted by up to +-2 mm from `rng`) a few millimetres above its floor. Throws if q_rad is
  // outside the joint limits.
  void reset(const ArmVector& q_rad, const Eigen::Vector3d& p_WMachine,
             const Eigen::Vector3d& p_WGrinder, std::mt19937_64& rng);
  void step();
  double time() const { return data_->time; }
  double timestep() const { return model_->opt.timestep; }

  ArmVector armQ() const;
  ArmVector armQd() const;
  // X_WS, the spoon frame, and the lip and bowl-centre points, from the last kinematics pass.
  Eigen::Isometry3d spoonPose() const;
  Eigen::Vector3d lipPosition() const;
  // X_7S's translation of the lip: the task point of core's WamKinematics (X_7T).
  Eigen::Vector3d lipInFlange() const;
  Eigen::Vector3d bowlInFlange() const;  // the scoop's centre just above its floor, frame 7
  Eigen::Isometry3d basePose() const;
  Eigen::Vector3d beanPosition(int i) const;
  Eigen::Vector3d machineBallPosition() const;  // tracking ball centre (what the cameras see)
  Eigen::Vector3d machineOrigin() const;
  // Machine origin -> ball centre, constant (the machine is upright and not turned).
  Eigen::Vector3d machineBallOffset() const;
  Eigen::Vector3d chamberOpening() const;  // centre of the chamber's top opening
  double chamberInnerRadius() const { return chamber_inner_radius_m_; }
  double chamberFloorHeight() const;       // W z of the chamber floor's top face

  BeanPlace beanPlace(int i) const;
  // Where a small body centred at p_W is, by the same geometry as beanPlace.
  BeanPlace placeOf(const Eigen::Vector3d& p_W) const;
  // The grinder's mechanism (coffee_task.xml); nullptr for a scene without grounds.
  CoffeeGrinder* grinder() { return grinder_.get(); }
  const CoffeeGrinder* grinder() const { return grinder_.get(); }
  int beansInChamber() const;
  // True if an arm or spoon geom touches the table, the grinder, the machine or the floor
  // (contacts of the last step).
  bool armTouchesObstacle() const;
  int warningCount() const;

 private:
  int id(mjtObj type, const std::string& name) const;
  bool isObstacle(int geom) const;

  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  ArmIds arm_;
  int spoon_body_ = -1, spoon_qpos_ = -1, spoon_dof_ = -1, lip_site_ = -1, bowl_site_ = -1;
  int racket_body_ = -1;
  int machine_body_ = -1, machine_mocap_ = -1, grinder_mocap_ = -1, machine_ball_geom_ = -1;
  int chamber_floor_geom_ = -1, opening_site_ = -1, spoon_floor_geom_ = -1;
  double chamber_inner_radius_m_ = 0.0;
  std::vector<int> bean_qpos_, bean_dof_, bean_geom_;
  std::vector<char> arm_geom_, obstacle_geom_;  // per geom: on the arm/spoon; static obstacle
  std::unique_ptr<CoffeeGrinder> grinder_;
};

}  // namespace ttlab::sim
