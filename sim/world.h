// The simulated table tennis lab: models/scene.xml loaded into MuJoCo 2.2.2, with the ball's
// aerodynamics and its impacts handled by core/ball/ball_physics.h on top of MuJoCo's rigid-body step.
//
// Frames and units: SI; world frame W of models/README.md (origin on the floor below the table
// centre, x along the net, y along the table, z up; playing surface at z = 0.76 m). Arm 0 ("a")
// stands at y < 0 facing +y, arm 1 ("b") at y > 0 facing -y.
//
// Each step(): mj_step1 (kinematics, collisions, velocities), the drag + Magnus force on the ball
// through xfrc_applied, impact prediction, mj_step2 (integration). The ball geom's margin and gap
// are both 1.2 x max_relative_speed_mps x dt, so MuJoCo reports a ball contact one step before
// it happens while the solver ignores it (a contact is solved only once it penetrates). If the
// predicted gap closes within the step at a normal approach speed above min_impact_speed_mps, the
// ball's end-of-step state is replaced by: flight to the impact instant, core's rigid impulse
// bounce with that surface's parameters, flight for the rest of the step. Slower contacts (a ball
// resting or rolling) stay with MuJoCo's soft contact. The ball's reaction on the surface is
// neglected (2.7 g against a 0.15 kg racket driven by the arm).
//
// Invariants: ids are looked up by name once at load (never literal indices); the model is
// immutable after construction; the hot path allocates nothing.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <memory>
#include <string>
#include <vector>

#include "core/ball/ball_physics.h"
#include "core/kinematics/box_overlap.h"

