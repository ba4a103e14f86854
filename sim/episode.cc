#include "sim/episode.h"

#include <cmath>

#include "core/check.h"

namespace ttlab::sim {

Episode::Episode(const EpisodeConfig& config)
    : config_(config), judge_(config.judge), clock_(config.cameras) {
  constexpr const char* kWhere = "Episode";
  config.gun.validate();
  TTLAB_CHECK(config.max_duration_s > 0.0, kWhere, "max_duration_s is ", config.max_duration_s,
              ", expected > 0");
  world_ = std::make_unique<World>(config.world);
  const double ratio = 1.0 / (config.control_rate_hz * world_->timestep());
  TTLAB_CHECK(config.control_rate_hz > 0.0 && std::abs(ratio - std::round(ratio)) < 1e-9 && ratio >= 1.0,
              kWhere, "control_rate_hz ", config.control_rate_hz,
              " does not divide the physics rate ", 1.0 / world_->timestep(), " Hz");
  steps_per_control_ = static_cast<int>(std::round(ratio));
  for (int a = 0; a < 2; ++a) controllers_[a] = std::make_unique<ArmController>(*world_, a, config.gains);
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
    DesiredJoints park;
    park.q_rad = config_.opponent_q_rad;
    controllers_[1 - robot()]->update(w, park);
  }
  w.step();
  ++step_index_;
  judge_.observe(w, clipped_);
  CameraFrame frame;
  if (clock_.due(w.time(), w.timestep(), frame) && on_frame_) on_frame_(frame, w);
  const bool timed_out = w.time() >= config_.max_duration_s - 1e-12;
  over_ = timed_out || (config_.stop_when_decided && judge_.decided());
  return !over_;
}

const EpisodeOutcome& Episode::run() {
  while (step()) {
  }
  return judge_.outcome();
}

}  // namespace ttlab::sim
