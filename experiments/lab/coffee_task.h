// One episode of the whole coffee task (thesis section 2.4.2, fig. 2.8) in models/coffee_task.xml:
// three movement primitives in sequence — (a) pour the beans from the scoop into the grinder's
// hopper, (b) hold the scoop under the grinder's spout while the grounds fall into it, (c) pour the
// grounds into the brewing chamber — each starting at the joints where the previous one ended.
//
// Learning (policy promp): for each primitive a ProMP over the 7 joints is learned with Algorithm 1
// (`learning`, MAP by default) from `demos` teacher demonstrations
// (policies/coffee_task_teacher.h), demonstration k with the grinder and the machine at their
// nominal positions plus N(0, demo_spread_m^2) per table axis and the arm at the teacher's start
// plus N(0, start_sd_rad^2) per joint, drawn from (demo_seed, k) only.
// Execution: the grinder at grinder_W and the machine at machine_W, each plus N(0,
// placement_sd_m^2) per table axis; the arm at the teacher's start plus N(0, start_sd_rad^2) per
// joint. The machine's position comes from the cameras' report of its tracking ball
// (experiments/lab/coffee_vision.h); the grinder's is taken as placed (the thesis places both with
// good precision; only the machine carries a ball). Each primitive is conditioned in joint space on
// the measured joints at its phase 0, then (Algorithm 3) in task space on its targets: (a) and (c)
// at pour_height_m above the opening at the upright and the pour phases, (b) the bowl point at the
// approach point, under the spout and risen at the end. The scoop's task point at each target is
// the mean over the demonstrations of the frame-7 point the teacher held there (so (c)'s aim back
// along the handle and the lip's offsets come from the demonstrations, not from a formula). The
// mean goes to the 500 Hz sim::ArmController. The grinder's crank turns while (b) holds the scoop
// under the spout. policy teacher: the teacher's own plan for the same reported positions (the
// demonstrator's baseline).
//
// Judging, per step k = a, b, c: success — (a) every bean ground (in the hopper) at (a)'s end;
// (b) every clump of the ground beans released and in the scoop at (b)'s end; (c) every released
// clump in the chamber settle_s after (c)'s end (a clump counts only if it came out of the spout);
// dangerous — an arm or spoon geom touched the table, the grinder or the machine during step k.
// Frames and units: SI, world W of models/README.md.
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "core/promp/basis_functions.h"
#include "core/promp/promp.h"
#include "core/promp/promp_learning.h"
#include "experiments/harness/params.h"
#include "experiments/lab/coffee_vision.h"
#include "policies/coffee_task_teacher.h"
#include "sim/arm_controller.h"
#include "sim/coffee_world.h"

namespace ttlab::experiments {

enum class CoffeeTaskPolicy { kProMP, kTeacher };

struct CoffeeTaskConfig {
  CoffeeTaskPolicy policy = CoffeeTaskPolicy::kProMP;
  int demos = 12;
  std::uint64_t demo_seed = 1;
  LearningOptions learning;  // Algorithm 1's MAP
  BasisConfig basis{20, 0.03, 1};
  policies::CoffeeTaskTeacherConfig teacher;
  sim::CoffeeGrinderConfig grinder;
  Eigen::Vector3d grinder_W = Eigen::Vector3d(-0.40, -1.25, 0.75);  // nominal, on the table top
  Eigen::Vector3d machine_W = Eigen::Vector3d(0.0, -1.11, 0.75);
  double demo_spread_m = 0.03;
  double placement_sd_m = 0.01;
  double start_sd_rad = 0.02;
  double target_sd_m = 0.003;  // Sigma_x of Algorithm 3 (plus the reported noise's variance)
  double settle_s = 1.0;
  CoffeeVisionConfig vision;
};

// Reads every key of a coffee task params section (unknown keys are left for the caller's
// rejectUnreadKeys).
CoffeeTaskConfig readCoffeeTaskConfig(const Params& p);

inline constexpr int kCoffeeSteps = 3;  // (a) beans -> hopper, (b) scoop under the spout, (c) pour

struct CoffeeTaskOutcome {
  bool planned = false;  // every primitive had a plan (the ball was seen, IK solved)
  int steps_run = 0;     // primitives executed (a plan missing stops the episode)
  std::array<bool, kCoffeeSteps> success{};
  std::array<bool, kCoffeeSteps> dangerous{};
  int beans = 0, beans_ground = 0, grounds_released = 0, grounds_in_spoon = 0;
  int grounds_in_chamber = 0;
  double report_error_mm = 0.0;  // NaN if the cameras did not find the ball
  bool unstable = false;         // MuJoCo warned (a diverging step)
  bool taskSuccess() const {
    return planned && success[0] && success[1] && success[2] && !dangerous[0] && !dangerous[1] &&
           !dangerous[2];
  }
};

class CoffeeTask {
 public:
  // Learns the three ProMPs (policy promp). Throws std::runtime_error if no demonstration could
  // be planned.
  explicit CoffeeTask(const CoffeeTaskConfig& config);
  const CoffeeTaskConfig& config() const { return c_; }
  int demosUsed() const { return demos_used_; }
  // The world config of the task's scene (coffee_task.xml with the configured grinder).
  sim::CoffeeWorldConfig worldConfig() const;
  // The whole episode in `world` (built from worldConfig(), any models_dir/timestep), placements
  // and noise from rng; after_step runs after every physics step (e.g. to render).
  CoffeeTaskOutcome run(sim::CoffeeWorld& world, std::mt19937_64& rng,
                        const std::function<void(const sim::CoffeeWorld&)>& after_step = {}) const;
  // The episode's simulated length: the three primitives plus settle_s.
  double duration() const;

 private:
  struct Targets {
    Eigen::Vector3d hopper_top = Eigen::Vector3d::Zero(), spout_exit = Eigen::Vector3d::Zero(),
                    opening = Eigen::Vector3d::Zero();
  };
  struct Target {
    double z;             // phase
    Eigen::Vector3d p_W;  // where the scoop's task point is held
  };
  // Where the grinder and the machine stand and where the arm rests: the nominal places moved by
  // spread_m (sd per table axis) and the teacher's start by start_sd_rad per joint.
  struct Placement {
    Eigen::Vector3d grinder_W, machine_W;
    sim::ArmVector q_start;
  };
  Placement drawPlacement(double spread_m, std::mt19937_64& rng) const;
  // Step `step`'s targets at its conditioning phases for the objects at `t`.
  std::vector<Target> targetsOf(int step, const Targets& t) const;
  void learn();
  std::optional<std::vector<sim::DesiredJoints>> plan(int step, const Targets& targets,
                                                      const sim::ArmVector& q_now,
                                                      std::mt19937_64& rng) const;
  std::vector<sim::DesiredJoints> conditioned(int step, const Targets& targets,
                                              const sim::ArmVector& q_now) const;
  double stepDuration(int step) const;
  void judge(int step, const sim::CoffeeWorld& world, CoffeeTaskOutcome* out) const;

  CoffeeTaskConfig c_;
  std::unique_ptr<policies::CoffeeTaskTeacher> teacher_;
  Eigen::Vector3d lip_in_flange_, bowl_in_flange_, hopper_offset_, spout_offset_, opening_offset_,
      ball_offset_;
  std::array<std::optional<ProMP>, kCoffeeSteps> promps_;
  // Per step and target: the point of the scoop (frame 7) that the demonstrations held at it, the
  // mean over the demonstrations (task points of Algorithm 3).
  std::array<std::vector<Eigen::Vector3d>, kCoffeeSteps> task_points_;
  int demos_used_ = 0;
};

}  // namespace ttlab::experiments
