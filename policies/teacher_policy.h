// The teacher: a scripted striker that stands in for the thesis's human demonstrator. For a
// launched ball it (1) forecasts the flight with core's ball physics, (2) picks a hitting point
// and time where the ball crosses a hitting plane in front of the robot after its bounce on the
// robot's half, (3) finds the racket normal and velocity that send the ball to a target on the
// opponent's half under core's rigid impulse racket model (restitution and friction) and core's
// flight (drag, Magnus, net), (4) solves inverse kinematics for that racket pose with a
// preference for a natural posture, and (5) plays a smooth joint trajectory ready -> hit state ->
// follow-through -> back to ready made of quintic (minimum-jerk-like) segments. Every free choice
// (hitting plane, target, flight time, swing duration, posture) is drawn from a seeded rng: the
// demonstrations vary like a person's do.
//
// Frames and units: SI; world frame W of core/ball/ball_physics.h. "forward" is the unit direction from
// the robot towards the opponent (+y for the arm at y < 0). The racket face normal n_W points
// from the face towards the ball it hits (towards the opponent for a forward stroke); the ball's
// centre touches the face when it is (ball radius + face_offset_m) from the blade centre along n.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <random>

#include "core/ball/ball_physics.h"
#include "core/kinematics/wam_kinematics.h"
#include "policies/robot_interface.h"

namespace ttlab::policies {

// Racket restitution model: the ball state right before the hit and the racket's motion at the
// instant of impact, and what core's bounce() makes of them.
struct RacketSolution {
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitY();  // unit face normal, towards the ball
  Eigen::Vector3d v_WRacket_mps = Eigen::Vector3d::Zero();  // blade centre velocity
  BallState ball_after;       // ball right after the impulse
  Eigen::Vector3d p_WLanding_m = Eigen::Vector3d::Zero();  // ball centre at its next table bounce
  double flight_time_s = 0.0;  // hit -> landing
  double landing_error_m = 0.0;  // |landing - target| in the table plane
};

struct RacketSolverOptions {
  BallParams ball;
  TableGeometry table;
  SurfaceParams racket = racketSurface();
  SurfaceParams table_surface = tableSurface();
  int max_iterations = 20;
  double tolerance_m = 1e-3;  // landing error at which the solve stops
};

// Normal n and racket velocity u = u_n n (the blade moves along its normal at impact) such that
// the ball, bounced by core's impulse model and flown by core's flight model, lands on the table
// at (target_W.x, target_W.y) flight_time_s after the hit. Starts from the frictionless drag-free
// solution (n along the velocity change, u_n from the restitution law) and refines (n, u_n) by
// damped Gauss-Newton with finite differences through the real models. nullopt if it does not
// converge to within 2 cm (e.g. the target is not reachable over the net with that flight time).
std::optional<RacketSolution> solveRacket(const BallState& before, const Eigen::Vector3d& target_W,
                                          double flight_time_s,
                                          const RacketSolverOptions& options = {});

// Where and when to hit an incoming ball.
struct HitPoint {
  double t_s = 0.0;    // absolute time of the hit
  BallState ball;      // predicted ball state at t_s (before the hit)
};

struct HitPointOptions {
  BallParams ball;
  TableGeometry table;
  SurfaceParams table_surface = tableSurface();
  Eigen::Vector3d p_WShoulder_m{0.0, -1.92, 1.25};  // DH frame 0 of the arm
  Eigen::Vector3d forward_W{0.0, 1.0, 0.0};
  // Hitting plane: ball centre at this distance in front of the shoulder along forward_W.
  double plane_distance_m = 0.48;
  double min_reach_m = 0.35;  // shoulder -> ball distance window the arm can strike in
  double max_reach_m = 0.95;
  double min_height_above_table_m = 0.05;
};

// Forecasts the ball from `now` (state at now_s) with core's flight and returns the first
// crossing of the hitting plane, towards the robot, after a bounce on the robot's half (the
// legal return), if the ball is then within reach. nullopt otherwise.
std::optional<HitPoint> chooseHitPoint(const BallState& now, double now_s,
                                       const HitPointOptions& options);

// Quintic polynomial between two (q, qd, qdd) boundary states over duration_s > 0: the smooth,
// minimum-jerk-shaped segment used for every part of the stroke.
class QuinticSegment {
 public:
  QuinticSegment(const JointSample& from, const JointSample& to, double duration_s);
  double duration() const { return duration_s_; }
  // State at time s in [0, duration] after the segment's start (clamped outside).
  JointSample at(double s) const;

