#include "experiments/lab/policy_forecasters.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/check.h"
#include "core/forecast/ekf_forecaster.h"
#include "core/forecast/physics_forecaster.h"
#include "core/random.h"
#include "experiments/harness/atomic_file.h"
#include "experiments/lab/forecast_data.h"
#include "experiments/lab/nn_models.h"

namespace ttlab::experiments {

PolicyForecasterSetup readPolicyForecasterSetup(const Params& p) {
  PolicyForecasterSetup s;
  s.kind = p.choice("forecaster", {"physics", "ekf", "tvae", "promp"}, "physics");
  const Params b = p.section("ball_model");
  s.seed = static_cast<std::uint64_t>(b.integer("seed", 1, 0));
  s.flights = static_cast<int>(b.integer("flights", s.flights, 2, 1000000));
  s.flight_s = b.number("flight_s", s.flight_s, 0.1, 10.0);
  s.min_z_m = b.number("min_z_m", s.min_z_m);
  const Params g = b.section("train_gun");
  if (g.has("speed_mps")) s.train_speed_mps = g.number("speed_mps", std::nullopt, 0.5);
  if (g.has("elevation_rad")) s.train_elevation_rad = g.number("elevation_rad", std::nullopt, -1.5, 1.5);
  if (g.has("azimuth_rad")) s.train_azimuth_rad = g.number("azimuth_rad", std::nullopt, -1.5, 1.5);
  if (g.has("muzzle_x_m")) s.train_muzzle_x_m = g.number("muzzle_x_m", std::nullopt, -1.5, 1.5);
  const Params pr = b.section("promp");
  s.promp_flights = static_cast<int>(pr.integer("flights", s.promp_flights, 2, 1000000));
  s.promp.basis.num_rbf = static_cast<int>(pr.integer("num_rbf", s.promp.basis.num_rbf, 0, 100));
  s.promp.basis.rbf_width = pr.number("rbf_width", s.promp.basis.rbf_width, 1e-6);
  s.promp.basis.poly_degree =
      static_cast<int>(pr.integer("poly_degree", s.promp.basis.poly_degree, -1, 10));
  s.promp.span_s = pr.number("span_s", s.promp.span_s, 0.05, 10.0);
  s.promp.max_launch_lead_s = pr.number("max_launch_lead_s", s.promp.max_launch_lead_s, 0.0, 1.0);
  s.tvae = readTvaeConfig(b.section("tvae"));
  s.training = readTrainOptions(b.section("training"));
  s.tvae_model = b.has("tvae_model") ? b.path("tvae_model") : "";
  s.tvae_samples = static_cast<int>(b.integer("tvae_samples", s.tvae_samples, 2, 10000));
  return s;
}

double defaultPlanningTimeS(const std::string& kind) {
  // BM_ReplanCycle/0..3 CPU medians of 5 (the TVAE of configs/ball_models.yaml): physics 3.81 ms,
  // ekf 3.32 ms, ball ProMP 5.43 ms, TVAE 2.03 ms.
  if (kind == "physics") return 0.004;
  if (kind == "ekf") return 0.004;
  if (kind == "promp") return 0.006;
  if (kind == "tvae") return 0.003;
  throw std::invalid_argument("defaultPlanningTimeS: unknown forecaster \"" + kind +
                              "\", expected physics, ekf, tvae or promp");
}

std::vector<SampledTrajectory> recordGunFlights(const sim::EpisodeConfig& episode,
                                                const PolicyVision& vision, int count,
                                                double duration_s, double min_z_m,
                                                std::uint64_t seed) {
  const char* where = "recordGunFlights";
  TTLAB_CHECK(episode.cameras.phase_s == 0.0, where, "cameras.phase_s = ",
              episode.cameras.phase_s, ", expected 0 (entry 0 is the launch)");
  TTLAB_CHECK(count >= 0 && duration_s > 0, where, "count = ", count, ", duration_s = ",
              duration_s, ", expected >= 0 and > 0");
  sim::EpisodeConfig config = episode;
  config.park_robot = true;
  config.run_full_duration = true;
  config.max_duration_s = duration_s;
  const double dt = 1.0 / config.cameras.rate_hz;
  const int steps = static_cast<int>(std::floor(duration_s / dt + 1e-9)) + 1;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::vector<SampledTrajectory> flights;
  flights.reserve(count);
  sim::Episode sim(config);
  std::vector<char> in_play(steps);
  for (int i = 0; i < count; ++i) {
    std::mt19937_64 rng = makeRng(seed, {static_cast<std::uint64_t>(i)});
    VisionObserver observer(vision, rng());
    std::fill(in_play.begin(), in_play.end(), 0);
    sim.setFrameCallback([&](const sim::CameraFrame& frame, const sim::World& world) {
      observer.onFrame(frame, world);
      const long k = std::lround(frame.t_s / dt);
      if (k >= 0 && k < steps) in_play[k] = world.ballAt(frame.t_s).p_W.z() >= min_z_m;
    });
    sim.reset(rng);
    while (sim.step()) {
    }
    SampledTrajectory f;
    f.t0_s = 0.0;
    f.dt_s = dt;
    f.p_WBall_m.assign(steps, Eigen::Vector3d::Constant(kNaN));
    // Frames the tracker still held at the end never reached a policy either: left missing.
    for (const BallObservation& o : observer.all()) {
      const long k = std::lround(o.t_s / dt);
      if (o.valid() && k >= 0 && k < steps && in_play[k]) f.p_WBall_m[k] = o.p_WBall_m;
    }
    flights.push_back(std::move(f));
  }
  return flights;
}

std::shared_ptr<const BallForecaster> makePolicyForecaster(const PolicyForecasterSetup& setup,
                                                           const sim::EpisodeConfig& episode,
                                                           const PolicyVision& vision) {
  if (setup.kind == "physics") return std::make_shared<const PhysicsForecaster>();
  if (setup.kind == "ekf") return std::make_shared<const EkfForecaster>();
  auto wrapTvae = [&](std::shared_ptr<const BallForecaster> model, const nn::TvaeConfig& c) {
    return std::make_shared<const LatticeForecaster>(std::move(model), c.dt_s, c.horizon_steps,
                                                     setup.tvae_samples);
  };
  if (setup.kind == "tvae" && !setup.tvae_model.empty()) {
    auto model = nnModels().fromBytes("tvae", readFile(setup.tvae_model), setup.tvae_model);
    const nn::TvaeConfig config = nnModels().tvaeConfig(*model);
    return wrapTvae(std::move(model), config);
  }
  sim::EpisodeConfig train = episode;
  if (setup.train_speed_mps) train.gun.speed_mps.mean = *setup.train_speed_mps;
  if (setup.train_elevation_rad) train.gun.elevation_rad.mean = *setup.train_elevation_rad;
  if (setup.train_azimuth_rad) train.gun.azimuth_rad.mean = *setup.train_azimuth_rad;
  if (setup.train_muzzle_x_m) train.gun.muzzle_W[0].mean = *setup.train_muzzle_x_m;
  const std::vector<SampledTrajectory> flights =
      recordGunFlights(train, vision, setup.kind == "promp" ? setup.promp_flights : setup.flights,
                       setup.flight_s, setup.min_z_m,
                       deriveSeed(setup.seed, {1}));
  if (setup.kind == "promp") {
    return std::make_shared<const BallProMPForecaster>(
        BallProMPForecaster::train(flights, setup.promp));
  }
  TTLAB_CHECK(setup.kind == "tvae", "makePolicyForecaster", "unknown forecaster \"", setup.kind,
              "\", expected physics, ekf, tvae or promp");
  nn::NnTrainOptions options = setup.training;
  options.seed = deriveSeed(setup.seed, {2});
  nn::TvaeConfig config = setup.tvae;
  config.dt_s = flights.empty() ? config.dt_s : flights.front().dt_s;
  return wrapTvae(nnModels().trainTvae(flights, config, options), config);
}

LatticeForecaster::LatticeForecaster(std::shared_ptr<const BallForecaster> model, double dt_s,
                                     int horizon_steps, int model_samples)
    : model_(std::move(model)),
      dt_s_(dt_s),
      horizon_steps_(horizon_steps),
      model_samples_(model_samples) {
  TTLAB_CHECK(model_ != nullptr, "LatticeForecaster", "model is null");
  TTLAB_CHECK(dt_s_ > 0 && horizon_steps_ >= 2 && model_samples_ >= 2, "LatticeForecaster",
              "dt_s = ", dt_s_, ", horizon_steps = ", horizon_steps_, ", model_samples = ",
              model_samples_, ", expected > 0, >= 2, >= 2");
}

BallForecast LatticeForecaster::forecast(std::span<const BallObservation> observations,
                                         const ForecastGrid& grid, int num_samples,
                                         std::mt19937_64& rng) const {
  const char* where = "LatticeForecaster::forecast";
  TTLAB_CHECK(!observations.empty(), where, "no observations (the first one fixes the lattice)");
  TTLAB_CHECK(grid.num_steps >= 1 && grid.dt_s > 0 && num_samples >= 0, where, "grid has ",
              grid.num_steps, " steps of ", grid.dt_s, " s and ", num_samples,
              " samples, expected >= 1 steps of > 0 s and >= 0 samples");
  const double origin = observations.front().t_s;
  const double first = (grid.time(0) - origin) / dt_s_;
  const double last = (grid.time(grid.num_steps - 1) - origin) / dt_s_;
  // A grid time within round-off of a lattice step is that step.
  const int k_lo = static_cast<int>(std::floor(first + 1e-6));
  const int k_hi = std::max(k_lo + 1, static_cast<int>(std::ceil(last - 1e-6)));
  TTLAB_CHECK(k_lo >= 0 && k_hi < horizon_steps_, where, "grid [", grid.time(0), ", ",
              grid.time(grid.num_steps - 1), "] s is lattice steps ", first, " .. ", last,
              " from the first observation at ", origin, " s; the ", model_->name(),
              " covers steps [0, ", horizon_steps_, ")");
  const ForecastGrid lattice{origin + k_lo * dt_s_, dt_s_, k_hi - k_lo + 1};
  const int samples = std::max(num_samples, model_samples_);
  const BallForecast m = model_->forecast(observations, lattice, samples, rng);

  BallForecast out;
  out.t_s.resize(grid.num_steps);
  out.mean_WBall_m.resize(grid.num_steps);
  out.cov_WBall_m2.resize(grid.num_steps);
  out.samples_WBall_m.assign(num_samples, std::vector<Eigen::Vector3d>(grid.num_steps));
  for (int j = 0; j < grid.num_steps; ++j) {
    out.t_s[j] = grid.time(j);
    const double u = std::clamp((out.t_s[j] - origin) / dt_s_ - k_lo, 0.0,
                                static_cast<double>(lattice.num_steps - 1));
    const int i = std::min(static_cast<int>(std::floor(u)), lattice.num_steps - 2);
    const double a = u - i;
    out.mean_WBall_m[j] = (1 - a) * m.mean_WBall_m[i] + a * m.mean_WBall_m[i + 1];
    // A convex combination of PSD matrices is PSD.
    out.cov_WBall_m2[j] = (1 - a) * m.cov_WBall_m2[i] + a * m.cov_WBall_m2[i + 1];
    for (int s = 0; s < num_samples; ++s) {
      out.samples_WBall_m[s][j] =
          (1 - a) * m.samples_WBall_m[s][i] + a * m.samples_WBall_m[s][i + 1];
    }
  }
  return out;
}

}  // namespace ttlab::experiments
