// The ProMP table tennis policy of the thesis, Algorithm 5 (section 2.4.3), as a non-blocking state
// machine (policies/policy.h):
//   2: move to the ProMP's initial state (its mean at z = 0);
//   3: wait until `min_observations` valid ball observations have arrived;
//   4-9: plan: forecast the ball distribution with the configured BallForecaster, choose the start
//        time t0 (and the duration T among the candidates) maximising the hitting likelihood
//        H(t0, T) of eq. 2.16 under the hitting-time prior, and condition the ProMP in task space
//        (Algorithm 3) on the ball's distribution at the most likely hitting phase. With
//        re-planning this repeats whenever the planner is free and observations arrived since
//        its last cycle (at most every replan_interval_s); without it the first plan is the only
//        one (the robot "closes its eyes"). Planning ends when t0 arrives: the t0 search starts
//        when the plan takes effect, so the optimum sits at "now" exactly when the movement must
//        start;
//   10: condition the planned ProMP in joint space on the measured q and qd at the current phase;
//   11: execute its mean trajectory, then return to the initial state.
// One addition to line 8: before the task-space conditioning, the ProMP is conditioned on the
// arm's present joint positions at the movement's start phase (the arm rests there until t0).
// Line 10 then changes the plan only by what the arm moved since, so the hit that line 8 adapted
// survives; in the other order (line 8 on promp0, then line 10 alone) the start conditioning
// pulls the racket off the ball through the same correlated weights. Both start conditionings
// use the learned Sigma_y (eqs. 2.9-2.10, no artificial accuracy), on positions only: a ProMP
// with few basis functions has a non-zero mean velocity at z = 0 even when every demonstration
// starts at rest, and conditioning that to the arm's zero velocity distorts the whole movement.
//
// Planning takes time: a planning cycle started at `now` (on the observations received by then)
// takes effect only at now + planning_time_s, and no other cycle starts meanwhile (one planner).
// Until then the previous plan stays in force, and the new plan's t0 is searched from the time it
// takes effect, since a movement cannot start before it is planned. planning_time_s is a fixed
// number (not the measured wall clock), so runs stay deterministic.
//
// Safety as the thesis: if log H of the plan that would be executed (computed before
// conditioning) is below `log_likelihood_threshold`, the robot does not move for this ball.
// One addition, the keep-out check: the trajectory about to be sent (line 11, the return
// included) is swept, sample by sample, with the racket's collision boxes placed by the task
// frame's pose; if one comes within keep_out_margin_m of a keep-out box (the table top, the net),
// the robot does not move either. The likelihood cannot see the table: with a 5.7 m/s gun the
// ball is hit low just beyond the end line, and 13 of 200 accepted strokes on the development
// seed swung the blade's lower edge into the table's end face before the hit.
//
// Frames and units: SI; ball and racket positions in the world frame W of the kinematics; times
// on the robot's clock. The kinematics' task point is the racket centre.
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "core/forecast/ball_forecaster.h"
#include "core/kinematics/box_overlap.h"
#include "core/kinematics/forward_kinematics.h"
#include "core/promp/promp_hitting_likelihood.h"
#include "core/promp/promp.h"
#include "core/promp/promp_task_space.h"
#include "policies/policy.h"

