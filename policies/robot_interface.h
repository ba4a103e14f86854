// The small robot interface every ttlab policy drives: read the measured joint state of a 7-DoF
// arm and the robot's clock, and hand the low-level controller a desired joint trajectory. The
// simulated WAM (experiments/ wiring sim/'s World and controllers) implements it; a real robot's
// driver could implement the same three calls.
//
// Units: radians, rad/s, rad/s^2, seconds on the robot's clock (the simulation time in sim).
// Joint order: the arm's joints 1..7 (Barrett WAM order).
//
// A JointTrajectory is a desired trajectory sampled at a fixed period dt_s from t0_s on (sample k
// at t0_s + k dt_s), as a 500 Hz controller consumes it. Between samples it is interpolated by the
// cubic Hermite spline of (q, qd) and linearly in qdd; before t0_s it is the first sample; after
// the last sample it holds the last position with zero velocity and acceleration (the controller
// stops there). Invariants: dt_s > 0, every sample finite.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace ttlab::policies {

inline constexpr int kRobotDofs = 7;
using RobotJoints = Eigen::Matrix<double, kRobotDofs, 1>;

// Measured state at one instant.
struct RobotState {
  double t_s = 0.0;
  RobotJoints q_rad = RobotJoints::Zero();
  RobotJoints qd_radps = RobotJoints::Zero();
};

// One desired sample (position, velocity, acceleration).
struct JointSample {
  RobotJoints q_rad = RobotJoints::Zero();
  RobotJoints qd_radps = RobotJoints::Zero();
  RobotJoints qdd_radps2 = RobotJoints::Zero();
};

class JointTrajectory {
 public:
  JointTrajectory() = default;
  // Throws std::invalid_argument unless dt_s > 0 and t0_s is finite.
  JointTrajectory(double t0_s, double dt_s);

  // Appends the sample at t0_s + size() dt_s. Throws on non-finite entries.
  void append(const JointSample& sample);
  // A trajectory that stays at q_rad from t0_s on (one sample).
  static JointTrajectory hold(double t0_s, const RobotJoints& q_rad);

  double startTime() const { return t0_s_; }
  double dt() const { return dt_s_; }
  // Time of the last sample (== startTime() for one sample). Requires !empty().
  double endTime() const;
  int size() const { return static_cast<int>(samples_.size()); }
  bool empty() const { return samples_.empty(); }
  const std::vector<JointSample>& samples() const { return samples_; }

  // Desired state at t_s (rules in the header comment). Requires !empty().
  JointSample at(double t_s) const;

 private:
  double t0_s_ = 0.0;
  double dt_s_ = 0.002;
  std::vector<JointSample> samples_;
};

class RobotInterface {
 public:
  virtual ~RobotInterface() = default;
  // The robot's clock, seconds.
  virtual double time() const = 0;
  // Measured joint positions and velocities now.
  virtual RobotState state() const = 0;
  // Replaces the desired trajectory the controller tracks. The controller follows `trajectory`
  // from now on (evaluating it at its own clock) until the next call.
  virtual void sendTrajectory(const JointTrajectory& trajectory) = 0;
};

}  // namespace ttlab::policies
