#include "policies/promp_policy.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/check.h"
#include "core/gaussian.h"
#include "policies/teacher_policy.h"

namespace ttlab::policies {
namespace {

constexpr double kMinusInf = -std::numeric_limits<double>::infinity();

// Ball distribution at t by linear interpolation of the forecast (false outside its span).
bool ballAt(const BallTrajectoryGaussian& ball, double t, TaskSpaceGaussian* out) {
  const auto& ts = ball.t_s;
  if (ts.empty() || t < ts.front() || t > ts.back()) return false;
  const auto it = std::upper_bound(ts.begin(), ts.end(), t);
  if (it == ts.end()) {
    out->mean = ball.mean_W.back();
    out->cov = ball.cov_W.back();
    return true;
  }
  const std::size_t j = static_cast<std::size_t>(it - ts.begin());
  const double w = (t - ts[j - 1]) / (ts[j] - ts[j - 1]);
  out->mean = (1 - w) * ball.mean_W[j - 1] + w * ball.mean_W[j];
  out->cov = (1 - w) * ball.cov_W[j - 1] + w * ball.cov_W[j];
  return true;
}

double logPrior(double z, const HittingOptions& o) {
  if (o.prior == HitTimePrior::kUniform) return 0.0;
  const double u = (z - o.prior_mean_z) / o.prior_sd_z;
  return -0.5 * (kLog2Pi + u * u) - std::log(o.prior_sd_z);
}

// Whether the quintic from `from` to `to` over duration_s keeps to the move limits of `config`
// (sampled at 50 points, enough for a polynomial of degree 5).
bool moveWithinLimits(const JointSample& from, const JointSample& to, double duration_s,
                      const ProMPPolicyConfig& config) {
  const QuinticSegment move(from, to, duration_s);
  const RobotJoints speed_limit =
      from.qd_radps.cwiseAbs().cwiseMax(RobotJoints::Constant(config.move_max_speed_radps));
  constexpr int kSamples = 50;
  for (int k = 0; k <= kSamples; ++k) {
    const JointSample x = move.at(duration_s * k / kSamples);
    if ((x.qd_radps.cwiseAbs().array() > speed_limit.array() + 1e-9).any()) return false;
    if ((x.qdd_radps2.cwiseAbs().array() > config.move_max_accel_radps2).any()) return false;
  }
  return true;
}

}  // namespace

StrikingModel::StrikingModel(ProMP promp, std::shared_ptr<const ForwardKinematics> racket_fk,
                             int phase_samples)
    : promp_(std::move(promp)), fk_(std::move(racket_fk)) {
  TTLAB_CHECK(fk_ != nullptr, "StrikingModel", "racket kinematics is null");
  TTLAB_CHECK(promp_.dofs() == kRobotDofs, "StrikingModel", "ProMP has ", promp_.dofs(),
              " DoFs, expected ", kRobotDofs);
  TTLAB_CHECK(fk_->dofs() == kRobotDofs, "StrikingModel", "kinematics has ", fk_->dofs(),
              " DoFs, expected ", kRobotDofs);
  table_ = racketPhaseTable(promp_, *fk_, phase_samples);
}

RobotJoints StrikingModel::initialState() const {
  return promp_.marginal(0.0).mean;
}

ProMPPolicy::ProMPPolicy(std::shared_ptr<const StrikingModel> model,
                         std::shared_ptr<const BallForecaster> forecaster,
                         const ProMPPolicyConfig& config, std::uint64_t seed)
    : model_(std::move(model)),
      forecaster_(std::move(forecaster)),
      config_(config),
      rng_(seed),
      conditioned_(model_ ? model_->promp() : throw std::invalid_argument(
                                                  "ProMPPolicy: striking model is null")),
      pending_conditioned_(model_->promp()),
      executing_(model_->promp()),
      task_ws_(model_->promp().dofs(), model_->promp().basisSize()) {
  const char* where = "ProMPPolicy";
  TTLAB_CHECK(forecaster_ != nullptr, where, "forecaster is null");
  TTLAB_CHECK(!config_.durations_s.empty(), where, "durations_s is empty");
  for (double d : config_.durations_s) {
    TTLAB_CHECK(d > 0.0, where, "duration ", d, " s, expected > 0");
  }
  TTLAB_CHECK(config_.t0_horizon_s > 0.0 && config_.t0_step_s > 0.0 &&
                  config_.t0_coarse_step_s >= config_.t0_step_s,
              where, "t0_horizon_s is ", config_.t0_horizon_s, ", t0_step_s ", config_.t0_step_s,
              " and t0_coarse_step_s ", config_.t0_coarse_step_s,
              ", expected positive with t0_coarse_step_s >= t0_step_s");
  TTLAB_CHECK(std::isfinite(config_.planning_time_s) && config_.planning_time_s >= 0.0, where,
              "planning_time_s is ", config_.planning_time_s, ", expected >= 0");
  TTLAB_CHECK(config_.move_max_speed_radps > 0.0 && config_.move_max_accel_radps2 > 0.0, where,
              "move_max_speed_radps is ", config_.move_max_speed_radps, " and move_max_accel_radps2 ",
              config_.move_max_accel_radps2, ", expected > 0");
  TTLAB_CHECK(config_.min_observations >= 1, where, "min_observations is ",
              config_.min_observations, ", expected >= 1");
  TTLAB_CHECK(config_.forecast_dt_s > 0.0 && config_.control_dt_s > 0.0, where,
              "forecast_dt_s and control_dt_s must be > 0");
}

void ProMPPolicy::reset(RobotInterface& robot) {
  observations_.clear();
  plan_ = HitPlan{};
  pending_plan_ = HitPlan{};
  pending_ = false;
  in_force_ = false;
  planned_observations_ = 0;
  executed_plan_ = HitPlan{};
  plan_count_ = 0;
  executed_ = false;
  refused_ = false;
  refused_keep_out_ = false;
  keep_out_refusals_ = 0;
  keep_out_refused_plan_s_ = std::numeric_limits<double>::quiet_NaN();
  const RobotState s = robot.state();
  JointSample from;
  from.q_rad = s.q_rad;
  from.qd_radps = s.qd_radps;
  JointSample to;
  to.q_rad = model_->initialState();
  double duration = config_.init_move_s;
  for (int i = 0; i < 40 && !moveWithinLimits(from, to, duration, config_); ++i) duration *= 1.25;
  const QuinticSegment move(from, to, duration);
  JointTrajectory trajectory(s.t_s, config_.control_dt_s);
  const int n = static_cast<int>(std::ceil(duration / config_.control_dt_s)) + 1;
  for (int k = 0; k < n; ++k) trajectory.append(move.at(k * config_.control_dt_s));
  robot.sendTrajectory(trajectory);
  init_done_s_ = s.t_s + duration;
  phase_ = PolicyPhase::kMovingToInit;
}

int ProMPPolicy::validObservations() const {
  int n = 0;
  for (const BallObservation& o : observations_) n += o.valid();
  return n;
}

const HitPlan& ProMPPolicy::replan(double now_s, std::span<const BallObservation> observations,
                                   const RobotState& robot) {
  ++plan_count_;
  plan(now_s, now_s, observations, robot, plan_, conditioned_);
  return plan_;
}

// Line 6: the ball distribution from now over every time a movement could cover, into ball_.
bool ProMPPolicy::forecastBall(double now_s, double t0_min_s,
                               std::span<const BallObservation> observations) {
  const double max_duration =
      *std::max_element(config_.durations_s.begin(), config_.durations_s.end());
  ForecastGrid grid;
  grid.t0_s = now_s;
  grid.dt_s = config_.forecast_dt_s;
  grid.num_steps =
      static_cast<int>(
          std::ceil((t0_min_s - now_s + config_.t0_horizon_s + max_duration) / grid.dt_s)) + 1;
  BallForecast forecast;
  try {
    forecast = forecaster_->forecast(observations, grid, config_.forecast_samples, rng_);
  } catch (const std::invalid_argument&) {
    // Unusable input for this model (e.g. too few valid observations yet): no plan this cycle.
    return false;
  }
  const int steps = forecast.numSteps();
  ball_.t_s.resize(steps);
  ball_.mean_W.resize(steps);
  ball_.cov_W.resize(steps);
  for (int k = 0; k < steps; ++k) {
    ball_.t_s[k] = forecast.t_s[k];
    ball_.mean_W[k] = forecast.mean_WBall_m[k];
    ball_.cov_W[k] =
        forecast.cov_WBall_m2[k] + config_.ball_cov_floor_m2 * Eigen::Matrix3d::Identity();
  }
  return steps >= 2;
}

// Line 7: t0 (and T) maximising the hitting likelihood, searched from t0_min_s on.
// Coarse grid over every duration, then a fine grid around the coarse optimum with its duration:
// log H is smooth in t0 on the scale of the coarse step (the ball moves ~7 cm in 20 ms while the
// racket distribution is a few cm wide), at a tenth of the cost of the fine grid everywhere.
HitTimeResult ProMPPolicy::searchHitTime(double t0_min_s) {
  search_.durations_s = config_.durations_s;
  search_.t0_min_s = t0_min_s;
  search_.t0_max_s = t0_min_s + config_.t0_horizon_s;
  search_.t0_steps = static_cast<int>(std::ceil(config_.t0_horizon_s / config_.t0_coarse_step_s)) + 1;
  const HitTimeResult coarse =
      maximiseHittingLikelihood(model_->racketTable(), ball_, search_, config_.hitting);
  search_.durations_s.assign(1, coarse.duration_s);
  search_.t0_min_s = std::max(t0_min_s, coarse.t0_s - config_.t0_coarse_step_s);
  search_.t0_max_s =
      std::min(t0_min_s + config_.t0_horizon_s, coarse.t0_s + config_.t0_coarse_step_s);
  search_.t0_steps =
      static_cast<int>(std::ceil((search_.t0_max_s - search_.t0_min_s) / config_.t0_step_s)) + 1;
  HitTimeResult best =
      maximiseHittingLikelihood(model_->racketTable(), ball_, search_, config_.hitting);
  if (!(best.log_likelihood >= coarse.log_likelihood)) best = coarse;
  return best;
}

// The most likely hitting phase of plan's t0 and T: the largest term of eq. 2.16's integrand.
void ProMPPolicy::mostLikelyHit(HitPlan* plan) const {
  const RacketPhaseTable& table = model_->racketTable();
  double best_term = kMinusInf;
  TaskSpaceGaussian ball_at;
  for (std::size_t i = 0; i < table.z.size(); ++i) {
    if (!ballAt(ball_, plan->t0_s + table.z[i] * plan->duration_s, &ball_at)) continue;
    const double term = logHitDensity(ball_at, table.racket[i]) + logPrior(table.z[i], config_.hitting);
    if (term > best_term) {
      best_term = term;
      plan->z_hit = table.z[i];
      plan->ball_at_hit = ball_at;
    }
  }
  plan->t_hit_s = plan->t0_s + plan->z_hit * plan->duration_s;
}

void ProMPPolicy::plan(double now_s, double t0_min_s, std::span<const BallObservation> observations,
                       const RobotState& robot, HitPlan& out, ProMP& conditioned) {
  HitPlan plan;
  plan.planned_at_s = now_s;
  for (const BallObservation& o : observations) plan.observations += o.valid();
  if (!forecastBall(now_s, t0_min_s, observations)) {
    out = plan;
    return;
  }
  const HitTimeResult best = searchHitTime(t0_min_s);
  plan.t0_s = best.t0_s;
  plan.duration_s = best.duration_s;
  plan.log_likelihood = best.log_likelihood;
  if (!std::isfinite(best.log_likelihood)) {
    out = plan;
    return;
  }
  plan.valid = true;
  mostLikelyHit(&plan);
  // Line 8: condition the racket on the ball at the hitting phase (Algorithm 3), after pinning
  // the start to the robot's present state (see the header).
  const double T = plan.duration_s;
  const double z_start = std::clamp((now_s - plan.t0_s) / T, 0.0, 1.0);
  model_->promp().conditionJoint(z_start, Derivative::kPosition, T, robot.q_rad, task_ws_.joint,
                                 conditioned);
  const LaplaceInfo info = conditionTaskSpace(conditioned, model_->kinematics(), plan.z_hit,
                                              plan.ball_at_hit.mean, plan.ball_at_hit.cov,
                                              task_ws_, conditioned);
  plan.conditioned = info.converged;
  out = plan;
}

void ProMPPolicy::startPlanning(double now_s, const RobotState& robot) {
  ++plan_count_;
  planned_observations_ = observations_.size();
  plan(now_s, now_s + config_.planning_time_s, observations_, robot, pending_plan_,
       pending_conditioned_);
  pending_ = true;
  pending_ready_s_ = now_s + config_.planning_time_s;
}

bool ProMPPolicy::finishPlanning(double now_s) {
  if (!pending_ || now_s < pending_ready_s_ - 1e-12) return false;
  pending_ = false;
  plan_ = pending_plan_;
  std::swap(conditioned_, pending_conditioned_);
  in_force_ = true;
  return true;
}



void ProMPPolicy::update(RobotInterface& robot, BallObserver& observer) {
  observer.poll(&observations_);
  const double now = robot.time();
  switch (phase_) {
    case PolicyPhase::kMovingToInit:
      if (now < init_done_s_) return;
      phase_ = PolicyPhase::kWaiting;
      [[fallthrough]];
    case PolicyPhase::kWaiting:
      // Line 3: block until the vision system has seen the ball often enough.
      if (validObservations() < config_.min_observations) return;
      phase_ = PolicyPhase::kPlanning;
      startPlanning(now, robot.state());
      finishPlanning(now);
      break;
    case PolicyPhase::kPlanning:
      finishPlanning(now);
      // The planner is free and has observations its last cycle did not see.
      if (config_.replanning && !pending_ && observations_.size() > planned_observations_ &&
          now - pending_plan_.planned_at_s >= config_.replan_interval_s - 1e-12) {
        startPlanning(now, robot.state());
        finishPlanning(now);
      }
      break;
    case PolicyPhase::kExecuting:
      if (now >= executed_plan_.t0_s + executed_plan_.duration_s + config_.return_s) {
        phase_ = PolicyPhase::kDone;
      }
      return;
    case PolicyPhase::kDone:
      return;
  }
  if (!in_force_) return;  // the first cycle is still planning
  if (!plan_.valid) {
    // Without re-planning the one plan failed: the robot does not move for this ball.
    if (!config_.replanning) {
      refused_ = true;
      phase_ = PolicyPhase::kDone;
    }
    return;
  }
  // Line 9: plan until t0 arrives.
  if (plan_.t0_s > now + config_.start_tolerance_s) return;
  // Safety (section 2.3.5): below the threshold the robot does not move. With re-planning the
  // next observations may still give a plan above it.
  if (!hittingIsSafe(plan_.log_likelihood, config_.log_likelihood_threshold)) {
    refused_ = true;
    refused_keep_out_ = false;
    if (!config_.replanning) phase_ = PolicyPhase::kDone;
    return;
  }
  refused_ = false;
  execute(robot);
}

void ProMPPolicy::execute(RobotInterface& robot) {
  // The plan in force is the one the check refused: the arm has not moved, so neither has the
  // stroke it would give. Re-planning may bring another.
  if (plan_.planned_at_s == keep_out_refused_plan_s_) return;
  buildStroke(robot.state());
  if (!strokeKeepsOut()) {
    refused_keep_out_ = true;
    ++keep_out_refusals_;
    keep_out_refused_plan_s_ = plan_.planned_at_s;
    if (!config_.replanning) phase_ = PolicyPhase::kDone;
    return;
  }
  refused_keep_out_ = false;
  robot.sendTrajectory(stroke_);
  executed_ = true;
  executed_plan_ = plan_;
  phase_ = PolicyPhase::kExecuting;
}

bool ProMPPolicy::strokeKeepsOut() const {
  if (config_.keep_out_W.empty()) return true;
  for (const JointSample& sample : stroke_.samples()) {
    const Eigen::Isometry3d X_WT = model_->kinematics().taskPose(sample.q_rad);
    for (const OrientedBox& box_T : config_.racket_boxes_T) {
      const OrientedBox box_W{X_WT * box_T.X_FB, box_T.half_extents_m};
      const OrientedBox grown = inflated(box_W, config_.keep_out_margin_m);
      for (const Eigen::AlignedBox3d& keep_out : config_.keep_out_W) {
        if (boxesOverlap(grown, keep_out)) return false;
      }
    }
  }
  return true;
}

void ProMPPolicy::buildStroke(const RobotState& s) {
  // Line 10: start from the measured joint state at the current phase.
  const double T = plan_.duration_s;
  const double z_now = std::clamp((s.t_s - plan_.t0_s) / T, 0.0, 1.0);
  conditioned_.conditionJoint(z_now, Derivative::kPosition, T, s.q_rad, task_ws_.joint,
                              executing_);
  // Line 11: the mean trajectory from now to the end of the movement, then back to the start.
  JointTrajectory& trajectory = stroke_;
  trajectory = JointTrajectory(s.t_s, config_.control_dt_s);
  const ProMP& p = executing_;
  const int K = p.basisSize();
  Eigen::VectorXd phi(K), dphi(K), ddphi(K);
  JointSample sample;
  const double t_end = plan_.t0_s + T;
  const int n = std::max(1, static_cast<int>(std::ceil((t_end - s.t_s) / config_.control_dt_s)) + 1);
  for (int k = 0; k < n; ++k) {
    const double z = std::min(1.0, (s.t_s + k * config_.control_dt_s - plan_.t0_s) / T);
    p.basisVector(z, Derivative::kPosition, T, phi);
    p.basisVector(z, Derivative::kVelocity, T, dphi);
    p.basisVector(z, Derivative::kAcceleration, T, ddphi);
    for (int d = 0; d < kRobotDofs; ++d) {
      const auto w = p.meanWeights().segment(d * K, K);
      sample.q_rad(d) = phi.dot(w);
      sample.qd_radps(d) = dphi.dot(w);
      sample.qdd_radps2(d) = ddphi.dot(w);
    }
    trajectory.append(sample);
  }
  JointSample home;
  home.q_rad = model_->initialState();
  const QuinticSegment back(sample, home, config_.return_s);
  const int m = static_cast<int>(std::ceil(config_.return_s / config_.control_dt_s));
  for (int k = 1; k <= m; ++k) trajectory.append(back.at(k * config_.control_dt_s));
}

}  // namespace ttlab::policies
