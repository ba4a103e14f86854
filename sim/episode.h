// One simulated table tennis episode: the world, the ball gun serving the robot under test, both
// arms under their 500 Hz inverse-dynamics + PD controllers, the judge, and the camera clock.
// The robot's desired joint trajectory comes from a callback (policies/ wires its own interface to
// it); the opponent arm holds a parked posture out of the ball's way. Deterministic: the launch is
// drawn from the rng passed to reset(), everything else is deterministic MuJoCo.
//
// The whole executed motion is judged (thesis 2.3.5: a dangerous movement is one with too high
// joint speeds or a collision with the table, wherever in the movement it happens). An episode
// ends when all of these hold: the judge has decided the ball's outcome, the robot's commanded
// motion has ended (the command-end callback's time has passed), and the arm has settled (every
// joint slower than settle.speed_radps for settle.hold_s). Otherwise it ends at max_duration_s;
// if the command was still running or the arm still moving then, the episode is `timed_out`, an
// outcome of its own. Faults after the ball's outcome are judged like any other.
//
// Time: simulation seconds from the launch (t = 0 at reset). Units SI, frames W.
#pragma once

#include <functional>
#include <memory>
#include <random>

#include "sim/arm_controller.h"
#include "sim/ball_gun.h"
#include "sim/camera_clock.h"
#include "sim/judge.h"
#include "sim/world.h"

namespace ttlab::sim {

// When the arm counts as at rest after its commanded motion.
struct SettleConfig {
  // Below a twentieth of the slowest joint speed limit (sim/judge.h): the PD controller holds a
  // final posture to well under this within ~0.1 s, while any swing or return is far above it.
  double speed_radps = 0.2;
  double hold_s = 0.1;  // 50 control periods
};

struct EpisodeConfig {
  WorldConfig world;
  BallGunConfig gun;
  ArmGains gains;
  JudgeConfig judge;  // judge.robot is the robot under test; the gun serves it
  CameraTiming cameras;
  double control_rate_hz = 500.0;  // must divide the physics rate
  // Long enough for a stroke at the latest ball the gun serves (~1 s) plus its follow-through,
  // return and settling.
  double max_duration_s = 3.0;
  SettleConfig settle;
  // Recordings of undisturbed ball flights only (nothing judged): run to max_duration_s whatever
  // the outcome.
  bool run_full_duration = false;
  // The opponent's parked posture: straight up (all zeros), clear of the gun and the ball.
  ArmVector opponent_q_rad = ArmVector::Zero();
  // Park the robot under test as well (e.g. to record undisturbed ball flights); it then holds
  // opponent_q_rad unless a desired trajectory is set.
  bool park_robot = false;
};

// How judging ended, for the record (trials.csv's stroke_end_s / judged_until_s).
struct EpisodeEnd {
  bool timed_out = false;       // max_duration_s with the command running or the arm moving
  double stroke_end_s = 0.0;    // end of the robot's last commanded motion (0: none commanded)
  double judged_until_s = 0.0;  // time of the last judged physics step
};

class Episode {
 public:
  explicit Episode(const EpisodeConfig& config);

  using DesiredFn = std::function<DesiredJoints(double t_s)>;
  // Time at which the robot's current command stops moving (its last sample); asked every
  // control tick, since a policy may replace its command at any time.
  using CommandEndFn = std::function<double()>;
  using FrameFn = std::function<void(const CameraFrame& frame, const World& world)>;

  // Resets the world (home keyframe, opponent parked at rest), the judge and the camera clock,
  // and launches one ball drawn from `rng`. Keeps the desired-trajectory and frame callbacks.
  GunLaunch reset(std::mt19937_64& rng);
  // The robot's desired joints at time t_s and when that command ends; by default it holds its
  // home posture (a command that ended at t = 0).
  // Both callbacks must be set: an episode cannot judge a motion whose end it does not know.
  void setRobotDesired(DesiredFn desired, CommandEndFn command_end);
  void setFrameCallback(FrameFn on_frame) { on_frame_ = std::move(on_frame); }

  // One physics step, with the controllers run on their ticks. False once the episode is over.
  bool step();
  // Steps until over; returns the judged outcome.
  const EpisodeOutcome& run();

  bool over() const { return over_; }
  const EpisodeEnd& end() const { return end_; }
  World& world() { return *world_; }
  const World& world() const { return *world_; }
  const Judge& judge() const { return judge_; }
  const EpisodeConfig& config() const { return config_; }
  int robot() const { return config_.judge.robot; }

 private:
  EpisodeConfig config_;
  std::unique_ptr<World> world_;
  std::unique_ptr<ArmController> controllers_[2];
  Judge judge_;
  FrameClock clock_;
  DesiredFn desired_;
  FrameFn on_frame_;
  CommandEndFn command_end_;
  EpisodeEnd end_;
  double moving_until_s_ = 0.0;  // last time the command ran or a joint exceeded the settle speed
  int steps_per_control_ = 1;
  long step_index_ = 0;
  bool clipped_ = false;
  bool over_ = false;
};

}  // namespace ttlab::sim