namespace ttlab::policies {

struct ProMPPolicyConfig {
  bool replanning = true;
  HittingOptions hitting;  // hit-time prior: uniform or Gaussian z ~ N(0.5, 0.1)
  // Safety: log H below this and the robot stays where it is (log of 1/m^3).
  double log_likelihood_threshold = -10.0;
  std::vector<double> durations_s{0.6};  // candidate movement durations T
  double t0_horizon_s = 0.8;    // t0 is searched in [now, now + t0_horizon_s]
  double t0_coarse_step_s = 0.02;  // coarse grid of that search (all durations) ...
  double t0_step_s = 0.002;        // ... refined around its optimum at this spacing
  int phase_samples = 51;       // racket distribution table over z (eq. 2.16 quadrature)
  int min_observations = 12;    // valid observations before the first plan
  // With re-planning, the least time between two plans (0: at every new observation; 1/60 s is
  // the thesis's 60 Hz vision rate).
  double replan_interval_s = 0.0;
  // Time from the start of a planning cycle until its plan can be used. The runner's default is
  // the forecaster's BM_ReplanCycle median rounded up (experiments/lab/policy_forecasters.h).
  double planning_time_s = 0.0;
  double forecast_dt_s = 1.0 / 180.0;
  int forecast_samples = 0;     // whole-trajectory samples asked of the forecaster (TVAE: 30)
  double ball_cov_floor_m2 = 1e-6;  // added to the ball covariance (keeps Algorithm 3 well posed)
  // Execute once the optimal t0 is within this of now (one camera period).
  double start_tolerance_s = 1.0 / 180.0;
  double init_move_s = 1.0;     // shortest duration of the move to the initial state (line 2)
  // The move to the initial state is lengthened (by factors of 1.25) until no joint is faster
  // than max(move_max_speed_radps, its speed at the start) nor accelerates beyond
  // move_max_accel_radps2: the arm may be anywhere, even moving, when a ball is served (half the
  // judge's slowest speed limit, sim/judge.h; an acceleration the controller's torques allow).
  double move_max_speed_radps = 2.0;
  double move_max_accel_radps2 = 30.0;
  double return_s = 0.6;        // duration of the move back to it after a stroke
  double control_dt_s = 0.002;  // sampling of the trajectories sent to the robot (500 Hz)
  // The keep-out check (top of this file), at every control sample. keep_out_W: boxes in W the
  // racket must stay out of (empty: no check). racket_boxes_T: the racket's collision geometry
  // in the kinematics' task frame T (each box's X_FB is X_TB). The margin covers the racket's
  // travel between two samples (<= 1 cm at 5 m/s). Chosen on the development seed 7777 at a
  // 5.7 m/s gun, 200 strokes per margin (configs/fig_2_11.yaml): hit / success / dangerous
  // 0.995 / 0.58 / 0 at 0 m, 0.98 / 0.67 / 0 at 0.015 m, 0.96 / 0.57 / 0 at 0.03 m, 0.885 /
  // 0.56 / 0 at 0.05 m; without the check 0.995 / 0.56 / 0.065.
  std::vector<Eigen::AlignedBox3d> keep_out_W;
  std::vector<OrientedBox> racket_boxes_T;
  double keep_out_margin_m = 0.015;
};

// One planning cycle's result (lines 5-8).
struct HitPlan {
  bool valid = false;          // the forecast and t0 search produced a finite likelihood
  double planned_at_s = 0.0;   // robot time of the cycle
  int observations = 0;        // valid observations used
  double t0_s = 0.0;
  double duration_s = 0.0;
  double log_likelihood = -std::numeric_limits<double>::infinity();  // log H(t0, T)
  double z_hit = 0.0;          // most likely hitting phase
  double t_hit_s = 0.0;        // t0 + z_hit T
  TaskSpaceGaussian ball_at_hit;  // forecast ball distribution at t_hit
  bool conditioned = false;    // Algorithm 3 converged
};

enum class PolicyPhase { kMovingToInit, kWaiting, kPlanning, kExecuting, kDone };

// The trained striking movement and what the policy precomputes from it once (the racket
// distribution over the phase); shared read-only by every policy instance (thread-safe).
class StrikingModel {
 public:
  // promp: joint-space ProMP (7 DoFs); racket_fk: the racket centre kinematics (kept by pointer,
  // must outlive the model).
  StrikingModel(ProMP promp, std::shared_ptr<const ForwardKinematics> racket_fk,
                int phase_samples = 51);
  const ProMP& promp() const { return promp_; }
  const ForwardKinematics& kinematics() const { return *fk_; }
  const RacketPhaseTable& racketTable() const { return table_; }
  RobotJoints initialState() const;  // ProMP mean at z = 0 (rad)

 private:
  ProMP promp_;
  std::shared_ptr<const ForwardKinematics> fk_;
  RacketPhaseTable table_;
};

class ProMPPolicy final : public Policy {
 public:
  ProMPPolicy(std::shared_ptr<const StrikingModel> model,
              std::shared_ptr<const BallForecaster> forecaster, const ProMPPolicyConfig& config,
              std::uint64_t seed);

