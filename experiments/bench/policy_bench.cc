// Benchmarks of the table tennis policy (build/bin/policy_bench).
//
// BM_ReplanCycle/<forecaster>: one re-planning cycle of Algorithm 5 (lines 5-8: forecast the ball,
// choose t0 by the hitting likelihood, condition the ProMP on the start state and in task space on
// the ball) for a gun ball seen from its launch for 40 frames (0.22 s at 180 Hz, mid-flight),
// with the striking ProMP trained from 8 teacher strokes (8 RBFs + 2 polynomial terms per joint,
// KD = 70). Budget: one 180 Hz camera period, 5.5 ms, on one core. Forecasters
// (experiments/lab/policy_forecasters.h, as configs/ball_models.yaml builds them): 0 = physics,
// 1 = EKF, 2 = ball ProMP (80 recorded gun flights, 20 RBFs + 2 polynomial terms over 2 s), 3 = TVAE (T = 361, 128 hidden, K = 16, 30
// decoder samples per forecast; trained here on 200 recorded flights for 20 epochs: the cost of a
// forecast does not depend on how well the weights are trained, and a short training keeps the
// set-up under a minute).
#include <benchmark/benchmark.h>

#include <array>
#include <memory>
#include <random>
#include <vector>

#include "core/forecast/nn/nn_training.h"
#include "core/promp/promp_learning.h"
#include "core/kinematics/wam_kinematics.h"
#include "policies/promp_policy.h"
#include "experiments/lab/policy_forecasters.h"
#include "policies/teacher_policy.h"

namespace ttlab {
namespace {

BallState launch(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  BallState b;
  b.p_W = Eigen::Vector3d(0.0, 1.6, 1.0);
  b.v_W = Eigen::Vector3d(0.05 * n(rng), -6.2 + 0.1 * n(rng), 1.5 + 0.05 * n(rng));
  return b;
}

std::shared_ptr<const policies::StrikingModel> model() {
  std::mt19937_64 rng(11);
  const policies::TeacherConfig config;
  std::vector<Demonstration> demos;
  while (demos.size() < 8) {
    policies::RobotState robot;
    robot.q_rad = config.q_ready_rad;
    const std::optional<policies::TeacherStroke> s = policies::planTeacherStroke(config, launch(rng), 0.0, robot, rng);
    if (!s) continue;
    const int n = static_cast<int>((s->hit.t_s + config.follow_s - s->t_start_s) / 0.002) + 1;
    Demonstration d;
    d.t_s.resize(n);
    d.y.resize(n, policies::kRobotDofs);
    for (int k = 0; k < n; ++k) {
      d.t_s(k) = s->t_start_s + k * 0.002;
      d.y.row(k) = s->trajectory.at(d.t_s(k)).q_rad.transpose();
    }
    demos.push_back(d);
  }
  BasisConfig basis;
  basis.num_rbf = 8;
  basis.rbf_width = 0.1;
  return std::make_shared<const policies::StrikingModel>(
      learnProMP(BasisFunctions(basis), demos),
      std::make_shared<const WamKinematics>(config.arm.kinematics));
}

experiments::PolicyForecasterSetup forecasterSetup(int kind) {
  experiments::PolicyForecasterSetup setup;
  setup.kind = std::array{"physics", "ekf", "promp", "tvae"}.at(kind);
  setup.flights = 200;
  setup.promp.basis.num_rbf = 20;
  setup.promp.basis.rbf_width = 0.03;
  setup.promp.basis.poly_degree = 1;
  setup.promp.span_s = 2.0;
  setup.tvae.horizon_steps = 361;
  setup.tvae.hidden_units = 128;
  setup.tvae.latent_dim = 16;
  setup.training.max_epochs = 20;
  setup.training.threads = 1;
  return setup;
}

void BM_ReplanCycle(benchmark::State& state) {
  static const std::shared_ptr<const policies::StrikingModel> striking = model();
  const sim::EpisodeConfig episode;
  // The ball centre + 5 mm noise at every frame: the cycle's cost, not the vision's, is timed.
  experiments::PolicyVisionConfig vision_config;
  vision_config.noise_m = 0.005;
  vision_config.miss_prob = 0.0;
  const experiments::PolicyVision vision(vision_config);
  const std::shared_ptr<const BallForecaster> forecaster =
      experiments::makePolicyForecaster(forecasterSetup(state.range(0)), episode, vision);
  // Training may use more threads; a cycle is timed on one.
  nn::setTorchThreads(1);
  policies::ProMPPolicyConfig config;
  config.durations_s = {0.6, 0.65, 0.7};
  config.t0_horizon_s = 0.6;
  policies::ProMPPolicy policy(striking, forecaster, config, 1);
  const SampledTrajectory flight =
      experiments::recordGunFlights(episode, vision, 1, 0.3, 0.6, 3).front();
  std::vector<BallObservation> obs;
  for (int k = 0; k < 40; ++k) {
    BallObservation o;
    o.t_s = flight.t0_s + k * flight.dt_s;
    o.p_WBall_m = flight.p_WBall_m[k];
    obs.push_back(o);
  }
  policies::RobotState robot;
  robot.t_s = obs.back().t_s;
  robot.q_rad = striking->initialState();
  for (auto _ : state) {
    const policies::HitPlan& plan = policy.replan(robot.t_s, obs, robot);
    benchmark::DoNotOptimize(plan.log_likelihood);
  }
  if (!policy.plan().valid) state.SkipWithError("no valid plan");
}
BENCHMARK(BM_ReplanCycle)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ttlab

BENCHMARK_MAIN();
