#include "sim/judge.h"

#include <cmath>

#include "core/check.h"

namespace ttlab::sim {

Judge::Judge(const JudgeConfig& config) : config_(config) {
  TTLAB_CHECK(config.robot == 0 || config.robot == 1, "Judge", "robot is ", config.robot,
              ", expected 0 or 1");
  side_ = config.robot == 0 ? -1.0 : 1.0;
}

void Judge::reset() {
  outcome_ = EpisodeOutcome{};
  decided_ = false;
}

void Judge::observe(const World& world, bool torque_clipped) {
  const int robot = config_.robot;
  const ArmIds& ids = world.arm(robot);
  const ArmVector q = world.armQ(robot);
  const ArmVector qd = world.armQd(robot);
  const double tol = config_.position_tolerance_rad;
  const bool was_dangerous = outcome_.dangerous();
  if ((q.array() < ids.q_min_rad.array() - tol).any() || (q.array() > ids.q_max_rad.array() + tol).any()) {
    ++outcome_.position_limit_steps;
  }
  if ((qd.array().abs() > config_.max_speed_radps.array()).any()) ++outcome_.speed_limit_steps;
  if (torque_clipped) ++outcome_.torque_limit_steps;
  if (world.armTouchesTable(robot)) ++outcome_.table_contact_steps;
  if (!was_dangerous && outcome_.dangerous()) outcome_.first_fault_s = world.time();

  const double table_z = world.tableHeight();
  for (const ContactEvent& e : world.stepEvents()) {
    if (e.surface == Surface::kRacket && e.arm == robot && !decided_) {
      ++outcome_.racket_hits;
      if (!outcome_.hit) {
        outcome_.hit = true;
        outcome_.hit_time_s = e.t_s;
      }
    } else if (e.surface == Surface::kTable && outcome_.hit && !outcome_.landed && e.t_s > outcome_.hit_time_s) {
      outcome_.landed = true;
      outcome_.landing_point_W = e.p_WBall;
      outcome_.success = outcome_.crossed_net && e.p_WBall.y() * side_ < 0.0;
      decided_ = true;
    }
  }
  // Crossing: the ball is on the opponent's side of the net plane, above the playing surface.
  if (outcome_.hit && !outcome_.landed) {
    const Eigen::Vector3d p = world.ball().p_W;
    if (p.y() * side_ < 0.0 && p.z() > table_z) outcome_.crossed_net = true;
  }
  if (world.ballOnFloor()) decided_ = true;
  if (decided_ && std::isnan(outcome_.decided_time_s)) outcome_.decided_time_s = world.time();
}

}  // namespace ttlab::sim
