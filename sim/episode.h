// One simulated table tennis episode: the world, the ball gun serving the robot under test, both
// arms under their 500 Hz inverse-dynamics + PD controllers, the judge, and the camera clock.
// The robot's desired joint trajectory comes from a callback (policies/ wires its own interface to
// it); the opponent arm holds a parked posture out of the ball's way. Deterministic: the launch is
// drawn from the rng passed to reset(), everything else is deterministic MuJoCo.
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

struct EpisodeConfig {
  WorldConfig world;
  BallGunConfig gun;
  ArmGains gains;
  JudgeConfig judge;  // judge.robot is the robot under test; the gun serves it
  CameraTiming cameras;
  double control_rate_hz = 500.0;  // must divide the physics rate
  double max_duration_s = 3.0;
  bool stop_when_decided = true;  // end once the judge's hit/success can no longer change
  // The opponent's parked posture: straight up (all zeros), clear of the gun and the ball.
  ArmVector opponent_q_rad = ArmVector::Zero();
  // Park the robot under test as well (e.g. to record undisturbed ball flights); it then holds
  // opponent_q_rad unless a desired trajectory is set.
  bool park_robot = false;
};

class Episode {
 public:
  explicit Episode(const EpisodeConfig& config);

  using DesiredFn = std::function<DesiredJoints(double t_s)>;
  using FrameFn = std::function<void(const CameraFrame& frame, const World& world)>;

  // Resets the world (home keyframe, opponent parked at rest), the judge and the camera clock,
  // and launches one ball drawn from `rng`. Keeps the desired-trajectory and frame callbacks.
  GunLaunch reset(std::mt19937_64& rng);
  // The robot's desired joints at time t_s; by default it holds its home posture.
  void setRobotDesired(DesiredFn desired) { desired_ = std::move(desired); }
  void setFrameCallback(FrameFn on_frame) { on_frame_ = std::move(on_frame); }

  // One physics step, with the controllers run on their ticks. False once the episode is over.
  bool step();
  // Steps until over; returns the judged outcome.
  const EpisodeOutcome& run();

  bool over() const { return over_; }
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
  int steps_per_control_ = 1;
  long step_index_ = 0;
  bool clipped_ = false;
  bool over_ = false;
};

}  // namespace ttlab::sim
