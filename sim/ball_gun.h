// The ball gun: draws a launch (muzzle position, speed, direction, spin) from configured
// distributions and returns the ball's initial state. Parsing the distributions from YAML is the
// experiments' job; this header only holds the structs with their defaults.
//
// Frames and units: world frame W (models/README.md), SI. The config describes a gun serving
// robot a (index 0, at y < 0): azimuth 0 shoots towards -y, positive azimuth turns towards +x;
// elevation is above the horizontal. Serving robot b mirrors the muzzle and direction through the
// net plane y = 0. Spin: topspin (rad/s) about z x d (the ball's top turns forward), sidespin
// (rad/s) about +z (counter-clockwise seen from above), both in W.
// Defaults: a gun at (0, 1.6, 1.0) whose balls bounce once on robot a's half (y ~ -0.8) and pass
// the racket's home plane y = -1.45 at z ~ 1.0 m (measured with core's simulateBallFlight).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <random>

#include "core/ball/ball_physics.h"

namespace ttlab::sim {

// A scalar distribution: fixed (mean), uniform on [mean - spread, mean + spread], or normal with
// standard deviation spread.
struct Distribution {
  enum class Kind { kFixed, kUniform, kNormal };
  Kind kind = Kind::kFixed;
  double mean = 0.0;
  double spread = 0.0;

  static Distribution fixed(double value) { return {Kind::kFixed, value, 0.0}; }
  static Distribution uniform(double mean, double half_width) { return {Kind::kUniform, mean, half_width}; }
  static Distribution normal(double mean, double sd) { return {Kind::kNormal, mean, sd}; }
  double sample(std::mt19937_64& rng) const;
  // Throws std::invalid_argument naming `what` if spread is negative or a value is not finite.
  void validate(const char* what) const;
};

struct BallGunConfig {
  std::array<Distribution, 3> muzzle_W = {Distribution::uniform(0.0, 0.05),
                                          Distribution::uniform(1.6, 0.05),
                                          Distribution::uniform(1.0, 0.03)};
  Distribution speed_mps = Distribution::uniform(6.0, 0.3);
  Distribution azimuth_rad = Distribution::uniform(0.0, 0.08);
  Distribution elevation_rad = Distribution::uniform(0.35, 0.05);
  Distribution topspin_radps = Distribution::uniform(0.0, 30.0);
  Distribution sidespin_radps = Distribution::uniform(0.0, 20.0);

  void validate() const;
};

struct GunLaunch {
  BallState ball;           // at the muzzle, t = launch
  Eigen::Quaterniond q_WGun;  // gun frame: x = launch direction
};

// Draws one launch towards robot `target` (0 or 1).
GunLaunch sampleLaunch(const BallGunConfig& config, int target, std::mt19937_64& rng);

}  // namespace ttlab::sim
