// Small simulated ball-flight data sets for the neural forecaster tests: spin-free gun launches
// (core/ball_physics), sampled at 180 Hz for `steps` frames, with Gaussian observation noise.
#pragma once

#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/forecast/ball_forecaster.h"
#include "core/ball/ball_physics.h"
#include "core/random.h"

namespace ttlab::testing {

struct FlightData {
  std::vector<SampledTrajectory> noisy;  // what a forecaster is trained on / observes
  std::vector<SampledTrajectory> truth;  // the same flights without noise
};

// Simulates the launch `s` for `steps` frames and appends it to `d`, observed with `noise`.
inline void appendFlight(const BallState& s, int steps, std::normal_distribution<double>& noise,
                         std::mt19937_64& rng, FlightData* d) {
  FlightOptions options;
  options.duration_s = (steps - 1) / 180.0;
  options.stop_at_floor = false;
  const Flight f = simulateBallFlight(BallParams{}, TableGeometry{}, tableSurface(), s, options);
  SampledTrajectory clean, seen;
  for (const auto& sample : f.samples) {
    clean.p_WBall_m.push_back(sample.state.p_W);
    seen.p_WBall_m.push_back(sample.state.p_W + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  d->truth.push_back(clean);
  d->noisy.push_back(seen);
}

inline FlightData makeFlights(int count, int steps, double noise_m, std::uint64_t seed) {
  auto rng = makeRng(seed, {77});
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, noise_m);
  FlightData d;
  for (int i = 0; i < count; ++i) {
    BallState s;
    s.p_W = {0.3 * u(rng), -1.6, 1.0 + 0.1 * u(rng)};
    s.v_W = {0.4 * u(rng), 4.5 + 0.7 * u(rng), 1.0 + 0.5 * u(rng)};
    appendFlight(s, steps, noise, rng, &d);
  }
  return d;
}

// A model's file as the lab writes and reads it (experiments/harness/atomic_file.h does it for
// real; core itself has no file code), so the tests can corrupt bytes on disk.
template <typename Model>
void saveModel(const Model& model, const std::string& path) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << model.toBytes();
}
template <typename Model>
Model loadModel(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return Model::fromBytes(bytes.str(), path);
}

}  // namespace ttlab::testing