  std::string name() const override { return "promp"; }
  void reset(RobotInterface& robot) override;
  void update(RobotInterface& robot, BallObserver& observer) override;
  // Until the stroke is sent (or the ball refused for good): no plan is made after t0.
  bool observing() const override {
    return phase_ != PolicyPhase::kExecuting && phase_ != PolicyPhase::kDone;
  }

  // Lines 6-8 for the observations so far, at robot time now_s with the arm in state `robot`
  // (t0 searched from now_s); stores the plan as the one in force and returns it. Public for the
  // benchmark (one re-planning cycle) and the tests.
  const HitPlan& replan(double now_s, std::span<const BallObservation> observations,
                        const RobotState& robot);

  PolicyPhase phase() const { return phase_; }
  const HitPlan& plan() const { return plan_; }
  int planCount() const { return plan_count_; }
  // The executed stroke, if any (lines 10-11); whether the safety threshold refused the plan in
  // force when its t0 came, and whether the keep-out check did (at most one of the two).
  bool executed() const { return executed_; }
  bool refused() const { return refused_; }
  bool refusedKeepOut() const { return refused_keep_out_; }
  // Strokes the keep-out check refused in this episode (a later plan may still have moved).
  int keepOutRefusals() const { return keep_out_refusals_; }
  const HitPlan& executedPlan() const { return executed_plan_; }
  const ProMP& conditionedProMP() const { return conditioned_; }
  const ProMPPolicyConfig& config() const { return config_; }

 private:
  void execute(RobotInterface& robot);
  // Lines 10-11 into stroke_: the conditioned mean from the arm's state s to the movement's end,
  // then the return to the initial state.
  void buildStroke(const RobotState& s);
  // False if a racket box of some sample of stroke_ comes within the margin of a keep-out box.
  bool strokeKeepsOut() const;
  int validObservations() const;
  // Lines 6-8 with t0 searched from t0_min_s >= now_s, into `out` and `conditioned`.
  void plan(double now_s, double t0_min_s, std::span<const BallObservation> observations,
            const RobotState& robot, HitPlan& out, ProMP& conditioned);
  // The steps of plan(): line 6 into ball_ (false: no usable forecast), line 7's t0 and T, and
  // the hitting phase z_hit, t_hit_s and ball_at_hit of a plan with t0_s and duration_s.
  bool forecastBall(double now_s, double t0_min_s, std::span<const BallObservation> observations);
  HitTimeResult searchHitTime(double t0_min_s);
  void mostLikelyHit(HitPlan* plan) const;
  // Starts a planning cycle now; its plan takes effect after planning_time_s.
  void startPlanning(double now_s, const RobotState& robot);
  // Puts a finished cycle's plan in force; true if one did.
  bool finishPlanning(double now_s);

  std::shared_ptr<const StrikingModel> model_;
  std::shared_ptr<const BallForecaster> forecaster_;
  ProMPPolicyConfig config_;
  std::mt19937_64 rng_;
  PolicyPhase phase_ = PolicyPhase::kMovingToInit;
  double init_done_s_ = 0.0;
  std::vector<BallObservation> observations_;
  HitPlan plan_;
  HitPlan pending_plan_;         // the cycle in progress, in force from pending_ready_s_
  bool pending_ = false;
  double pending_ready_s_ = 0.0;
  bool in_force_ = false;               // some cycle's plan is in force
  std::size_t planned_observations_ = 0;  // observations_ seen by the last cycle started
  HitPlan executed_plan_;
  int plan_count_ = 0;
  bool executed_ = false;
  bool refused_ = false;
  bool refused_keep_out_ = false;
  int keep_out_refusals_ = 0;
  // planned_at_s of the plan the check refused (each plan is checked once); NaN: none.
  double keep_out_refused_plan_s_ = std::numeric_limits<double>::quiet_NaN();
  JointTrajectory stroke_;
  ProMP conditioned_;
  ProMP pending_conditioned_;  // the cycle in progress's conditioned ProMP
  ProMP executing_;
  TaskSpaceWorkspace task_ws_;
  BallTrajectoryGaussian ball_;
  HitTimeSearch search_;
};

}  // namespace ttlab::policies
