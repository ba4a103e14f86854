// Segmentation of a recorded demonstration into the striking movement (thesis section 2.4.3):
// find the hitting time t_h as the instant the ball changes its direction of travel along the
// table, then the interval (t_a, t_b) around t_h whose ends are the nearest zero crossings of the
// joint velocity before and after t_h.
//
// Hit detection uses the ball's coordinate along the direction towards the robot, median-filtered
// over 5 valid frames (an isolated vision outlier cannot fake a turn): t_h is the first local
// maximum of it that the ball approached and left by at least min_travel_m within window_frames.
//
// Which velocity crosses zero: the joint velocity vector, i.e. a sample where |qd| (Euclidean norm
// over the 7 joints) is at most `rest_speed_radps` (a resting arm reads zero up to sensor noise).
// One joint's sign change is not enough: a backswing reverses the elbow while the wrist still
// moves fast, and a stroke cut there starts at speed, which the ProMP then learns as its start. Units: seconds, metres, rad/s. Frames: ball positions in the world frame.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "policies/robot_interface.h"

namespace ttlab::policies {

struct HitDetectionOptions {
  // Unit direction pointing from the opponent's side towards the robot that hits (e.g. -y for
  // the arm at y < 0): the ball approaches along it before the hit and leaves against it after.
  Eigen::Vector3d toward_robot_W{0.0, -1.0, 0.0};
  // Valid frames on each side of the turn, and the distance the ball must have travelled
  // towards the robot before it and away after it within them.
  int window_frames = 6;
  double min_travel_m = 0.05;
};

// Time of the direction change in a ball recording (t_s ascending; NaN positions are missing
// frames). nullopt if no clear change is found (the thesis discards such demonstrations).
std::optional<double> detectHitTime(const std::vector<double>& t_s,
                                    const std::vector<Eigen::Vector3d>& p_WBall_m,
                                    const HitDetectionOptions& options = {});

struct StrokeSegment {
  int begin = 0;  // index of t_a
  int end = 0;    // index of t_b (inclusive)
  double t_begin_s = 0.0;
  double t_end_s = 0.0;
  int joint = 0;  // the fastest joint at the hit (0-based), for reference
};

// The stroke around t_hit_s in a joint recording: t_s ascending (N), qd_radps[k] the measured
// velocity at t_s[k]. nullopt if t_hit_s is outside the recording or either side has no zero
// crossing (the movement was cut off). Throws std::invalid_argument on size mismatch.
std::optional<StrokeSegment> segmentStroke(const std::vector<double>& t_s,
                                           const std::vector<RobotJoints>& qd_radps,
                                           double t_hit_s, double rest_speed_radps = 0.02);

}  // namespace ttlab::policies
