#include "sim/episode.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace ttlab::sim {

Episode::Episode(const EpisodeConfig& config)
    : config_(config), judge_(config.judge), clock_(config.cameras) {
  constexpr const char* kWhere = "Episode";
  config.gun.validate();
  TTLAB_CHECK(config.max_duration_s > 0.0, kWhere, "max_duration_s is ", config.max_duration_s,
              ", expected > 0");
  TTLAB_CHECK(config.settle.speed_radps > 0.0 && config.settle.hold_s >= 0.0, kWhere,
              "settle speed_radps is ", config.settle.speed_radps, " and hold_s ",
              config.settle.hold_s, ", expected > 0 and >= 0");
  world_ = std::make_unique<World>(config.world);
  const double ratio = 1.0 / (config.control_rate_hz * world_->timestep());
  TTLAB_CHECK(config.control_rate_hz > 0.0 && std::abs(ratio - std::round(ratio)) < 1e-9 && ratio >= 1.0,
              kWhere, "control_rate_hz ", config.control_rate_hz,
              " does not divide the physics rate ", 1.0 / world_->timestep(), " Hz");
  steps_per_control_ = static_cast<int>(std::round(ratio));
  for (int a = 0; a < 2; ++a) controllers_[a] = std::make_unique<ArmController>(*world_, a, config.gains);
}

void Episode::setRobotDesired(DesiredFn desired, CommandEndFn command_end) {
  TTLAB_CHECK(desired && command_end, "Episode::setRobotDesired",
              "desired and command_end must both be set");
  desired_ = std::move(desired);
  command_end_ = std::move(command_end);
}

GunLaunch Episode::reset(std::mt19937_64& rng) {
  World& w = *world_;
  w.resetHome();
  const int opponent = 1 - robot();
  w.setArmState(opponent, config_.opponent_q_rad, ArmVector::Zero());
  if (config_.park_robot) w.setArmState(robot(), config_.opponent_q_rad, ArmVector::Zero());
  const GunLaunch launch = sampleLaunch(config_.gun, robot(), rng);
  w.setGunPose(launch.ball.p_W, launch.q_WGun);
  w.setBall(launch.ball);
  w.forward();
  judge_.reset();
  clock_.reset();
  step_index_ = 0;
  end_ = EpisodeEnd{};
  moving_until_s_ = 0.0;
  clipped_ = false;
  over_ = false;
  return launch;
}

bool Episode::step() {
  if (over_) return false;
  World& w = *world_;
  if (step_index_ % steps_per_control_ == 0) {
    const double t = w.time();
    DesiredJoints desired;
    if (desired_) {
      desired = desired_(t);
    } else {
      desired.q_rad = config_.park_robot ? config_.opponent_q_rad : w.homeQ(robot());
    }
    clipped_ = controllers_[robot()]->update(w, desired).clipped;
    if (command_end_) end_.stroke_end_s = command_end_();
    DesiredJoints park;
    park.q_rad = config_.opponent_q_rad;
    controllers_[1 - robot()]->update(w, park);
  }
  w.step();
  ++step_index_;
  judge_.observe(w, clipped_);
  CameraFrame frame;
  if (clock_.due(w.time(), w.timestep(), frame) && on_frame_) on_frame_(frame, w);
  const double t = w.time();
  end_.judged_until_s = t;
  const bool commanding = desired_ && t < end_.stroke_end_s - 1e-12;
  if (commanding || (w.armQd(robot()).array().abs() > config_.settle.speed_radps).any()) {
    moving_until_s_ = t;
  }
  const double quiet_since_s = std::max(moving_until_s_, desired_ ? end_.stroke_end_s : 0.0);
  const bool settled = !commanding && t - quiet_since_s >= config_.settle.hold_s - 1e-12;
  const bool at_max = t >= config_.max_duration_s - 1e-12;
  if (config_.run_full_duration) {
    over_ = at_max;
  } else {
    over_ = at_max || (judge_.decided() && settled);
    end_.timed_out = at_max && !settled;
  }
  return !over_;
}

const EpisodeOutcome& Episode::run() {
  while (step()) {
  }
  return judge_.outcome();
}

}  // namespace ttlab::sim
