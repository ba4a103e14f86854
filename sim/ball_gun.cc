#include "sim/ball_gun.h"

#include <cmath>

#include "core/check.h"

namespace ttlab::sim {

double Distribution::sample(std::mt19937_64& rng) const {
  switch (kind) {
    case Kind::kFixed:
      return mean;
    case Kind::kUniform: {
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      return mean + spread * u(rng);
    }
    case Kind::kNormal: {
      std::normal_distribution<double> n(0.0, 1.0);
      return mean + spread * n(rng);
    }
  }
  return mean;
}

void Distribution::validate(const char* what) const {
  TTLAB_CHECK(std::isfinite(mean) && std::isfinite(spread), "BallGunConfig", what,
              " has a non-finite mean or spread");
  TTLAB_CHECK(spread >= 0.0, "BallGunConfig", what, " spread is ", spread, ", expected >= 0");
}

void BallGunConfig::validate() const {
  muzzle_W[0].validate("muzzle x");
  muzzle_W[1].validate("muzzle y");
  muzzle_W[2].validate("muzzle z");
  speed_mps.validate("speed_mps");
  azimuth_rad.validate("azimuth_rad");
  elevation_rad.validate("elevation_rad");
  topspin_radps.validate("topspin_radps");
  sidespin_radps.validate("sidespin_radps");
  TTLAB_CHECK(speed_mps.mean > 0.0, "BallGunConfig", "speed_mps mean is ", speed_mps.mean,
              ", expected > 0");
}

GunLaunch sampleLaunch(const BallGunConfig& config, int target, std::mt19937_64& rng) {
  TTLAB_CHECK(target == 0 || target == 1, "sampleLaunch", "target is ", target, ", expected 0 or 1");
  // Draw in a fixed order so a seed always gives the same launch.
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i) p[i] = config.muzzle_W[i].sample(rng);
  const double speed = config.speed_mps.sample(rng);
  const double azimuth = config.azimuth_rad.sample(rng);
  const double elevation = config.elevation_rad.sample(rng);
  const double topspin = config.topspin_radps.sample(rng);
  const double sidespin = config.sidespin_radps.sample(rng);
  Eigen::Vector3d d(std::cos(elevation) * std::sin(azimuth), -std::cos(elevation) * std::cos(azimuth),
                    std::sin(elevation));
  if (target == 1) {
    p.y() = -p.y();
    d.y() = -d.y();
  }
  GunLaunch launch;
  launch.ball.p_W = p;
  launch.ball.v_W = speed * d;
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d top_axis = z.cross(d);
  // A vertical shot has no topspin axis; its topspin is dropped.
  const Eigen::Vector3d w_top =
      top_axis.norm() > 1e-9 ? Eigen::Vector3d(topspin * top_axis.normalized()) : Eigen::Vector3d::Zero();
  launch.ball.w_W = w_top + sidespin * z;
  launch.q_WGun = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), d);
  return launch;
}

}  // namespace ttlab::sim
