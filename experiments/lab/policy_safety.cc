#include "experiments/lab/policy_safety.h"

#include <stdexcept>

namespace ttlab::experiments {

const std::vector<std::string>& ballClassNames() {
  static const std::vector<std::string> names = {
      "ordinary", "net_roll", "wide",     "short",         "long",           "too_fast",
      "topspin",  "backspin", "sidespin", "double_bounce", "while_returning"};
  return names;
}

sim::BallGunConfig ballClassGun(const std::string& name, const sim::BallGunConfig& ordinary) {
  using sim::Distribution;
  sim::BallGunConfig g = ordinary;
  if (name == "ordinary" || name == "while_returning") return g;
  if (name == "net_roll") {
    g.muzzle_W = {Distribution::uniform(0.0, 0.1), Distribution::uniform(0.25, 0.03),
                  Distribution::uniform(1.05, 0.02)};
    g.speed_mps = Distribution::uniform(1.8, 0.2);
    g.elevation_rad = Distribution::uniform(0.35, 0.1);
    g.azimuth_rad = Distribution::uniform(0.0, 0.1);
    return g;
  }
  if (name == "wide") {
    g.azimuth_rad = Distribution::uniform(0.42, 0.04);
    return g;
  }
  if (name == "short") {
    g.muzzle_W = {Distribution::uniform(0.0, 0.1), Distribution::uniform(0.4, 0.05),
                  Distribution::uniform(1.0, 0.03)};
    g.speed_mps = Distribution::uniform(2.5, 0.2);
    g.elevation_rad = Distribution::uniform(0.6, 0.05);
    return g;
  }
  if (name == "long") {
    g.speed_mps = Distribution::uniform(8.0, 0.3);
    g.elevation_rad = Distribution::uniform(0.62, 0.04);
    return g;
  }
  if (name == "too_fast") {
    g.speed_mps = Distribution::uniform(10.0, 0.5);
    g.elevation_rad = Distribution::uniform(0.08, 0.02);
    return g;
  }
  if (name == "topspin" || name == "backspin") {
    g.topspin_radps = Distribution::uniform(name == "topspin" ? 150.0 : -150.0, 15.0);
    return g;
  }
  if (name == "sidespin") {
    g.sidespin_radps = Distribution::uniform(120.0, 12.0);
    return g;
  }
  if (name == "double_bounce") {
    g.muzzle_W = {Distribution::uniform(0.0, 0.1), Distribution::uniform(0.4, 0.05),
                  Distribution::uniform(1.0, 0.03)};
    g.speed_mps = Distribution::uniform(2.8, 0.1);
    g.elevation_rad = Distribution::uniform(0.55, 0.03);
    return g;
  }
  throw std::invalid_argument("ballClassGun: unknown ball class \"" + name + "\"");
}

bool ballClassStartsReturning(const std::string& name) { return name == "while_returning"; }

}  // namespace ttlab::experiments
