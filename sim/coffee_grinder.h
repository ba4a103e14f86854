// The grinder of the whole coffee task (models/coffee_task.xml, thesis fig. 2.8) as a mechanism on
// top of MuJoCo: a bean whose centre is inside the hopper (the open cup of radius
// hopperInnerRadius() between the hopper's floor and its top) is ground — parked out of the way —
// and after grind_delay_s its grounds (grounds_per_bean clumps, the bodies grounds0, grounds1, ...
// of coffee_grounds.xml, taken in order) are ready. While the crank turns (setCranking), ready
// grounds leave the spout one at a time, release_interval_s apart, each placed at the site
// grinder_spout_exit with zero velocity; MuJoCo then lets them fall. The interval keeps two clumps
// from being created inside each other.
//
// Parked bodies (ground beans, grounds not yet released) wait at fixed points 8 m up, above the
// ceiling cameras and 5 cm apart, so no camera sees them and nothing touches them; beforeStep()
// resets their position and velocity before every physics step, so they never fall and cost only
// the copy.
//
// Frames and units: SI, world W of models/README.md; the grinder is a mocap body that is upright
// and not turned, so its sites are offsets from its mocap position. Invariants: ids looked up by
// name at construction; the hot path (beforeStep) allocates nothing.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <vector>

namespace ttlab::sim {

struct CoffeeGrinderConfig {
  // Burrs' time from a bean in the hopper to its grounds at the spout; chosen (a hand grinder takes
  // about a second per bean, the rate matters only for the episode's duration).
  double grind_delay_s = 0.3;
  // Between two clumps leaving the spout: a clump falls 2 x its 2.5 mm radius in 32 ms, so 80 ms
  // keeps consecutive ones apart. Chosen.
  double release_interval_s = 0.08;
  int grounds_per_bean = 2;
};

class CoffeeGrinder {
 public:
  // bean_bodies: the bodies of the beans it grinds, in order. Throws std::runtime_error if the
  // model lacks the grinder's hopper, spout or grounds, or has fewer than grounds_per_bean clumps
  // per bean.
  CoffeeGrinder(const mjModel* model, const std::vector<int>& bean_bodies,
                const CoffeeGrinderConfig& config = {});

  // Nothing ground, every clump parked, the crank still. Call after mj_resetData.
  void reset(mjData* data);
  // Grinds beans inside the hopper, releases ready grounds while cranking, holds parked bodies.
  void beforeStep(mjData* data);
  void setCranking(bool on) { cranking_ = on; }
  bool cranking() const { return cranking_; }

  int numGrounds() const { return static_cast<int>(grounds_.size()); }
  int beansGround() const { return beans_ground_; }
  bool beanGround(int bean) const { return beans_.at(bean).parked; }
  int groundsReleased() const { return released_; }  // clumps 0 .. groundsReleased() - 1 are out
  Eigen::Vector3d groundsPosition(const mjData* data, int k) const;

  Eigen::Vector3d hopperTop(const mjData* data) const;  // centre of the hopper's opening
  Eigen::Vector3d spoutExit(const mjData* data) const;
  double hopperInnerRadius() const { return hopper_inner_radius_m_; }
  bool insideHopper(const mjData* data, const Eigen::Vector3d& p_W) const;

 private:
  struct Particle {
    int qpos = -1, dof = -1;
    Eigen::Vector3d park_W;
    bool parked = false;
  };
  void park(mjData* data, Particle& p) const;
  void hold(mjData* data, const Particle& p) const;

  CoffeeGrinderConfig config_;
  const mjModel* model_;
  int mocap_ = -1, hopper_site_ = -1, spout_site_ = -1;
  double hopper_inner_radius_m_ = 0.0,
         hopper_floor_top_m_ = 0.0;  // floor: above the grinder origin
  std::vector<Particle> beans_, grounds_;
  std::vector<double>
      ready_s_;  // per clump: when it may leave the spout (inf: its bean not ground)
  int beans_ground_ = 0;
  int released_ = 0;
  double last_release_s_ = 0.0;
  bool cranking_ = false;
};

}  // namespace ttlab::sim
