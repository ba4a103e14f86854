#include "core/forecast/nn/tvae.h"

#include <chrono>
#include <cmath>

#include "core/check.h"
#include "core/forecast/nn/early_stopping.h"
#include "core/forecast/nn/torch_support.h"
#include "core/forecast/nn/tvae_input.h"
#include "core/forecast/nn/tvae_network.h"
#include "core/random.h"

namespace ttlab::nn {

using detail::Augmentation;
using detail::Normalizer;
using detail::TvaeBatch;
using detail::TvaeNet;

// The encoding state (config, normalisation, baseline models) and the network: one trained model.
struct TvaeForecaster::Impl : detail::TvaeEncoding {
  std::shared_ptr<TvaeNet> net;

  torch::Tensor loss(const TvaeBatch& b, double prior_weight) const {
    return detail::tvaeLoss(*net, b, prior_weight);
  }
};

namespace {

void checkConfig(const TvaeConfig& c) {
  const char* where = "TvaeForecaster";
  TTLAB_CHECK(c.horizon_steps >= 2, where, "horizon_steps = ", c.horizon_steps, ", expected >= 2");
  TTLAB_CHECK(c.dt_s > 0, where, "dt_s = ", c.dt_s, ", expected > 0");
  TTLAB_CHECK(c.hidden_units >= 1, where, "hidden_units = ", c.hidden_units, ", expected >= 1");
  TTLAB_CHECK(c.hidden_layers >= 1, where, "hidden_layers = ", c.hidden_layers, ", expected >= 1");
  TTLAB_CHECK(c.latent_dim >= 1, where, "latent_dim = ", c.latent_dim, ", expected >= 1");
  TTLAB_CHECK(c.baseline_fit_steps >= 2, where, "baseline_fit_steps = ", c.baseline_fit_steps,
              ", expected >= 2");
  TTLAB_CHECK(c.prior_path_weight >= 0.0 && c.prior_path_weight <= 1.0, where,
              "prior_path_weight = ", c.prior_path_weight, ", expected in [0, 1]");
  TTLAB_CHECK(!c.baseline_bounce || c.output == TvaeOutput::kResidual, where,
              "baseline_bounce needs output residual, got output ", tvaeOutputName(c.output));
  TTLAB_CHECK(!c.baseline_drag || c.output == TvaeOutput::kResidual, where,
              "baseline_drag needs output residual, got output ", tvaeOutputName(c.output));
}

std::vector<int> iota(int n) {
  std::vector<int> v(n);
  for (int i = 0; i < n; ++i) v[i] = i;
  return v;
}

}  // namespace

TvaeForecaster TvaeForecaster::train(std::span<const SampledTrajectory> trajectories,
                                     const TvaeConfig& config, const NnTrainOptions& options,
                                     TrainReport* report) {
  const char* where = "TvaeForecaster::train";
  checkConfig(config);
  detail::checkTrainingInputs(trajectories, config.dt_s, options, where);
  const std::vector<SampledTrajectory> cleaned =
      detail::cleanedTrainingSet(trajectories, options.clean_outliers_m, where);
  if (!cleaned.empty()) trajectories = cleaned;
  const auto t_start = std::chrono::steady_clock::now();
  setTorchThreads(options.threads);

  auto split_rng = makeRng(options.seed, {1});
  auto [train_idx, val_idx] =
      detail::splitIndices(static_cast<int>(trajectories.size()), options.validation_fraction,
                           split_rng);
  std::vector<SampledTrajectory> train_set;
  for (int i : train_idx) train_set.push_back(trajectories[i]);

  auto impl = std::make_shared<Impl>();
  impl->config = config;
  impl->norm = Normalizer::fit(train_set);
  if (config.output == TvaeOutput::kResidual) {
    impl->baseline_accel_mps2 = medianFlightAcceleration(train_set);
  }
  if (config.output == TvaeOutput::kResidual && config.baseline_bounce) {
    impl->bounce = medianBounce(train_set, impl->baseline_accel_mps2, where);
  }
  if (config.output == TvaeOutput::kResidual && config.baseline_drag) {
    impl->drag = fitDragFlightModel(train_set, where);
  }
  torch::manual_seed(options.seed);
  impl->net = std::make_shared<TvaeNet>(config);

  const Augmentation aug{options.missing_prob, options.outlier_prob};
  // Fixed validation batches (same cut points, augmentation and noise every epoch), so the
  // validation loss changes only with the weights.
  std::vector<TvaeBatch> val_batches;
  {
    auto val_rng = makeRng(options.seed, {2});
    for (std::size_t s = 0; s < val_idx.size(); s += options.batch_size) {
      const std::size_t e = std::min(val_idx.size(), s + options.batch_size);
      val_batches.push_back(impl->makeBatch(
          trajectories, std::span<const int>(val_idx).subspan(s, e - s), aug, val_rng));
    }
  }
  auto validate = [&] {
    torch::NoGradGuard no_grad;
    double sum = 0;
    for (const auto& b : val_batches) {
      sum += impl->loss(b, config.prior_path_weight).sum().item<double>();
    }
    return sum / val_idx.size();
  };

  detail::EarlyStoppingTask task;
  task.train_size = static_cast<int>(train_set.size());
  task.batch_loss = [&](std::span<const int> indices, std::mt19937_64& rng) {
    return impl->loss(impl->makeBatch(train_set, indices, aug, rng), config.prior_path_weight);
  };
  task.validation_loss = validate;
  const TrainReport rep = detail::trainWithEarlyStopping(impl->net.get(), options, task, t_start);
  if (report != nullptr) *report = rep;
  return TvaeForecaster(impl);
}

BallForecast TvaeForecaster::forecast(std::span<const BallObservation> observations,
                                      const ForecastGrid& grid, int num_samples,
                                      std::mt19937_64& rng) const {
  const char* where = "TvaeForecaster::forecast";
  TTLAB_CHECK(num_samples >= 2, where, "num_samples = ", num_samples, ", expected >= 2");
  TTLAB_CHECK(!observations.empty(), where,
              "no observations (the first one fixes the time origin)");
  TTLAB_CHECK(std::abs(grid.dt_s - impl_->config.dt_s) <= 1e-9 * impl_->config.dt_s, where,
              "grid dt ", grid.dt_s, " s, the model's is ", impl_->config.dt_s, " s");
  const int T = impl_->config.horizon_steps, K = impl_->config.latent_dim;
  const double origin = observations.front().t_s;
  std::vector<int> steps(grid.num_steps);
  for (int j = 0; j < grid.num_steps; ++j) steps[j] = impl_->stepOf(grid.time(j), origin, "grid");

  c10::InferenceMode inference;
  torch::Tensor xm = torch::zeros({1, detail::tvaeInputSize(impl_->config)});
  const FlightBaseline base = impl_->fillInput(observations, xm.data_ptr<float>(), origin);
  const bool residual = impl_->config.output == TvaeOutput::kResidual;
  auto [mu, log_sigma] = impl_->net->encode(xm);
  torch::Tensor z = mu + torch::exp(log_sigma) * detail::normalTensor({num_samples, K}, rng);
  torch::Tensor y_hat = impl_->net->decode(z, xm).contiguous();
  const float* y = y_hat.data_ptr<float>();

  BallForecast out;
  out.t_s.resize(grid.num_steps);
  for (int j = 0; j < grid.num_steps; ++j) out.t_s[j] = grid.time(j);
  out.samples_WBall_m.assign(num_samples, std::vector<Eigen::Vector3d>(grid.num_steps));
  std::vector<Eigen::Vector3d> base_u(grid.num_steps, Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> gain(grid.num_steps, Eigen::Vector3d::Ones());
  if (residual) {
    for (int j = 0; j < grid.num_steps; ++j) {
      base_u[j] = base.at(steps[j], T);
      gain[j] = base.gain(steps[j], impl_->config.dt_s, impl_->norm);
    }
  }
  for (int s = 0; s < num_samples; ++s) {
    for (int j = 0; j < grid.num_steps; ++j) {
      const float* u = y + (static_cast<std::int64_t>(s) * T + steps[j]) * 3;
      out.samples_WBall_m[s][j] =
          impl_->norm.toMetres(gain[j].cwiseProduct(Eigen::Vector3d(u[0], u[1], u[2])) + base_u[j]);
    }
  }
  const Eigen::Vector3d sigma_y = observationStd_m();
  setMomentsFromSamples(&out, sigma_y.cwiseAbs2().asDiagonal().toDenseMatrix());
  return out;
}

Eigen::Vector3d TvaeForecaster::baselineAcceleration_mps2() const {
  return impl_->baseline_accel_mps2;
}

double TvaeForecaster::baselineBouncePlane_m() const { return impl_->bounce.plane_z_m; }

Eigen::Vector3d TvaeForecaster::baselineBounceRestitution() const {
  return impl_->bounce.restitution;
}

double TvaeForecaster::baselineGravity_mps2() const { return impl_->drag.gravity_mps2; }

double TvaeForecaster::baselineDrag_per_m() const { return impl_->drag.drag_per_m; }

Eigen::Vector3d TvaeForecaster::observationStd_m() const {
  torch::NoGradGuard no_grad;
  torch::Tensor s = torch::exp(impl_->net->log_sigma_y);
  const float* p = s.data_ptr<float>();
  return Eigen::Vector3d(p[0], p[1], p[2]).cwiseProduct(impl_->norm.scale_m);
}

double TvaeForecaster::negativeElbo(std::span<const SampledTrajectory> trajectories,
                                    std::uint64_t seed) const {
  TTLAB_CHECK(!trajectories.empty(), "TvaeForecaster::negativeElbo", "no trajectories");
  torch::NoGradGuard no_grad;
  auto rng = makeRng(seed, {4});
  const std::vector<int> idx = iota(static_cast<int>(trajectories.size()));
  double sum = 0;
  for (std::size_t s = 0; s < idx.size(); s += 64) {
    const std::size_t e = std::min(idx.size(), s + 64);
    TvaeBatch b = impl_->makeBatch(trajectories, std::span<const int>(idx).subspan(s, e - s), {}, rng);
    sum += impl_->loss(b, 0.0).sum().item<double>();
  }
  return sum / idx.size();
}

const TvaeConfig& TvaeForecaster::config() const { return impl_->config; }

std::string TvaeForecaster::toBytes() const {
  const TvaeConfig& c = impl_->config;
  detail::HeaderFields fields = {
      {"horizon_steps", std::to_string(c.horizon_steps)},
      {"dt_s", detail::headerNumber(c.dt_s)},
      {"hidden_units", std::to_string(c.hidden_units)},
      {"hidden_layers", std::to_string(c.hidden_layers)},
      {"latent_dim", std::to_string(c.latent_dim)},
      {"decoder_uses_observations", c.decoder_uses_observations ? "1" : "0"},
      {"linear_skip", c.linear_skip ? "1" : "0"},
      {"output", tvaeOutputName(c.output)},
      {"baseline_fit_steps", std::to_string(c.baseline_fit_steps)},
  };
  impl_->norm.write(&fields);
  if (c.output == TvaeOutput::kResidual) {
    fields.emplace_back("baseline_accel_mps2", detail::headerVector3(impl_->baseline_accel_mps2));
    fields.emplace_back("baseline_bounce", c.baseline_bounce ? "1" : "0");
    if (c.baseline_bounce) {
      fields.emplace_back("bounce_plane_z_m", detail::headerNumber(impl_->bounce.plane_z_m));
      fields.emplace_back("bounce_restitution", detail::headerVector3(impl_->bounce.restitution));
    }
    fields.emplace_back("baseline_drag", c.baseline_drag ? "1" : "0");
    if (c.baseline_drag) {
      fields.emplace_back("drag_gravity_mps2", detail::headerNumber(impl_->drag.gravity_mps2));
      fields.emplace_back("drag_per_m", detail::headerNumber(impl_->drag.drag_per_m));
    }
  }
  return detail::modelFileBytes("tvae", fields, *impl_->net);
}

TvaeForecaster TvaeForecaster::fromBytes(const std::string& bytes, const std::string& source) {
  const detail::ModelFile file = detail::parseModelFile(bytes, source, "tvae");
  auto impl = std::make_shared<Impl>();
  TvaeConfig& c = impl->config;
  // Bounds far above any trained model's, so a corrupt header cannot ask for a huge network.
  c.horizon_steps = file.integer("horizon_steps", 2, 100000);
  c.dt_s = file.number("dt_s");
  c.hidden_units = file.integer("hidden_units", 1, 4096);
  c.hidden_layers = file.integer("hidden_layers", 1, 64);
  c.latent_dim = file.integer("latent_dim", 1, 4096);
  c.decoder_uses_observations = file.integer("decoder_uses_observations", 0, 1) != 0;
  c.linear_skip = file.integer("linear_skip", 0, 1) != 0;
  // Files written before the residual output existed have no "output" field: absolute.
  if (file.fields.count("output") != 0) {
    try {
      c.output = parseTvaeOutput(file.field("output"));
    } catch (const std::invalid_argument& e) {
      file.fail(e.what());
    }
    c.baseline_fit_steps = file.integer("baseline_fit_steps", 2, 100000);
    // Residual files written before the baseline bounce existed have no such field.
    c.baseline_bounce =
        file.fields.count("baseline_bounce") != 0 && file.integer("baseline_bounce", 0, 1) != 0;
    c.baseline_drag =
        file.fields.count("baseline_drag") != 0 && file.integer("baseline_drag", 0, 1) != 0;
  }
  try {
    checkConfig(c);
  } catch (const std::invalid_argument& e) {
    file.fail(std::string("invalid config in header: ") + e.what());
  }
  impl->norm = Normalizer::read(file);
  if (c.output == TvaeOutput::kResidual) {
    impl->baseline_accel_mps2 = file.vector3("baseline_accel_mps2");
  }
  if (c.baseline_bounce) {
    impl->bounce.plane_z_m = file.number("bounce_plane_z_m");
    impl->bounce.restitution = file.vector3("bounce_restitution");
  }
  if (c.baseline_drag) {
    impl->drag.gravity_mps2 = file.number("drag_gravity_mps2");
    impl->drag.drag_per_m = file.number("drag_per_m");
  }
  impl->net = std::make_shared<TvaeNet>(c);
  detail::loadParameters(file, impl->net.get());
  impl->net->eval();
  return TvaeForecaster(impl);
}

}  // namespace ttlab::nn
