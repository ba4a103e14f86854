// Tests for policies/teacher_policy.h.
#include "policies/teacher_policy.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/kinematics/wam_kinematics.h"

namespace ttlab::policies {
namespace {

// A gun launch from the far end towards the arm at y < 0 that bounces on the arm's half.
BallState launch(double vy, double vz) {
  BallState b;
  b.p_W = Eigen::Vector3d(0.0, 1.6, 1.0);
  b.v_W = Eigen::Vector3d(0.05, vy, vz);
  return b;
}

TEST(ChooseHitPoint, HitsThePlaneAfterTheBounceOnTheRobotsHalf) {
  const HitPointOptions options;
  const std::optional<HitPoint> hit = chooseHitPoint(launch(-6.0, 1.5), 0.25, options);
  ASSERT_TRUE(hit.has_value());
  const double plane_y = options.p_WShoulder_m.y() + options.plane_distance_m;
  // Linear interpolation of 1 ms samples then an RK4 step: the plane to well under 1 mm.
  EXPECT_NEAR(hit->ball.p_W.y(), plane_y, 1e-3);
  EXPECT_LT(hit->ball.v_W.y(), 0.0);  // still coming
  EXPECT_GT(hit->t_s, 0.25);          // absolute time, after now
  // The same flight simulated independently passes that point at that time (1 ms sampling).
  FlightOptions flight;
  flight.duration_s = hit->t_s - 0.25;
  flight.sample_dt_s = flight.duration_s / 100.0;
  const Flight f = simulateBallFlight(options.ball, options.table, options.table_surface,
                                      launch(-6.0, 1.5), flight);
  ASSERT_EQ(f.table_bounce_times_s.size(), 1u);
  EXPECT_LT(f.table_bounce_points_W[0].y(), 0.0);
  EXPECT_LT((f.samples.back().state.p_W - hit->ball.p_W).norm(), 2e-3);
}

TEST(ChooseHitPoint, BallThatHitsTheNetHasNoHitPoint) {
  // Measured with core's flight: this launch bounces on the gun's half and then hits the net.
  EXPECT_FALSE(chooseHitPoint(launch(-4.0, 0.5), 0.0, HitPointOptions{}).has_value());
}

TEST(SolveRacket, ReturnsTheBallToTheTargetUnderCoresImpulseModel) {
  const HitPointOptions hp;
  for (const auto& [vy, vz] : {std::pair{-6.0, 1.5}, {-7.0, 1.0}, {-5.0, 2.0}}) {
    const std::optional<HitPoint> hit = chooseHitPoint(launch(vy, vz), 0.0, hp);
    ASSERT_TRUE(hit.has_value()) << vy << " " << vz;
    const Eigen::Vector3d target(0.25, 0.85, 0.0);
    const RacketSolverOptions options;
    const std::optional<RacketSolution> sol = solveRacket(hit->ball, target, 0.5, options);
    ASSERT_TRUE(sol.has_value()) << vy << " " << vz;
    EXPECT_NEAR(sol->n_W.norm(), 1.0, 1e-12);
    EXPECT_GT(sol->n_W.y(), 0.5);  // the face looks at the opponent
    // Independent replay: core's bounce with that normal and racket velocity, then core's
    // flight. The solver stops at 1 mm; 3 mm allows the replay's different sampling.
    const BounceResult b = bounce(options.ball, options.racket, hit->ball, sol->n_W,
                                  sol->v_WRacket_mps);
    ASSERT_TRUE(b.applied);
    FlightOptions flight;
    flight.duration_s = 1.5;
    const Flight f = simulateBallFlight(options.ball, options.table, options.table_surface,
                                        b.state, flight);
    ASSERT_FALSE(f.table_bounce_points_W.empty());
    const Eigen::Vector3d land = f.table_bounce_points_W.front();
    EXPECT_LT(std::hypot(land.x() - target.x(), land.y() - target.y()), 3e-3) << vy << " " << vz;
    EXPECT_NEAR(f.table_bounce_times_s.front(), 0.5, 0.01);
    // Over the net, not into it: the landing comes before any net contact.
    bool net_before_landing = false;
    for (const FlightSample& s : f.samples) {
      net_before_landing |= s.net_hit && s.t_s <= f.table_bounce_times_s.front();
    }
    EXPECT_FALSE(net_before_landing);
  }
}

TEST(SolveRacket, UnreachableTargetIsRefused) {
  const std::optional<HitPoint> hit = chooseHitPoint(launch(-6.0, 1.5), 0.0, HitPointOptions{});
  ASSERT_TRUE(hit.has_value());
  // A target behind the robot cannot be reached with the face towards the ball in 0.3 s and
  // landing on the table: the solver reports failure rather than a wrong answer.
  EXPECT_FALSE(solveRacket(hit->ball, Eigen::Vector3d(0.0, -5.0, 0.0), 0.3).has_value());
}

TEST(QuinticSegment, MeetsBothBoundaryStates) {
  JointSample a, b;
  for (int j = 0; j < kRobotDofs; ++j) {
    a.q_rad(j) = 0.1 * j;
    a.qd_radps(j) = -0.2 * j;
    a.qdd_radps2(j) = 0.5;
    b.q_rad(j) = 1.0 - 0.1 * j;
    b.qd_radps(j) = 0.3 * j;
    b.qdd_radps2(j) = -1.0;
  }
  const QuinticSegment seg(a, b, 0.4);
  const JointSample s0 = seg.at(0.0), s1 = seg.at(0.4);
  // Closed-form coefficients: exact to rounding.
  EXPECT_LT((s0.q_rad - a.q_rad).norm() + (s0.qd_radps - a.qd_radps).norm() +
                (s0.qdd_radps2 - a.qdd_radps2).norm(), 1e-12);
  EXPECT_LT((s1.q_rad - b.q_rad).norm() + (s1.qd_radps - b.qd_radps).norm() +
                (s1.qdd_radps2 - b.qdd_radps2).norm(), 1e-9);
  // Velocity is the derivative of position: the central difference errs by h^2/6 times the
  // third derivative, up to ~500 rad/s^3 on this short segment: ~1e-6 at h = 1e-4.
  const double h = 1e-4;
  EXPECT_LT(((seg.at(0.2 + h).q_rad - seg.at(0.2 - h).q_rad) / (2 * h) - seg.at(0.2).qd_radps)
                .norm(), 1e-5);
}

TEST(StrokeTrajectory, PassesThroughTheHitStateAndReturnsToReady) {
  RobotJoints q_ready, q_hit, qd_hit;
  q_ready << 0.0, 0.95, 0.0, 2.0, 0.0, 0.65, 0.0;
  q_hit << 0.4, 0.8, -0.2, 1.6, 0.1, 0.4, 0.0;
  qd_hit << 2.5, -0.5, -0.8, -1.5, 0.3, 0.0, 0.0;
  JointSample start;
  start.q_rad = q_ready;
  const double t_hit = 1.4013;  // between samples on purpose
  const JointTrajectory traj =
      strokeTrajectory(start, 1.0, q_hit, qd_hit, t_hit, 0.25, q_ready, 0.6, 0.002);
  const JointSample at_hit = traj.at(t_hit);
  // Hermite interpolation of the 500 Hz samples of a quintic: ~1e-9 rad, ~1e-5 rad/s.
  EXPECT_LT((at_hit.q_rad - q_hit).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((at_hit.qd_radps - qd_hit).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT((traj.at(t_hit + 0.25).qd_radps).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT((traj.at(10.0).q_rad - q_ready).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(traj.endTime(), 1.0 + 0.4013 + 0.25 + 0.6, 0.002);
  EXPECT_THAT([&] { strokeTrajectory(start, 1.0, q_hit, qd_hit, 1.0, 0.25, q_ready, 0.6, 0.002); },
              testing::ThrowsMessage<std::invalid_argument>(
                  "strokeTrajectory: t_hit_s is 1, expected after t_start_s = 1"));
}

TEST(RacketInverseKinematics, ReachesTheRacketPoseInsideTheLimits) {
  const TeacherConfig config;
  const Eigen::Vector3d n = Eigen::Vector3d(0.05, 0.96, 0.27).normalized();
  for (double x : {-0.1, 0.0, 0.12}) {
    const Eigen::Vector3d p(x, -1.47, 0.92);
    const IkResult ik = racketInverseKinematics(config.arm, p, n, config.q_posture_rad,
                                                config.q_posture_rad, config.ik);
    ASSERT_TRUE(ik.converged) << x;
    // Forward kinematics of the answer, independently of the solver's bookkeeping; tolerances
    // are the solver's stopping criteria.
    Eigen::Vector3d p_got, n_got;
    racketPose(config.arm, ik.q_rad, &p_got, &n_got);
    EXPECT_LT((p_got - p).norm(), config.ik.position_tolerance_m) << x;
    EXPECT_LT((n_got - n).norm(), config.ik.normal_tolerance) << x;
    EXPECT_TRUE((ik.q_rad.array() >= config.arm.q_min_rad.array()).all());
    EXPECT_TRUE((ik.q_rad.array() <= config.arm.q_max_rad.array()).all());
    // The null-space posture preference keeps the elbow family of the posture: no joint more
    // than 0.8 rad from it (the mirrored solution has q1, q5, q7 off by ~1 rad or more).
    EXPECT_LT((ik.q_rad - config.q_posture_rad).cwiseAbs().maxCoeff(), 0.8) << x;
  }
}

TEST(RacketJointVelocity, GivesTheRacketVelocity) {
  const TeacherConfig config;
  const Eigen::Vector3d v(0.1, 1.7, 0.5);
  const RobotJoints qd = racketJointVelocity(config.arm, config.q_posture_rad, v);
  const WamKinematics kin(config.arm.kinematics);
  // J qd = v up to the 1e-3 damping (relative effect ~1e-6 at this well-conditioned posture).
  EXPECT_LT((kin.positionJacobian(config.q_posture_rad) * qd - v).norm(), 1e-4);
}

TEST(PlanTeacherStroke, TrajectoryPutsTheRacketOnTheBallWithThePlannedVelocity) {
  const TeacherConfig config;
  std::mt19937_64 rng(9);
  RobotState robot;
  robot.q_rad = config.q_ready_rad;
  const std::optional<TeacherStroke> stroke =
      planTeacherStroke(config, launch(-6.2, 1.5), 0.0, robot, rng);
  ASSERT_TRUE(stroke.has_value());
  const double t = stroke->hit.t_s;
  const JointSample at_hit = stroke->trajectory.at(t);
  Eigen::Vector3d p, n;
  racketPose(config.arm, at_hit.q_rad, &p, &n);
  // IK tolerance plus the Hermite interpolation of 500 Hz samples (~1e-7 rad).
  EXPECT_LT((p - stroke->p_WRacket_m).norm(), 1e-3);
  EXPECT_LT((n - stroke->racket.n_W).norm(), 3e-3);
  // The ball centre is one radius plus the face offset in front of the face.
  EXPECT_NEAR((stroke->hit.ball.p_W - p).dot(n), 0.025, 1e-3);
  const WamKinematics kin(config.arm.kinematics);
  EXPECT_LT((kin.positionJacobian(at_hit.q_rad) * at_hit.qd_radps -
             stroke->racket.v_WRacket_mps).norm(), 1e-3);
  // The trajectory starts at the robot's state and ends at rest in the ready posture.
  EXPECT_LT((stroke->trajectory.at(0.0).q_rad - robot.q_rad).norm(), 1e-12);
  EXPECT_LT((stroke->trajectory.at(stroke->trajectory.endTime()).q_rad - config.q_ready_rad)
                .norm(), 1e-9);
  // Same seed, same stroke: the variability comes from the rng only.
  std::mt19937_64 rng2(9);
  const std::optional<TeacherStroke> again =
      planTeacherStroke(config, launch(-6.2, 1.5), 0.0, robot, rng2);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->q_hit_rad, stroke->q_hit_rad);
}

TEST(PlanTeacherStroke, HumanVariabilityChangesThePathButNotTheHit) {
  TeacherConfig consistent;
  TeacherConfig human = consistent;
  human.timing_sd = 0.1;
  human.amplitude_sd = 0.1;
  human.noise_sd_rad = 0.05;
  RobotState robot;
  robot.q_rad = consistent.q_ready_rad;
  std::mt19937_64 rng_a(9), rng_b(9);
  const auto a = planTeacherStroke(consistent, launch(-6.2, 1.5), 0.0, robot, rng_a);
  const auto b = planTeacherStroke(human, launch(-6.2, 1.5), 0.0, robot, rng_b);
  ASSERT_TRUE(a.has_value());
  ASSERT_TRUE(b.has_value());
  // The same draws come first, so both aim at the same hit: pose and velocity at the hit time
  // agree to the 500 Hz sampling's interpolation error (~1e-7 rad, 1e-4 rad/s; the bumps and
  // their derivatives vanish at the hit).
  EXPECT_EQ(a->hit.t_s, b->hit.t_s);
  const JointSample ha = a->trajectory.at(a->hit.t_s), hb = b->trajectory.at(b->hit.t_s);
  EXPECT_LT((ha.q_rad - hb.q_rad).norm(), 1e-6);
  EXPECT_LT((ha.qd_radps - hb.qd_radps).norm(), 1e-3);
  // ... but the swing starts at another time and from another posture, and its path differs
  // mid-swing by far more than round-off (the draws' scale is 0.05 rad).
  EXPECT_NE(a->t_start_s, b->t_start_s);
  EXPECT_GT((a->q_start_rad - b->q_start_rad).norm(), 1e-3);
  const double mid_a = 0.5 * (a->t_start_s + a->hit.t_s), mid_b = 0.5 * (b->t_start_s + b->hit.t_s);
  EXPECT_GT((a->trajectory.at(mid_a).q_rad - b->trajectory.at(mid_b).q_rad).norm(), 1e-3);
  // The extra terms draw only when switched on (16 normals here), so the streams part after.
  EXPECT_NE(rng_a(), rng_b());
}

TEST(StrokeTrajectory, ShapeBumpsKeepTheJoinsSmooth) {
  JointSample start;
  start.q_rad = RobotJoints::Constant(0.1);
  const RobotJoints q_hit = RobotJoints::Constant(0.5), qd_hit = RobotJoints::Constant(2.0);
  const RobotJoints q_ready = RobotJoints::Zero();
  const RobotJoints bump = RobotJoints::Constant(0.05);
  const JointTrajectory plain =
      strokeTrajectory(start, 0.0, q_hit, qd_hit, 0.4, 0.3, q_ready, 0.6, 0.002);
  const JointTrajectory bumped = strokeTrajectory(start, 0.0, q_hit, qd_hit, 0.4, 0.3, q_ready,
                                                  0.6, 0.002, 1.0, bump, -bump);
  // At the start, the hit (t = 0.4 s) and the end of the follow-through (0.7 s) the bumps and their
  // first derivatives are zero: equal up to the samples' interpolation error.
  for (double t : {0.0, 0.4, 0.7}) {
    EXPECT_LT((plain.at(t).q_rad - bumped.at(t).q_rad).norm(), 1e-6) << t;
    EXPECT_LT((plain.at(t).qd_radps - bumped.at(t).qd_radps).norm(), 1e-3) << t;
  }
  // Mid-swing the bump is at its peak e sin^4(pi/2) = e; mid follow-through it is -e.
  EXPECT_NEAR(bumped.at(0.2).q_rad(0) - plain.at(0.2).q_rad(0), 0.05, 1e-6);
  EXPECT_NEAR(bumped.at(0.55).q_rad(0) - plain.at(0.55).q_rad(0), -0.05, 1e-6);
}

}  // namespace
}  // namespace ttlab::policies
