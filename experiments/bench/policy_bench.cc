// Benchmarks of the table tennis policy (build/bin/policy_bench).
//
// BM_ReplanCycle/<forecaster>: one re-planning cycle of Algorithm 5 (lines 5-8: forecast the ball,
// choose t0 by the hitting likelihood, condition the ProMP on the start state and in task space on
// the ball) for a gun ball seen from its launch for 40 frames (0.22 s at 180 Hz, mid-flight),
// with the striking ProMP trained from 8 teacher strokes (8 RBFs + 2 polynomial terms per joint,
// KD = 70). Budget: one 180 Hz camera period, 5.5 ms, on one core. Forecasters
// (experiments/lab/policy_forecasters.h, as configs/ball_models.yaml builds them): 0 = physics,
// 1 = EKF, 2 = ball ProMP (80 recorded gun flights, 20 RBFs + 2 polynomial terms over 2 s),
// 3 = TVAE (configs/ball_models.yaml's: T = 361, 2 x 512 hidden, K = 32, residual output on the
// drag + bounce baseline, 30 decoder samples per forecast; trained here on 200 recorded flights
// for 20 epochs: the cost of a forecast does not depend on how well the weights are trained, and
// a short training keeps the set-up short).
//
// BM_VisionEpisode/<regions>: the rendered vision path of the policy loop (experiments/lab/
// policy_vision.h) over whole gun-ball episodes (1.2 s, robot parked so every episode is the same
// work): physics steps, the 4 ceiling cameras rendered at 180 Hz, the detector, consensus and the
// tracker; regions 0 = full frames, 1 = tracked regions. Counters: realtime_x = simulated s /
// wall s, images_per_s (camera images, 720 per simulated second), the share of frames rendered as
// regions, the mean pixels per camera image, process CPU per simulated second, and the tracker's
// losses per episode and mean frames from a loss to the next track (-1: none re-acquired; the
// ball leaves the cameras' play volume at the end of an episode). The planning cycle is
// BM_ReplanCycle's.
#include <benchmark/benchmark.h>

#include <array>
#include <ctime>
#include <memory>
#include <random>
#include <vector>

#include "core/promp/promp_learning.h"
#include "core/kinematics/wam_kinematics.h"
#include "policies/promp_policy.h"
#include "experiments/lab/nn_models.h"
#include "experiments/lab/policy_forecasters.h"
#include "policies/teacher_policy.h"
#include "core/random.h"
#include "experiments/lab/policy_vision.h"
#include "sim/episode.h"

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
  setup.tvae.hidden_units = 512;
  setup.tvae.hidden_layers = 2;
  setup.tvae.latent_dim = 32;
  setup.tvae.output = nn::TvaeOutput::kResidual;
  setup.tvae.baseline_bounce = true;
  setup.tvae.baseline_drag = true;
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
  // Training may use more threads; a cycle is timed on one. Through the module that trained the
  // forecaster: LibTorch's inter-op pool can be sized once, and only that module knows it was.
  experiments::nnModels().setTorchThreads(1);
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

// CPU time of the whole process, including llvmpipe's rasterizer threads.
double processCpuSeconds() {
  timespec now;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return now.tv_sec + 1e-9 * now.tv_nsec;
}

const experiments::PolicyVision& renderedVision(bool regions) {
  auto make = [](bool with_regions) {
    experiments::PolicyVisionConfig config;
    config.mode = experiments::VisionMode::kRendered;
    config.train_frames = 20;
    config.regions = with_regions;
    auto vision = std::make_unique<experiments::PolicyVision>(config);
    std::mt19937_64 rng = makeRng(5, {});
    vision->prepare(rng);
    return vision;
  };
  static const std::unique_ptr<experiments::PolicyVision> full = make(false), tracked = make(true);
  return regions ? *tracked : *full;
}

void BM_VisionEpisode(benchmark::State& state) {
  const experiments::PolicyVision& vision = renderedVision(state.range(0) == 1);
  sim::EpisodeConfig config;
  config.park_robot = true;
  config.max_duration_s = 1.2;
  config.run_full_duration = true;
  double simulated_s = 0.0, frames = 0.0, region_frames = 0.0, pixels = 0.0, positions = 0.0;
  double losses = 0.0, reacquisitions = 0.0, reacquire_frames = 0.0;
  std::uint64_t seed = 0;
  const double cpu_start_s = processCpuSeconds();
  for (auto _ : state) {
    sim::Episode episode(config);
    std::mt19937_64 rng = makeRng(7, {seed++ % 4});
    episode.reset(rng);
    experiments::VisionObserver observer(vision, rng());
    episode.setFrameCallback(
        [&](const sim::CameraFrame& f, const sim::World& w) { observer.onFrame(f, w); });
    while (episode.step()) observer.setNow(episode.world().time());
    simulated_s += episode.world().time();
    frames += observer.frames();
    region_frames += observer.regionFrames();
    pixels += observer.renderedPixels();
    positions += observer.positions();
    losses += observer.trackLosses();
    reacquisitions += observer.reacquisitions();
    reacquire_frames += observer.reacquireFrames();
  }
  const double cpu_s = processCpuSeconds() - cpu_start_s;
  state.counters["realtime_x"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  state.counters["images_per_s"] = benchmark::Counter(4.0 * frames, benchmark::Counter::kIsRate);
  state.counters["region_share"] = region_frames / frames;
  state.counters["px_per_image"] = pixels / (4.0 * frames);
  state.counters["position_share"] = positions / frames;
  // Process CPU (all threads, llvmpipe's too): meaningful when other jobs share the cores.
  state.counters["realtime_x_per_cpu"] = simulated_s / cpu_s;
  state.counters["images_per_cpu_s"] = 4.0 * frames / cpu_s;
  state.counters["losses_per_episode"] = losses / static_cast<double>(state.iterations());
  state.counters["reacquire_frames_mean"] = reacquisitions > 0 ? reacquire_frames / reacquisitions : -1.0;
}
BENCHMARK(BM_VisionEpisode)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace ttlab

BENCHMARK_MAIN();
