// Episode judging as the thesis defines it (chapter 2's table tennis experiments):
//   hit      the racket of the robot under test touched the ball;
//   success  after the (first) hit, the ball's next table contact is on the opponent's half,
//            having crossed the net plane above the playing surface;
// plus faults counted as dangerous: a joint outside its position range, faster than its speed
// limit, a requested torque beyond its limit (the controller clipped it), or any arm / racket geom
// of that robot touching the table top or the net. Faults are counted at every observed step,
// before and after the ball's outcome is decided: the follow-through and the return to the
// initial posture are part of the executed movement (sim/episode.h judges until the arm rests).
//
// Frames: W (models/README.md); robot 0 defends y < 0, robot 1 y > 0. Feed it every physics step.
#pragma once

#include <Eigen/Core>
#include <limits>

#include "sim/world.h"

namespace ttlab::sim {

struct JudgeConfig {
  int robot = 0;
  // Joint speed limits (rad/s). The issue gives none; these are generous bounds for striking
  // motions (about twice the speeds of the thesis's hitting movements) so that only runaway
  // motions count.
  ArmVector max_speed_radps = (ArmVector() << 4.0, 4.0, 6.0, 6.0, 10.0, 10.0, 10.0).finished();
  // Tolerance before a position counts as outside the range (MuJoCo's soft limits let a joint
  // sink a little into its stop).
  double position_tolerance_rad = 0.01;
};

struct EpisodeOutcome {
  bool hit = false;
  bool success = false;
  // Racket contacts of the robot under test until the outcome is decided (a double hit shows
  // here; a ball that later bounces back into the racket is not a second stroke).
  int racket_hits = 0;
  double hit_time_s = std::numeric_limits<double>::quiet_NaN();
  double decided_time_s = std::numeric_limits<double>::quiet_NaN();  // when decided() became true
  double first_fault_s = std::numeric_limits<double>::quiet_NaN();   // first faulted step's end
  bool crossed_net = false;  // after the hit
  bool landed = false;       // a table contact after the hit
  Eigen::Vector3d landing_point_W = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  // Fault counts in physics steps.
  int position_limit_steps = 0;
  int speed_limit_steps = 0;
  int torque_limit_steps = 0;
  int table_contact_steps = 0;
  bool dangerous() const {
    return position_limit_steps + speed_limit_steps + torque_limit_steps + table_contact_steps > 0;
  }
};

class Judge {
 public:
  explicit Judge(const JudgeConfig& config = {});
  void reset();
  // After each World::step(); `torque_clipped`: the robot's controller clipped its request in
  // the control period covering this step.
  void observe(const World& world, bool torque_clipped);
  const EpisodeOutcome& outcome() const { return outcome_; }
  // True once the outcome can no longer change for hit/success (landed after a hit, or the ball
  // reached the floor).
  bool decided() const { return decided_; }

 private:
  JudgeConfig config_;
  EpisodeOutcome outcome_;
  bool decided_ = false;
  double side_ = -1.0;  // sign of y on the robot's half
};

}  // namespace ttlab::sim
