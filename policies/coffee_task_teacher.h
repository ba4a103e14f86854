// The teacher of the whole coffee task (thesis section 2.4.2, fig. 2.8): the stand-in for the
// human demonstrator of its three primitives, used only to produce demonstrations. Each primitive
// starts where the previous one ended:
//   (a) pour the beans into the grinder's hopper: policies/coffee_teacher.h's pour with the
//       hopper's opening as target (`beans`);
//   (b) place the scoop under the spout and hold it there while the grounds fall (`place`): turn
//       the scoop upright about its lip (untilt_knots IK postures), move its bowl point
//       horizontally to above the approach point (clear of the hopper), down to the approach point
//       (approach_distance_m from the spot under the spout, along approach_from_W, which points
//       away from the grinder's column so the scoop never passes under or through it), slide in
//       along that line (line_knots postures) to below_exit_m under the spout exit, hold, slide
//       back out along the same line, then rise by rise_m (clear of the spout before the next
//       primitive moves sideways);
//   (c) pour the grounds into the brewing chamber: the same pour as (a) into the chamber
//       (`grounds`).
// Within each segment of (b) a minimum-jerk (quintic, rest-to-rest) parameter moves along the
// piecewise-linear joint path through its knots, as CoffeePour does for its tilt; between segments
// the arm is at rest. A person does not repeat a movement exactly: (b) draws its spot under the
// spout from N(0, aim_sd_m^2) per table axis and N(0, height_sd_m^2) in height.
//
// Frames and units: SI, world W of models/README.md; the spoon frame S is DH frame 7 (z along the
// handle, x the scoop's floor normal, lip on the +y wall: sim/coffee_world.h). The bowl point is
// sim::CoffeeWorld::bowlInFlange(), the lip lipInFlange().
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <random>
#include <vector>

#include "policies/coffee_teacher.h"

namespace ttlab::policies {

struct CoffeePlaceConfig {
  double duration_s = 5.0;
  // Phase knots: upright above the hopper, clear of it (over the approach point, at the height
  // the scoop turned upright at), at the approach point, under the spout, leaving (end of the
  // hold), back at the approach point; risen at phase 1.
  double untilt_end = 0.1;
  double clear_end = 0.2;
  double approach_end = 0.3;
  double arrive_end = 0.42;
  double leave_start = 0.8;
  double leave_end = 0.9;
  double below_exit_m = 0.05;  // bowl point under the spout exit (the scoop's rim 3 cm below it)
  double approach_distance_m = 0.12;
  Eigen::Vector3d approach_from_W = -Eigen::Vector3d::UnitY();  // towards the robot
  double untilt_rise_m = 0.03;  // the lip rises this much while the scoop turns upright
  double rise_m = 0.12;
  int untilt_knots = 6;
  int line_knots = 4;
  double aim_sd_m = 0.003;
  double height_sd_m = 0.003;
};

struct CoffeeTaskTeacherConfig {
  // (a), into the hopper: held higher than over the chamber (7 cm instead of 4), because the
  // scoop's bowl passes over the hopper's rim on its way and the 45 mm hopper is wider than the
  // 32 mm chamber.
  CoffeeTeacherConfig beans = [] {
    CoffeeTeacherConfig c;
    c.pour_height_m = 0.07;
    return c;
  }();
  CoffeePlaceConfig place;      // (b)
  CoffeeTeacherConfig grounds;  // (c), into the chamber
  // (c)'s aim: the grounds slide down the tilted floor towards the scoop's far wall (the handle
  // dips as the scoop turns) and leave the lip beyond its centre, so the teacher moves the pour
  // this far back along the handle's horizontal direction at the pour posture. Chosen on the
  // development seed (where the clumps that missed landed 2-9 cm beyond the chamber's axis).
  double stream_back_m = 0.02;
};

// A joint path through postures in timed segments; rest at the last knot of the previous segment
// between segments, at the first knot before the first, at the last after the last.
class KnotPath {
 public:
  struct Segment {
    double t0_s = 0.0, t1_s = 0.0;
    std::vector<RobotJoints> knots;  // >= 2
  };
  // Segments in time order, not overlapping, inside [0, duration_s]; throws std::invalid_argument
  // otherwise.
  KnotPath(std::vector<Segment> segments, double duration_s);
  JointSample sample(double t_s) const;
  double duration() const { return duration_s_; }
  const RobotJoints& end() const { return segments_.back().knots.back(); }
  const std::vector<Segment>& segments() const { return segments_; }

 private:
  std::vector<Segment> segments_;
  double duration_s_ = 0.0;
};

// One primitive's planned motion: joints as a function of time since its start.
struct PrimitiveMotion {
  double duration_s = 0.0;
  std::function<JointSample(double)> sample;
  RobotJoints end = RobotJoints::Zero();
};

// A whole-task demonstration: the three primitives, each from the previous one's end.
struct CoffeeTaskDemo {
  PrimitiveMotion pour_beans, place, pour_grounds;
};

class CoffeeTaskTeacher {
 public:
  // lip_in_flange, bowl_in_flange: the scoop's lip and bowl points in frame 7 (m). Throws as
  // CoffeeTeacher does, and std::invalid_argument for (b)'s phases outside 0 < untilt_end <
  // clear_end < approach_end < arrive_end < leave_start < leave_end <= 1 or knot counts < 1.
  CoffeeTaskTeacher(const Eigen::Vector3d& lip_in_flange, const Eigen::Vector3d& bowl_in_flange,
                    const CoffeeTaskTeacherConfig& config = {});
  const CoffeeTaskTeacherConfig& config() const { return config_; }
  const RobotJoints& startJoints() const { return beans_.startJoints(); }
  const CoffeeTeacher& beansTeacher() const { return beans_; }
  const CoffeeTeacher& groundsTeacher() const { return grounds_; }
  const TeacherArm& bowlArm() const { return bowl_arm_; }

  // The bowl point's spot under the spout (mean of (b)'s aim) and the approach point.
  Eigen::Vector3d underSpout(const Eigen::Vector3d& p_WSpoutExit) const;
  Eigen::Vector3d approachPoint(const Eigen::Vector3d& p_WUnder) const;

  // (b) from q_start; nullopt if a posture has no IK solution. rng nullptr: the noise-free plan.
  std::optional<KnotPath> planPlace(const Eigen::Vector3d& p_WSpoutExit, const RobotJoints& q_start,
                                    std::mt19937_64* rng) const;
  // (c) from q_start into the opening at p_WOpening, aimed stream_back_m back along the handle;
  // rng nullptr: the noise-free plan.
  std::optional<CoffeePour> planGroundsPour(const Eigen::Vector3d& p_WOpening,
                                            const RobotJoints& q_start, std::mt19937_64* rng) const;
  // The three primitives in sequence from q_start (near startJoints()); nullopt if one has no
  // plan.
  std::optional<CoffeeTaskDemo> demonstrate(const Eigen::Vector3d& p_WHopperTop,
                                            const Eigen::Vector3d& p_WSpoutExit,
                                            const Eigen::Vector3d& p_WOpening,
                                            const RobotJoints& q_start, std::mt19937_64& rng) const;

 private:
  CoffeeTaskTeacherConfig config_;
  CoffeeTeacher beans_, grounds_;
  TeacherArm bowl_arm_;
};

PrimitiveMotion motionOf(const CoffeePour& pour);
PrimitiveMotion motionOf(const KnotPath& path);

}  // namespace ttlab::policies
