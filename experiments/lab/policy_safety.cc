#include "experiments/lab/policy_safety.h"

#include <stdexcept>

namespace ttlab::experiments {

const std::vector<std::string>& ballClassNames() {
  static const std::vector<std::string> names = {"ordinary", "net_roll", "out_of_reach",
                                                 "too_fast", "behind"};
  return names;
}

sim::BallGunConfig ballClassGun(const std::string& name, const sim::BallGunConfig& ordinary) {
  sim::BallGunConfig g = ordinary;
  if (name == "ordinary") return g;
  if (name == "net_roll") {
    g.muzzle_W = {sim::Distribution::uniform(0.0, 0.1), sim::Distribution::uniform(0.25, 0.03),
                  sim::Distribution::uniform(1.05, 0.02)};
    g.speed_mps = sim::Distribution::uniform(1.8, 0.2);
    g.elevation_rad = sim::Distribution::uniform(0.35, 0.1);
    g.azimuth_rad = sim::Distribution::uniform(0.0, 0.1);
    return g;
  }
  if (name == "out_of_reach") {
    g.azimuth_rad = sim::Distribution::uniform(0.42, 0.04);
    return g;
  }
  if (name == "too_fast") {
    g.speed_mps = sim::Distribution::uniform(10.0, 0.5);
    g.elevation_rad = sim::Distribution::uniform(0.08, 0.02);
    return g;
  }
  if (name == "behind") {
    g.speed_mps = sim::Distribution::uniform(8.0, 0.3);
    g.elevation_rad = sim::Distribution::uniform(0.62, 0.04);
    return g;
  }
  throw std::invalid_argument("ballClassGun: unknown ball class \"" + name + "\"");
}

}  // namespace ttlab::experiments
