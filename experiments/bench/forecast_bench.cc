// Forecaster latency (thesis 4.4.4: the TVAE predicted in 8-10 ms). Single thread throughout.
//   BM_TvaePredict/30   30 samples + mean/cov of the future from 30 observations (thesis-size
//                       TVAE: T = 200 steps, 256 hidden units, 32 latent dimensions; untrained
//                       weights cost the same as trained ones)
//   BM_TvaePredictResidual/30  the same with the residual output (core/forecast/nn/tvae.h: constant-
//                       velocity fit of the newest 30 observations + 7 more inputs)
//   BM_TvaePredictConfigured/30  the TVAE of configs/fig_4_3.yaml: residual output on the
//                       drag + bounce baseline (an RK4 flight over the horizon), 2 hidden layers
//                       of 512 units
//   BM_PhysicsPredict   physics fit of 30 observations + mean/cov over 170 future steps
//   BM_EkfUpdate        one EKF predict + gated update at 180 Hz
#include <benchmark/benchmark.h>

#include "core/forecast/ekf_forecaster.h"
#include "core/forecast/nn/nn_training.h"
#include "core/forecast/nn/tvae.h"
#include "core/forecast/physics_forecaster.h"
#include "core/random.h"

namespace ttlab {
namespace {

constexpr double kDt = 1.0 / 180.0;

SampledTrajectory flight(std::uint64_t seed, double noise_m) {
  auto rng = makeRng(seed, {});
  std::normal_distribution<double> noise(0.0, noise_m);
  BallState s;
  s.p_W = {0.1, 1.6, 1.0};  // a gun launch over the net onto the robot's half
  s.v_W = {-0.2, -5.6, 2.0};
  FlightOptions o;
  o.duration_s = 199 * kDt;
  o.stop_at_floor = false;
  const Flight f = simulateBallFlight(BallParams{}, TableGeometry{}, tableSurface(), s, o);
  SampledTrajectory t;
  for (const auto& x : f.samples) {
    t.p_WBall_m.push_back(x.state.p_W + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  return t;
}

void tvaePredict(benchmark::State& state, const nn::TvaeConfig& c) {
  nn::setTorchThreads(1);
  std::vector<SampledTrajectory> data = {flight(1, 0.01), flight(2, 0.01), flight(3, 0.01)};
  nn::NnTrainOptions o;
  o.max_epochs = 1;
  o.validation_fraction = 0.34;
  const nn::TvaeForecaster model = nn::TvaeForecaster::train(data, c, o);
  const auto obs = data[0].observations(30);
  const ForecastGrid grid{data[0].time(30), kDt, 170};
  auto rng = makeRng(4, {});
  const int samples = static_cast<int>(state.range(0));
  for (auto _ : state) {
    BallForecast f = model.forecast(obs, grid, samples, rng);
    benchmark::DoNotOptimize(f.cov_WBall_m2.back());
  }
}
// Defaults: T = 200, 256 hidden, K = 32, absolute output.
void BM_TvaePredict(benchmark::State& state) { tvaePredict(state, nn::TvaeConfig{}); }
BENCHMARK(BM_TvaePredict)->Arg(30)->Unit(benchmark::kMicrosecond);
void BM_TvaePredictResidual(benchmark::State& state) {
  nn::TvaeConfig c;
  c.output = nn::TvaeOutput::kResidual;
  tvaePredict(state, c);
}
BENCHMARK(BM_TvaePredictResidual)->Arg(30)->Unit(benchmark::kMicrosecond);
void BM_TvaePredictConfigured(benchmark::State& state) {
  nn::TvaeConfig c;
  c.hidden_units = 512;
  c.hidden_layers = 2;
  c.output = nn::TvaeOutput::kResidual;
  c.baseline_bounce = true;
  c.baseline_drag = true;
  tvaePredict(state, c);
}
BENCHMARK(BM_TvaePredictConfigured)->Arg(30)->Unit(benchmark::kMicrosecond);

void BM_PhysicsPredict(benchmark::State& state) {
  const SampledTrajectory t = flight(5, 0.01);
  const auto obs = t.observations(30);
  const ForecastGrid grid{t.time(30), kDt, 170};
  const PhysicsForecaster model;
  auto rng = makeRng(6, {});
  for (auto _ : state) {
    BallForecast f = model.forecast(obs, grid, 0, rng);
    benchmark::DoNotOptimize(f.cov_WBall_m2.back());
  }
}
BENCHMARK(BM_PhysicsPredict)->Unit(benchmark::kMicrosecond);

void BM_EkfUpdate(benchmark::State& state) {
  const SampledTrajectory t = flight(7, 0.01);
  BallEkf ekf;
  for (int k = 0; k < 20; ++k) ekf.update({t.time(k), t.p_WBall_m[k]});
  // Re-run the same update from a fixed filter state, so every iteration does the same work.
  const BallEkf start = ekf;
  const BallObservation z{t.time(20), t.p_WBall_m[20]};
  for (auto _ : state) {
    BallEkf e = start;
    benchmark::DoNotOptimize(e.update(z));
  }
}
BENCHMARK(BM_EkfUpdate)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ttlab

BENCHMARK_MAIN();