namespace ttlab::sim {

inline constexpr int kArmDofs = 7;
using ArmVector = Eigen::Matrix<double, kArmDofs, 1>;

// The checkout's models/ folder (scene.xml and its includes), fixed at build time.
std::string defaultModelsDir();

// MuJoCo warnings raised so far in `data` (all kinds: instability, contact buffer, ...).
int mujocoWarningCount(const mjData& data);

struct WorldConfig {
  std::string models_dir = defaultModelsDir();  // directory holding scene.xml and its includes
  // If non-empty, the complete text of a <mujoco> file that replaces models/cameras.xml (served
  // through MuJoCo's virtual file system), e.g. a generated rig of 8, 15 or 30 cameras.
  std::string cameras_mjcf;
  double timestep_s = 0.001;  // physics step; 1 kHz or 500 Hz
  // Largest ball speed relative to a surface the contact detection must catch (rackets swing at
  // up to ~12 m/s against balls of ~12 m/s).
  double max_relative_speed_mps = 25.0;
  double min_impact_speed_mps = 0.05;
  bool aerodynamics = true;
  bool impulse_contacts = true;
  // Its gravity_W, mass, radius and inertia are replaced by the model's; air_density is zeroed
  // when aerodynamics is off.
  BallParams ball;
  SurfaceParams table = tableSurface();
  SurfaceParams racket = racketSurface();
  SurfaceParams net = netSurface();
};

enum class Surface { kTable, kNet, kRacket };

// One resolved impact.
struct ContactEvent {
  double t_s = 0.0;            // exact impact time
  Surface surface = Surface::kTable;
  int arm = -1;                // 0 or 1 for kRacket, else -1
  Eigen::Vector3d p_WBall = Eigen::Vector3d::Zero();  // ball centre at impact
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();     // surface normal towards the ball
  double approach_speed_mps = 0.0;  // normal speed of approach, > 0
  BallState before;            // ball state at impact, before and after the impulse
  BallState after;
  bool rolling = false;
};

// Ids of one arm, by name at load.
struct ArmIds {
  std::array<int, kArmDofs> joint{};
  std::array<int, kArmDofs> qpos_adr{};
  std::array<int, kArmDofs> dof_adr{};
  std::array<int, kArmDofs> actuator{};
  ArmVector q_min_rad, q_max_rad, torque_limit_nm;
  int base_body = -1;
  int racket_body = -1;
  int racket_face_geom = -1;
  int racket_site = -1;  // blade centre; site z = face normal
  int flange_site = -1;  // DH frame 7
  std::vector<int> collision_geoms;  // every arm and racket geom that can touch something
};

class World {
 public:
  explicit World(const WorldConfig& config = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const mjModel* model() const { return model_; }
  mjData* data() { return data_; }
  const mjData* data() const { return data_; }
  const WorldConfig& config() const { return config_; }
  const BallParams& ballParams() const { return ball_; }

  // Joint positions of `arm` in the `home` keyframe.
  ArmVector homeQ(int arm) const;
  // Resets to the `home` keyframe (time 0, both arms ready, the ball at the gun).
  void resetHome();
  // One physics step of timestep_s. Controls (setArmTorque) hold over the step.
  void step();
  double time() const { return data_->time; }
  double timestep() const { return model_->opt.timestep; }

  BallState ball() const;
  void setBall(const BallState& state);
  // Ball state at t_s within the last step [time() - timestep(), time()], e.g. a camera frame's
  // timestamp: flight from the step's start (or from the impact, if one happened before t_s),
  // blended so that both ends equal the stored states. Position error O(dt^2 |da/dt|).
  BallState ballAt(double t_s) const;
  ArmVector armQ(int arm) const;
  ArmVector armQd(int arm) const;
  void setArmState(int arm, const ArmVector& q_rad, const ArmVector& qd_radps);
  // Writes the actuator controls; MuJoCo clamps them at ctrlrange (the torque limits).
  void setArmTorque(int arm, const ArmVector& tau_nm);
  // Racket blade pose X_WR (R's z axis = face normal) and flange pose (DH frame 7), from the last
  // kinematics pass (call forward() after changing the state by hand).
  Eigen::Isometry3d racketPose(int arm) const;
  Eigen::Isometry3d flangePose(int arm) const;
  Eigen::Isometry3d basePose(int arm) const;
  // X_7R: the racket blade frame in the flange frame (DH frame 7), constant; with basePose() it
  // configures core's WamKinematics (X_WB, X_7T) to reproduce racketPose().
  Eigen::Isometry3d flangeToRacket(int arm) const;
  // The racket's collision geoms (blade box, handle capsule's bounding box) in the racket blade
  // frame R, constant; and the table top and the net as boxes in W. What a policy's keep-out
  // check (policies/promp_policy.h) needs to know of the scene.
  std::vector<OrientedBox> racketCollisionBoxes(int arm) const;
  std::vector<Eigen::AlignedBox3d> tableAndNetBoxes() const;
  void setGunPose(const Eigen::Vector3d& p_WMuzzle, const Eigen::Quaterniond& q_WGun);
  // mj_forward: recompute every derived quantity from the current state.
  void forward();

  const ArmIds& arm(int i) const;
  int ballBody() const { return ball_body_; }
  int ballGeom() const { return ball_geom_; }
  int tableGeom() const { return table_geom_; }
  int netGeom() const { return net_geom_; }
  int floorGeom() const { return floor_geom_; }
  int gunBody() const { return gun_body_; }
  // Height of the playing surface (top of table_top) in W, from the model.
  double tableHeight() const { return table_height_m_; }

  // Impacts resolved during the last step() (usually none, at most one per step).
  const std::vector<ContactEvent>& stepEvents() const { return step_events_; }
  // True if an arm or racket geom of `arm` touches the table top or the net (last step).
  bool armTouchesTable(int arm) const;
  // True if the ball touches the floor (last step).
  bool ballOnFloor() const;
  // Sum of MuJoCo's warning counters since the last reset.
  int warningCount() const;

 private:
  // The earliest impact of a step on an impulse surface: its time after the step's start, the
  // contact (surface, arm, normal, approach speed; time and states are filled when applied) and
  // the surface material's velocity where the ball meets it (m/s, world).
  struct Impact {
    double tau_s = 0.0;
    ContactEvent event;
    Eigen::Vector3d u_W = Eigen::Vector3d::Zero();
  };

  int id(mjtObj type, const std::string& name) const;
  ArmIds findArm(const std::string& prefix) const;
  void writeBall(const BallState& state);
  // Whether `geom` is an impulse surface (table, net, a racket face) and which; arm -1 if none.
  bool impulseSurface(int geom, Surface* surface, int* arm) const;
  // Over the contacts of mj_step1, for the ball at s0 at the step's start.
  std::optional<Impact> earliestImpact(const BallState& s0) const;
  // Replaces MuJoCo's ball state after mj_step2: flight to the impact, bounce, flight to the end.
  void applyImpact(const Impact& impact, const BallState& s0);

  WorldConfig config_;
  BallParams ball_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  std::array<ArmIds, 2> arms_;
  int ball_body_ = -1, ball_geom_ = -1, ball_qpos_ = -1, ball_dof_ = -1;
  int table_geom_ = -1, net_geom_ = -1, floor_geom_ = -1, gun_body_ = -1, gun_mocap_ = -1;
  int home_key_ = -1;
  double table_height_m_ = 0.0;
  std::vector<ContactEvent> step_events_;
  BallState step_start_ball_;  // ball state at the start of the last step
  double step_start_time_ = 0.0;
};

}  // namespace ttlab::sim