 private:
  double duration_s_;
  Eigen::Matrix<double, kRobotDofs, 6> c_;  // q(s) = sum_i c_i s^i, per joint
};

// The stroke as a trajectory sampled at dt_s: from `start` at t_start_s to (q_hit, qd_hit) at
// t_hit_s, a follow-through decelerating to rest at q_hit + 0.5 qd_hit follow_s over follow_s,
// then back to q_ready over back_s. Throws std::invalid_argument if t_hit_s <= t_start_s or a
// duration is not positive.
// follow_gain scales the follow-through's travel (0.5 qd_hit follow_s); swing_bump_rad and
// follow_bump_rad are the per-joint amplitudes e of the sin^4 shape bumps added to the swing and
// the follow-through (TeacherConfig::noise_sd_rad).
JointTrajectory strokeTrajectory(const JointSample& start, double t_start_s,
                                 const RobotJoints& q_hit_rad, const RobotJoints& qd_hit_radps,
                                 double t_hit_s, double follow_s, const RobotJoints& q_ready_rad,
                                 double back_s, double dt_s, double follow_gain = 1.0,
                                 const RobotJoints& swing_bump_rad = RobotJoints::Zero(),
                                 const RobotJoints& follow_bump_rad = RobotJoints::Zero());

// The arm the teacher moves: DH kinematics with the racket centre as task frame T, whose
// `normal_T` axis is the face normal, and the joint limits it must respect.
struct TeacherArm {
  WamKinematicsConfig kinematics;  // X_WB: base in world; X_7T: racket centre in frame 7
  Eigen::Vector3d normal_T = Eigen::Vector3d::UnitX();
  RobotJoints q_min_rad = (RobotJoints() << -2.6, -2.0, -2.8, -0.9, -4.76, -1.6, -3.0).finished();
  RobotJoints q_max_rad = (RobotJoints() << 2.6, 2.0, 2.8, 3.1, 1.24, 1.6, 3.0).finished();
};

// The arm "a" of models/: base (DH frame 0) at (0, -1.92, 1.25) turned +90 deg about z, racket
// centre 0.17 m along frame 7's z axis, face normal along frame 7's x axis.
TeacherArm defaultTeacherArm();

struct IkOptions {
  int max_iterations = 200;
  double damping = 0.05;          // lambda of the damped least squares step
  double posture_gain = 0.1;      // null-space pull towards the preferred posture per iteration
  double position_tolerance_m = 5e-4;
  double normal_tolerance = 2e-3;  // |n(q) - n*| (rad, small angles)
  double margin_rad = 0.05;        // stay this far inside the joint limits
};

struct IkResult {
  RobotJoints q_rad = RobotJoints::Zero();
  bool converged = false;
  double position_error_m = 0.0;
  double normal_error = 0.0;
  int iterations = 0;
};

// Joint positions that put the racket centre at p_W with face normal n_W (5 constraints on 7
// joints), preferring q_posture_rad in the null space: damped least squares (Levenberg-Marquardt)
// steps on [p; n] with the posture gradient projected into the null space of the task Jacobian,
// clamped into the joint limits, from q_start_rad; then a few undamped Gauss-Newton steps
// without the posture term to converge onto the task.
IkResult racketInverseKinematics(const TeacherArm& arm, const Eigen::Vector3d& p_W,
                                 const Eigen::Vector3d& n_W, const RobotJoints& q_start_rad,
                                 const RobotJoints& q_posture_rad, const IkOptions& options = {});

// Racket centre pose of q: position and face normal in W.
void racketPose(const TeacherArm& arm, const RobotJoints& q_rad, Eigen::Vector3d* p_W,
                Eigen::Vector3d* n_W);

// Joint velocity giving the racket centre linear velocity v_W: minimum-norm damped least squares
// on the 3 x 7 position Jacobian. The face may turn through the hit; the ball meets the blade at
// its centre, where turning adds no velocity, and the normal at the instant of impact is the
// planned one.
RobotJoints racketJointVelocity(const TeacherArm& arm, const RobotJoints& q_rad,
                                const Eigen::Vector3d& v_W, double damping = 1e-3);

// The teacher's choices and their human-like spread (all drawn per stroke from the rng).
struct TeacherConfig {
  TeacherArm arm = defaultTeacherArm();
  HitPointOptions hit;
  RacketSolverOptions racket;
  IkOptions ik;
  RobotJoints q_ready_rad = (RobotJoints() << 0.0, 0.95, 0.0, 2.0, 0.0, 0.65, 0.0).finished();
  // Where a person's arm rests before a stroke varies too: the swing starts from the ready
  // posture plus N(0, ready_sd_rad^2) per joint (a demonstration's recorded start).
  double ready_sd_rad = 0.03;
  RobotJoints q_posture_rad = (RobotJoints() << 0.0, 1.2, 0.0, 2.5, 0.0, -0.8, 0.0).finished();
  double posture_sd_rad = 0.05;
  double plane_distance_sd_m = 0.03;
  Eigen::Vector3d target_W{0.0, 0.9, 0.0};  // mean landing point on the opponent's half
  double target_sd_m = 0.12;
  double flight_time_min_s = 0.45, flight_time_max_s = 0.6;
  double swing_min_s = 0.35, swing_max_s = 0.45;  // ready -> hit
  double follow_s = 0.35;  // about the swing: the hit falls mid-stroke, as in people (thesis 2.3.5)
  double back_s = 0.6;
  // A person's strokes differ beyond where they aim (thesis fig. 2.3: six forehand demonstrations
  // of the shoulder yaw, 0.4-0.6 s long, with visibly different amplitudes and shapes). Each is
  // drawn only when non-zero, so a teacher without them draws exactly as before:
  //   timing_sd     tempo: swing and follow-through durations both times exp(timing_sd N(0, 1))
  //                 (0.1 spans about 0.8-1.2x at two sd, the thesis's 0.4-0.6 s);
  //   amplitude_sd  size: the backswing (ready posture - hit posture) and the follow-through
  //                 travel both times 1 + amplitude_sd N(0, 1);
  //   noise_sd_rad  shape: per joint, on the swing and on the follow-through, a bump
  //                 e sin^4(pi s), s the segment's phase, e ~ N(0, noise_sd_rad^2). The bump and
  //                 its first three derivatives vanish at the segment's ends, so the hit (pose
  //                 and velocity) and the joins are unchanged: the path between them differs.
  double timing_sd = 0.0;
  double amplitude_sd = 0.0;
  double noise_sd_rad = 0.0;
  double control_dt_s = 0.002;
};

struct TeacherStroke {
  HitPoint hit;
  RacketSolution racket;
  Eigen::Vector3d target_W;
  Eigen::Vector3d p_WRacket_m;  // racket centre at the hit: ball centre - (r + offset) n
  RobotJoints q_hit_rad, qd_hit_radps;
  IkResult ik;
  double t_start_s = 0.0;
  RobotJoints q_start_rad;  // the jittered ready posture the swing starts from, at rest
  JointTrajectory trajectory;
};

// Plans one stroke for the ball in state `ball` at time now_s with the arm at `robot` (its state
// then). The arm first moves from its state to a jittered ready posture (ready_sd_rad), rests,
// and swings from there at t_start_s. nullopt if the ball is not hittable (no hit point, no
// racket solution, IK fails, or the swing would have to start before the arm is ready).
// face_offset_m: blade centre to face surface.
std::optional<TeacherStroke> planTeacherStroke(const TeacherConfig& config, const BallState& ball,
                                               double now_s, const RobotState& robot,
                                               std::mt19937_64& rng,
                                               double face_offset_m = 0.005);

}  // namespace ttlab::policies
