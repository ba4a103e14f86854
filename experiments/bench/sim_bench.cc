// Benchmarks of the simulated world (sim/): physics steps of the full scene and whole gun
// episodes without rendering. Run: build/bin/sim_bench --benchmark_repetitions=5
//   BM_StepScene/<dt_us>/<controlled>: World::step() of the full scene (two WAMs, table, net,
//     ball in flight with aerodynamics and impulse contacts); with controlled = 1 both arms run
//     their 500 Hz inverse-dynamics + PD controllers (mj_inverse per control tick and arm).
//   BM_GunEpisode/<dt_us>: complete geometry-only episodes (gun launch to the floor, robot holding
//     home, judge, 180 Hz frame clock); counter real_time_factor = simulated s / wall s.
#include <benchmark/benchmark.h>

#include "core/random.h"
#include "sim/arm_controller.h"
#include "sim/episode.h"

namespace ttlab {
namespace {

void BM_StepScene(benchmark::State& state) {
  sim::WorldConfig config;
  config.timestep_s = static_cast<double>(state.range(0)) * 1e-6;
  const bool controlled = state.range(1) != 0;
  sim::World world(config);
  sim::ArmController a(world, 0), b(world, 1);
  sim::DesiredJoints hold_a, hold_b;
  hold_a.q_rad = world.homeQ(0);
  hold_b.q_rad = world.homeQ(1);
  const int steps_per_control = std::max(1, static_cast<int>(std::lround(0.002 / config.timestep_s)));
  auto launch = [&] {
    world.resetHome();
    BallState s;
    s.p_W = Eigen::Vector3d(0.0, 1.6, 1.0);
    s.v_W = Eigen::Vector3d(0.1, -5.6, 2.1);
    s.w_W = Eigen::Vector3d(30.0, 0.0, 10.0);
    world.setBall(s);
  };
  launch();
  long i = 0;
  for (auto _ : state) {
    if (controlled && i % steps_per_control == 0) {
      a.update(world, hold_a);
      b.update(world, hold_b);
    }
    world.step();
    // Relaunch each simulated second so the ball keeps flying and bouncing.
    if (++i % static_cast<long>(1.0 / config.timestep_s) == 0) launch();
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
  state.counters["real_time_factor"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * config.timestep_s, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StepScene)->Args({1000, 0})->Args({1000, 1})->Args({2000, 1})->Unit(benchmark::kMicrosecond);

void BM_GunEpisode(benchmark::State& state) {
  sim::EpisodeConfig config;
  config.world.timestep_s = static_cast<double>(state.range(0)) * 1e-6;
  sim::Episode episode(config);
  double simulated_s = 0.0;
  std::uint64_t trial = 0;
  for (auto _ : state) {
    std::mt19937_64 rng = makeRng(1, {trial++});
    episode.reset(rng);
    benchmark::DoNotOptimize(episode.run());
    simulated_s += episode.world().time();
  }
  state.counters["real_time_factor"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  state.counters["sim_s_per_episode"] = simulated_s / static_cast<double>(state.iterations());
}
BENCHMARK(BM_GunEpisode)->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ttlab

BENCHMARK_MAIN();
