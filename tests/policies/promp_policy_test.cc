// Tests for policies/promp_policy.h.
#include "policies/promp_policy.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/forecast/physics_forecaster.h"
#include "core/kinematics/wam_kinematics.h"
#include "tests/policies/policy_test_util.h"

namespace ttlab::policies {
namespace {

using testing_util::MockObserver;
using testing_util::MockRobot;

std::shared_ptr<const StrikingModel> trainedModel() {
  static const std::shared_ptr<const StrikingModel> model = [] {
    const std::vector<Demonstration> demos = testing_util::teacherDemonstrations(8, 11);
    // 8 RBFs: the stroke (rest, fast hit, stop) is not representable with 3 (see README).
    BasisConfig basis;
    basis.num_rbf = 8;
    basis.rbf_width = 0.1;
    const ProMP promp = learnProMP(BasisFunctions(basis), demos);
    const TeacherArm arm = defaultTeacherArm();
    return std::make_shared<const StrikingModel>(
        promp, std::make_shared<const WamKinematics>(arm.kinematics));
  }();
  return model;
}

struct Episode {
  MockRobot robot;
  MockObserver observer;
  ProMPPolicy policy;
};

// Runs one ball: the policy is updated every 2 ms control tick for 3 s; the ball is launched at
// t = 1.2 s, after the move to the initial state.
struct EpisodeResult {
  std::vector<HitPlan> plans;  // every plan that came into force, in order
  int cycles = 0;              // planning cycles started
  // Least time between a plan's cycle start and a tick it was in force at.
  double min_plan_lag_s = std::numeric_limits<double>::infinity();
  bool executed = false;
  bool refused = false;
  bool refused_keep_out = false;
  int keep_out_refusals = 0;
  double racket_ball_distance_at_hit_m = std::numeric_limits<double>::infinity();
  RobotState state_at_execution;
  JointTrajectory executed_trajectory;
  HitPlan executed_plan;
};

// forecaster: "physics" (core's PhysicsForecaster on the observations) or "mock" (the truth with
// a 15 cm bias at 12 observations that shrinks as 1/n).
EpisodeResult runEpisode(const ProMPPolicyConfig& config, std::uint64_t seed,
                         const std::string& forecaster = "mock") {
  const std::shared_ptr<const StrikingModel> model = trainedModel();
  std::mt19937_64 rng(seed);
  const BallState launch = testing_util::testLaunch(rng);
  MockRobot robot(model->initialState() + RobotJoints::Constant(0.05));
  MockObserver observer(robot, launch, 1.2, 0.005, seed);
  std::shared_ptr<const BallForecaster> model_of_ball;
  if (forecaster == "physics") {
    model_of_ball = std::make_shared<const PhysicsForecaster>();
  } else {
    model_of_ball = std::make_shared<const testing_util::MockForecaster>(
        observer, Eigen::Vector3d(0.1, 0.1, -0.05), 0.03);
  }
  ProMPPolicy policy(model, model_of_ball, config, seed);
  policy.reset(robot);
  EpisodeResult result;
  double last_planned_at_s = -1.0;
  std::size_t sent_before = 0;
  for (int tick = 0; tick < 1500; ++tick) {
    sent_before = robot.sent().size();
    const RobotState before = robot.state();
    policy.update(robot, observer);
    if (policy.planCount() > 0 && policy.plan().planned_at_s != last_planned_at_s &&
        policy.plan().observations > 0) {
      last_planned_at_s = policy.plan().planned_at_s;
      result.plans.push_back(policy.plan());
    }
    if (!result.plans.empty()) {
      result.min_plan_lag_s = std::min(result.min_plan_lag_s, robot.time() - policy.plan().planned_at_s);
    }
    if (robot.sent().size() > sent_before && policy.executed() && !result.executed) {
      result.executed = true;
      result.state_at_execution = before;
      result.executed_trajectory = robot.sent().back();
      result.executed_plan = policy.executedPlan();
    }
    robot.advance(0.002);
  }
  result.refused = policy.refused();
  result.refused_keep_out = policy.refusedKeepOut();
  result.keep_out_refusals = policy.keepOutRefusals();
  result.cycles = policy.planCount();
  if (result.executed) {
    const TeacherArm arm = defaultTeacherArm();
    const WamKinematics kin(arm.kinematics);
    // Closest approach of racket centre and true ball over the movement.
    for (double t = result.executed_plan.t0_s;
         t <= result.executed_plan.t0_s + result.executed_plan.duration_s; t += 0.001) {
      const double d = (kin.position(result.executed_trajectory.at(t).q_rad) -
                        observer.truth(t)).norm();
      result.racket_ball_distance_at_hit_m = std::min(result.racket_ball_distance_at_hit_m, d);
    }
  }
  return result;
}

ProMPPolicyConfig baseConfig() {
  ProMPPolicyConfig c;
  c.durations_s = {0.6, 0.65, 0.7};
  c.log_likelihood_threshold = -1e9;  // no safety refusal unless a test asks for it
  return c;
}

TEST(ProMPPolicy, ReplanningExecutesAStrokeThatMeetsTheBall) {
  ProMPPolicyConfig config = baseConfig();
  config.replanning = true;
  const EpisodeResult r = runEpisode(config, 3, "physics");
  ASSERT_TRUE(r.executed);
  EXPECT_GT(r.plans.size(), 10u);
  EXPECT_GT(r.executed_plan.observations, r.plans.front().observations);
  // Line 10: the executed trajectory starts at the measured joint state, up to the learned
  // Sigma_y the conditioning uses (its largest sd here is ~2e-3 rad).
  const JointSample start = r.executed_trajectory.at(r.executed_trajectory.startTime());
  EXPECT_LT((start.q_rad - r.state_at_execution.q_rad).cwiseAbs().maxCoeff(), 1e-2);
  // The racket centre passes within 5 cm of the true ball centre (the blade radius is 7.6 cm).
  // What remains is the spin-free physics forecaster's error after the table bounce, which
  // gives the ball topspin: 0.5-3.5 cm over the seeds tried here.
  EXPECT_LT(r.racket_ball_distance_at_hit_m, 0.05);
}

TEST(ProMPPolicy, WithoutReplanningPlansOnce) {
  ProMPPolicyConfig config = baseConfig();
  config.replanning = false;
  const EpisodeResult r = runEpisode(config, 3, "physics");
  ASSERT_TRUE(r.executed);
  EXPECT_EQ(r.plans.size(), 1u);
  EXPECT_EQ(r.executed_plan.observations, config.min_observations);
}

TEST(ProMPPolicy, ReplanningUpdatesThePlanAndMeetsTheBall) {
  // The mock forecast is 19 cm off at the first plan and improves as 1/n: planning once keeps
  // that error (less the ProMP's compromise with it), re-planning follows the improving forecast.
  double with = 0.0, without = 0.0;
  for (std::uint64_t seed : {21, 22, 23, 24}) {
    ProMPPolicyConfig config = baseConfig();
    config.replanning = true;
    const EpisodeResult a = runEpisode(config, seed);
    config.replanning = false;
    const EpisodeResult b = runEpisode(config, seed);
    ASSERT_TRUE(a.executed && b.executed) << seed;
    // Every re-plan used more observations than the one before, and the plan moved.
    for (std::size_t i = 1; i < a.plans.size(); ++i) {
      EXPECT_GE(a.plans[i].observations, a.plans[i - 1].observations);
    }
    EXPECT_GT((a.executed_plan.ball_at_hit.mean - a.plans.front().ball_at_hit.mean).norm(), 0.05);
    with += a.racket_ball_distance_at_hit_m;
    without += b.racket_ball_distance_at_hit_m;
  }
  // What remains is the mock's bias at the last plan, 19 cm x 12 / n with n ~ 65: ~3.5 cm.
  EXPECT_LT(with / 4, 0.035);
  EXPECT_LT(with, 0.5 * without);
}

TEST(ProMPPolicy, APlanTakesEffectOnlyAfterItsPlanningTime) {
  ProMPPolicyConfig config = baseConfig();
  config.replanning = true;
  const EpisodeResult instant = runEpisode(config, 3, "physics");
  config.planning_time_s = 0.01;  // five control ticks
  const EpisodeResult slow = runEpisode(config, 3, "physics");
  ASSERT_TRUE(instant.executed && slow.executed);
  // Without planning time a plan is in force at the tick that started it.
  EXPECT_EQ(instant.min_plan_lag_s, 0.0);
  // With it, never before planning_time_s has passed (ticks are 2 ms, so exactly 10 ms is
  // reachable; 1e-9 for the clock's rounding), and no movement starts before it was planned.
  EXPECT_GE(slow.min_plan_lag_s, 0.01 - 1e-9);
  EXPECT_GE(slow.executed_plan.t0_s, slow.executed_plan.planned_at_s + 0.01 - 1e-9);
  // One planner: cycles do not overlap, so at most one starts per 10 ms while one runs per new
  // observation (180 Hz) without planning time.
  EXPECT_LT(slow.cycles, instant.cycles);
  const double planning_span_s = slow.executed_plan.planned_at_s - slow.plans.front().planned_at_s;
  EXPECT_LE(slow.plans.size(), planning_span_s / 0.01 + 1.0 + 1e-9);
  // And the stroke still meets the ball (as ReplanningExecutesAStrokeThatMeetsTheBall).
  EXPECT_LT(slow.racket_ball_distance_at_hit_m, 0.05);
}

TEST(ProMPPolicy, RefusesBelowTheLikelihoodThreshold) {
  ProMPPolicyConfig config = baseConfig();
  config.log_likelihood_threshold = 1e9;
  for (bool replanning : {false, true}) {
    config.replanning = replanning;
    const EpisodeResult r = runEpisode(config, 3);
    EXPECT_FALSE(r.executed);
    EXPECT_TRUE(r.refused);
    EXPECT_FALSE(r.plans.empty());
  }
  // The same ball with a threshold just below the plan's likelihood is executed.
  config.replanning = false;
  config.log_likelihood_threshold = -1e9;
  const EpisodeResult open = runEpisode(config, 3);
  ASSERT_TRUE(open.executed);
  config.log_likelihood_threshold = open.executed_plan.log_likelihood - 1e-9;
  EXPECT_TRUE(runEpisode(config, 3).executed);
  config.log_likelihood_threshold = open.executed_plan.log_likelihood + 1e-9;
  EXPECT_FALSE(runEpisode(config, 3).executed);
}

// The keep-out check (policies/promp_policy.h): a 4 cm box on the racket centre's executed path,
// once at the hit and once halfway along the return, refuses every stroke that would sweep it;
// the same box 1 m away changes nothing.
TEST(ProMPPolicy, KeepOutRefusesAStrokeThatSweepsABox) {
  ProMPPolicyConfig config = baseConfig();
  config.replanning = false;  // one plan, one stroke: the refused stroke is the one checked
  const EpisodeResult free_run = runEpisode(config, 3, "physics");
  ASSERT_TRUE(free_run.executed);
  const TeacherArm arm = defaultTeacherArm();
  const WamKinematics kin(arm.kinematics);
  const HitPlan& plan = free_run.executed_plan;
  const double t_return_mid = plan.t0_s + plan.duration_s + 0.5 * config.return_s;
  OrientedBox blade;
  blade.half_extents_m = Eigen::Vector3d(0.0674, 0.0674, 0.005);
  config.racket_boxes_T = {blade};
  for (const double t_s : {plan.t_hit_s, t_return_mid}) {
    const Eigen::Vector3d p_W = kin.position(free_run.executed_trajectory.at(t_s).q_rad);
    const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.02);
    config.keep_out_W = {Eigen::AlignedBox3d(p_W - half, p_W + half)};
    const EpisodeResult r = runEpisode(config, 3, "physics");
    EXPECT_FALSE(r.executed) << "box at t = " << t_s;
    EXPECT_TRUE(r.refused_keep_out);
    EXPECT_FALSE(r.refused);
    EXPECT_EQ(r.keep_out_refusals, 1);
    config.keep_out_W = {Eigen::AlignedBox3d(p_W - half + Eigen::Vector3d(0, 0, 1), p_W + half + Eigen::Vector3d(0, 0, 1))};
    const EpisodeResult away = runEpisode(config, 3, "physics");
    ASSERT_TRUE(away.executed);
    EXPECT_EQ(away.executed_plan.t0_s, plan.t0_s);
    EXPECT_EQ(away.keep_out_refusals, 0);
  }
}

TEST(ProMPPolicy, TheMoveToTheInitialStateKeepsToItsLimitsFromAMovingArm) {
  // A ball served while the arm is still moving back from a stroke: 0.8 rad from the initial
  // state, at 3 rad/s. A 50 ms move from there (the configs' init_move_s) would need hundreds of
  // rad/s^2; the policy lengthens it until it keeps to its limits.
  const std::shared_ptr<const StrikingModel> model = trainedModel();
  ProMPPolicyConfig config = baseConfig();
  config.init_move_s = 0.05;
  RobotJoints q = model->initialState();
  q(1) -= 0.8;
  class MovingRobot final : public RobotInterface {
   public:
    explicit MovingRobot(const RobotJoints& q) : q_(q) {}
    double time() const override { return 0.0; }
    RobotState state() const override {
      RobotState s{0.0, q_, RobotJoints::Zero()};
      s.qd_radps(1) = -3.0;  // still moving away
      return s;
    }
    void sendTrajectory(const JointTrajectory& trajectory) override { sent = trajectory; }
    JointTrajectory sent;

   private:
    RobotJoints q_;
  } robot(q);
  ProMPPolicy policy(model, std::make_shared<const PhysicsForecaster>(), config, 1);
  policy.reset(robot);
  const JointTrajectory& move = robot.sent;
  ASSERT_FALSE(move.empty());
  EXPECT_GT(move.endTime(), 0.05);
  for (const JointSample& x : move.samples()) {
    // Speeds within max(limit, the starting speed); 1e-9 for rounding.
    EXPECT_LE(x.qd_radps.cwiseAbs().maxCoeff(), 3.0 + 1e-9);
    EXPECT_LE(x.qd_radps.cwiseAbs()(0), config.move_max_speed_radps + 1e-9);
    EXPECT_LE(x.qdd_radps2.cwiseAbs().maxCoeff(), config.move_max_accel_radps2 + 1e-9);
  }
  // It ends at the initial state, at rest.
  EXPECT_LT((move.samples().back().q_rad - model->initialState()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(move.samples().back().qd_radps.cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ProMPPolicy, RejectsBadConfiguration) {
  ProMPPolicyConfig config = baseConfig();
  config.durations_s = {};
  EXPECT_THAT([&] {
    ProMPPolicy(trainedModel(), std::make_shared<const PhysicsForecaster>(), config, 1);
  }, testing::ThrowsMessage<std::invalid_argument>("ProMPPolicy: durations_s is empty"));
}

}  // namespace
}  // namespace ttlab::policies
