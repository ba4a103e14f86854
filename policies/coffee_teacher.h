// The coffee teacher: the stand-in for the thesis's human demonstrator of the pouring primitive
// (section 2.4.2), used only to produce demonstrations and as the baseline the learned primitive
// is compared with. For a chamber opening p_WOpening it plans, with inverse kinematics on core's
// DH model (policies/teacher_policy.h's racketInverseKinematics on the spoon's lip), three
// postures — the start (given), "above" (scoop upright, lip pour_height_m above the opening) and
// "pour" (the lip pour_drop_m lower, the scoop's floor normal turned by tilt_rad towards the lip
// side) —
// and joins them: start -> above by a minimum-jerk (quintic, rest-to-rest) joint segment over phase
// [0, approach_end]; above -> pour over [approach_end, tilt_end] as a minimum-jerk tilt angle
// through tilt_knots IK postures at evenly spaced angles, joined linearly in joint space (so the
// lip stays over the opening while the scoop turns, as a person pours, and descends once the
// scoop has turned past horizontal); then it holds the pour posture until phase 1. A person does
// not repeat a movement exactly: each plan draws its aim point (isotropic sd aim_sd_m in the table
// plane), its height (sd height_sd_m) and its tilt (sd tilt_sd_rad) from a seeded rng.
//
// Frames and units: SI; world W of models/README.md; the spoon frame S is DH frame 7 (z along the
// handle, x the scoop's floor normal, lip on the +y wall: sim/coffee_world.h).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <random>
#include <vector>

#include "policies/robot_interface.h"
#include "policies/teacher_policy.h"

namespace ttlab::policies {

struct CoffeeTeacherConfig {
  double duration_s = 3.0;     // the primitive, start to the end of the hold
  double approach_end = 0.5;   // phase at which the scoop is upright above the opening
  double tilt_end = 0.8;       // phase at which the pour posture is reached
  double pour_height_m = 0.04; // lip above the chamber's opening, scoop upright
  // How far the lip descends while the scoop turns past horizontal (then the bowl is above the
  // lip and clear of the rim): the beans fall a shorter way and scatter less.
  double pour_drop_m = 0.02;
  // The lip is held this far short of the opening's centre, against the pouring direction,
  // because beans leave the lip with some speed in that direction.
  double lip_back_m = 0.015;
  double tilt_rad = 2.3;       // scoop floor normal turned from vertical
  double aim_sd_m = 0.003;
  double height_sd_m = 0.005;
  double tilt_sd_rad = 0.05;
  int tilt_knots = 8;          // IK postures along the tilt, after "above"
  // Start posture: scoop upright with its lip here (W, m), between the robot and the target area.
  Eigen::Vector3d start_lip_W = Eigen::Vector3d(0.0, -1.45, 1.20);
};

// The arm "a" of models/coffee.xml with the spoon's lip (lip_in_flange, m, frame 7) as task point
// and the scoop's floor normal (+x of frame 7) as the direction IK controls.
TeacherArm coffeeTeacherArm(const Eigen::Vector3d& lip_in_flange);

// A posture near q_seed with the arm's task point at p_W (m) and the scoop's floor normal along
// n_W; q_seed is also the preferred posture, so consecutive postures stay on one IK branch.
// nullopt if IK does not converge.
std::optional<RobotJoints> scoopPosture(const TeacherArm& arm, const Eigen::Vector3d& p_W,
                                        const Eigen::Vector3d& n_W, const RobotJoints& q_seed);

// The rest-to-rest quintic s(u) = 10u^3 - 15u^4 + 6u^5 (u clamped to [0, 1]) and its first two
// derivatives in u: the teacher's timing of a segment.
void minimumJerk(double u, double* s, double* ds, double* dds);

// A planned pour: three postures and the phase knots that join them.
class CoffeePour {
 public:
  // tilt: the postures along the tilt, "above" first and "pour" last (>= 2).
  CoffeePour(const RobotJoints& q_start, std::vector<RobotJoints> tilt,
             const CoffeeTeacherConfig& config);
  // Desired joints at time t_s after the start (clamped to [0, duration_s]).
  JointSample sample(double t_s) const;
  double duration() const { return config_.duration_s; }
  const RobotJoints& above() const { return tilt_.front(); }
  const RobotJoints& pour() const { return tilt_.back(); }

 private:
  RobotJoints q_start_;
  std::vector<RobotJoints> tilt_;
  CoffeeTeacherConfig config_;
};

class CoffeeTeacher {
 public:
  // Throws std::invalid_argument for phases outside 0 < approach_end < tilt_end <= 1, a
  // non-positive duration or negative sds, or if the start posture has no IK solution.
  CoffeeTeacher(const TeacherArm& arm, const CoffeeTeacherConfig& config = {});
  const CoffeeTeacherConfig& config() const { return config_; }
  const TeacherArm& arm() const { return arm_; }
  // The start posture (scoop upright at start_lip_W).
  const RobotJoints& startJoints() const { return q_home_; }
  // A pour from q_start into the opening at p_WOpening; nullopt if a posture has no IK solution.
  std::optional<CoffeePour> plan(const Eigen::Vector3d& p_WOpening, const RobotJoints& q_start,
                                 std::mt19937_64& rng) const;
  // The noise-free pour (aim, height and tilt at their means).
  std::optional<CoffeePour> planExact(const Eigen::Vector3d& p_WOpening,
                                      const RobotJoints& q_start) const;

 private:
  std::optional<CoffeePour> planWith(const Eigen::Vector3d& p_WCentre, double tilt_rad,
                                     const RobotJoints& q_start) const;

  TeacherArm arm_;
  CoffeeTeacherConfig config_;
  RobotJoints q_home_;
};

}  // namespace ttlab::policies
