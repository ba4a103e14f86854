#include "core/forecast/nn/lstm_forecaster.h"

#include <chrono>
#include <cmath>
#include <numbers>

#include "core/check.h"
#include "core/forecast/nn/torch_support.h"
#include "core/random.h"

namespace ttlab::nn {
namespace {

using detail::Normalizer;

struct LstmNet : torch::nn::Module {
  explicit LstmNet(const LstmConfig& c) {
    lstm = register_module(
        "lstm", torch::nn::LSTM(torch::nn::LSTMOptions(3, c.hidden_units).num_layers(c.layers).batch_first(true)));
    head = register_module("head", torch::nn::Linear(c.hidden_units, 6));
  }
  torch::nn::LSTM lstm{nullptr};
  torch::nn::Linear head{nullptr};
};

// Positions with missing entries filled by linear interpolation (nearest valid at the ends).
std::vector<Eigen::Vector3d> interpolateGaps(const std::vector<Eigen::Vector3d>& p) {
  std::vector<Eigen::Vector3d> out = p;
  const int n = static_cast<int>(p.size());
  int prev = -1;
  for (int k = 0; k < n; ++k) {
    if (!p[k].allFinite()) continue;
    if (prev < 0) {
      for (int j = 0; j < k; ++j) out[j] = p[k];
    } else {
      for (int j = prev + 1; j < k; ++j) {
        const double a = double(j - prev) / (k - prev);
        out[j] = (1 - a) * p[prev] + a * p[k];
      }
    }
    prev = k;
  }
  if (prev >= 0) {
    for (int j = prev + 1; j < n; ++j) out[j] = p[prev];
  }
  return out;
}

struct Batch {
  torch::Tensor x;     // [B, L, 3] inputs
  torch::Tensor y;     // [B, L, 3] next positions
  torch::Tensor mask;  // [B, L, 1] 1 where the next position is valid
};

}  // namespace

struct LstmForecaster::Impl {
  LstmConfig config;
  Normalizer norm;
  std::shared_ptr<LstmNet> net;

  Batch makeBatch(std::span<const SampledTrajectory> data, std::span<const int> indices,
                  std::mt19937_64& rng) const {
    const int W = config.train_window_steps;
    const int B = static_cast<int>(indices.size());
    int L = 1;
    for (int i : indices) L = std::max(L, std::min(data[i].size(), W + 1) - 1);
    Batch b;
    b.x = torch::zeros({B, L, 3});
    b.y = torch::zeros({B, L, 3});
    b.mask = torch::zeros({B, L, 1});
    float* x = b.x.data_ptr<float>();
    float* y = b.y.data_ptr<float>();
    float* m = b.mask.data_ptr<float>();
    for (int i = 0; i < B; ++i) {
      const SampledTrajectory& traj = data[indices[i]];
      const int n = traj.size();
      const int len = std::min(n, W + 1);  // positions in the window: len - 1 input/target pairs
      const int start = n > len ? std::uniform_int_distribution<int>(0, n - len)(rng) : 0;
      std::vector<Eigen::Vector3d> window(traj.p_WBall_m.begin() + start,
                                          traj.p_WBall_m.begin() + start + len);
      const std::vector<Eigen::Vector3d> filled = interpolateGaps(window);
      for (int k = 0; k + 1 < len; ++k) {
        const Eigen::Vector3d u = norm.toNet(filled[k]);
        for (int d = 0; d < 3; ++d) x[(i * L + k) * 3 + d] = static_cast<float>(u[d]);
        if (!window[k + 1].allFinite()) continue;
        const Eigen::Vector3d v = norm.toNet(window[k + 1]);
        for (int d = 0; d < 3; ++d) y[(i * L + k) * 3 + d] = static_cast<float>(v[d]);
        m[i * L + k] = 1.0f;
      }
    }
    return b;
  }

  // Gaussian NLL of the valid next steps, summed per trajectory, [B].
  torch::Tensor loss(const Batch& b) const {
    torch::Tensor h = std::get<0>(net->lstm->forward(b.x));
    torch::Tensor out = net->head->forward(h);
    torch::Tensor mean = b.x + out.slice(2, 0, 3);
    torch::Tensor log_sigma = torch::clamp(out.slice(2, 3, 6), -12.0, 5.0);
    torch::Tensor terms = 0.5 * ((b.y - mean).pow(2) * torch::exp(-2 * log_sigma) +
                                 2 * log_sigma + std::log(2 * std::numbers::pi));
    return (terms * b.mask).sum({1, 2});
  }
};

namespace {

void checkConfig(const LstmConfig& c) {
  const char* where = "LstmForecaster";
  TTLAB_CHECK(c.dt_s > 0, where, "dt_s = ", c.dt_s, ", expected > 0");
  TTLAB_CHECK(c.hidden_units >= 1, where, "hidden_units = ", c.hidden_units, ", expected >= 1");
  TTLAB_CHECK(c.layers >= 1, where, "layers = ", c.layers, ", expected >= 1");
  TTLAB_CHECK(c.train_window_steps >= 2, where, "train_window_steps = ", c.train_window_steps,
              ", expected >= 2");
}

}  // namespace

LstmForecaster LstmForecaster::train(std::span<const SampledTrajectory> trajectories,
                                     const LstmConfig& config, const NnTrainOptions& options,
                                     TrainReport* report) {
  const char* where = "LstmForecaster::train";
  checkConfig(config);
  TTLAB_CHECK(trajectories.size() >= 2, where, "got ", trajectories.size(),
              " trajectories, expected at least 2");
  for (std::size_t i = 0; i < trajectories.size(); ++i) {
    TTLAB_CHECK(std::abs(trajectories[i].dt_s - config.dt_s) <= 1e-9 * config.dt_s, where,
                "trajectory ", i, " has dt ", trajectories[i].dt_s, " s, the model ",
                config.dt_s, " s");
    TTLAB_CHECK(trajectories[i].size() >= 2, where, "trajectory ", i, " has ",
                trajectories[i].size(), " steps, expected >= 2");
  }
  TTLAB_CHECK(options.batch_size >= 1 && options.max_epochs >= 1 && options.patience >= 1, where,
              "batch_size, max_epochs and patience must be >= 1");
  TTLAB_CHECK(options.learning_rate > 0 && options.lr_decay > 0 && options.lr_decay <= 1, where,
              "learning_rate = ", options.learning_rate, ", lr_decay = ", options.lr_decay,
              ", expected learning_rate > 0 and 0 < lr_decay <= 1");
  TTLAB_CHECK(options.validation_fraction > 0 && options.validation_fraction < 1, where,
              "validation_fraction = ", options.validation_fraction, ", expected in (0, 1)");
  const std::vector<SampledTrajectory> cleaned =
      detail::cleanedTrainingSet(trajectories, options.clean_outliers_m, where);
  if (!cleaned.empty()) trajectories = cleaned;
  const auto t_start = std::chrono::steady_clock::now();
  setTorchThreads(options.threads);

  auto split_rng = makeRng(options.seed, {1});
  auto [train_idx, val_idx] = detail::splitIndices(static_cast<int>(trajectories.size()),
                                                   options.validation_fraction, split_rng);
  std::vector<SampledTrajectory> train_set;
  for (int i : train_idx) train_set.push_back(trajectories[i]);

  auto impl = std::make_shared<Impl>();
  impl->config = config;
  impl->norm = Normalizer::fit(train_set);
  torch::manual_seed(options.seed);
  impl->net = std::make_shared<LstmNet>(config);

  std::vector<Batch> val_batches;
  {
    auto val_rng = makeRng(options.seed, {2});
    for (std::size_t s = 0; s < val_idx.size(); s += options.batch_size) {
      const std::size_t e = std::min(val_idx.size(), s + options.batch_size);
      val_batches.push_back(
          impl->makeBatch(trajectories, std::span<const int>(val_idx).subspan(s, e - s), val_rng));
    }
  }
  auto validate = [&] {
    torch::NoGradGuard no_grad;
    double sum = 0;
    for (const auto& b : val_batches) sum += impl->loss(b).sum().item<double>();
    return sum / val_idx.size();
  };

  torch::optim::Adam optimizer(impl->net->parameters(),
                               torch::optim::AdamOptions(options.learning_rate));
  TrainReport rep;
  rep.best_validation_loss = std::numeric_limits<double>::infinity();
  std::vector<torch::Tensor> best = detail::snapshotParameters(*impl->net);
  std::vector<int> order(train_set.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  const int batches = static_cast<int>((order.size() + options.batch_size - 1) / options.batch_size);
  int since_best = 0;
  for (int epoch = 1; epoch <= options.max_epochs; ++epoch) {
    auto rng = makeRng(options.seed, {3, static_cast<std::uint64_t>(epoch)});
    std::shuffle(order.begin(), order.end(), rng);
    for (auto& group : optimizer.param_groups()) {
      static_cast<torch::optim::AdamOptions&>(group.options())
          .lr(options.learning_rate * std::pow(options.lr_decay, epoch - 1));
    }
    double train_sum = 0;
    for (int bi = 0; bi < batches; ++bi) {
      const std::size_t s = static_cast<std::size_t>(bi) * options.batch_size;
      const std::size_t e = std::min(order.size(), s + options.batch_size);
      Batch b = impl->makeBatch(train_set, std::span<const int>(order).subspan(s, e - s), rng);
      optimizer.zero_grad();
      torch::Tensor per_example = impl->loss(b);
      per_example.mean().backward();
      // LSTMs on long sequences need clipped gradients to train stably.
      torch::nn::utils::clip_grad_norm_(impl->net->parameters(), 10.0);
      optimizer.step();
      train_sum += per_example.sum().item<double>();
      if (options.on_batch) options.on_batch(epoch, bi + 1, batches);
    }
    EpochReport er;
    er.epoch = epoch;
    er.train_loss = train_sum / order.size();
    er.validation_loss = validate();
    er.improved = er.validation_loss < rep.best_validation_loss;
    er.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    if (er.improved) {
      rep.best_validation_loss = er.validation_loss;
      rep.best_epoch = epoch;
      best = detail::snapshotParameters(*impl->net);
      since_best = 0;
    } else {
      ++since_best;
    }
    rep.epochs.push_back(er);
    if (options.on_epoch) options.on_epoch(er);
    if (since_best >= options.patience) {
      rep.stopped_early = epoch < options.max_epochs;
      break;
    }
  }
  detail::restoreParameters(best, impl->net.get());
  impl->net->eval();
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (report != nullptr) *report = rep;
  return LstmForecaster(impl);
}

BallForecast LstmForecaster::forecast(std::span<const BallObservation> observations,
                                      const ForecastGrid& grid, int num_samples,
                                      std::mt19937_64& rng) const {
  const char* where = "LstmForecaster::forecast";
  TTLAB_CHECK(num_samples >= 2, where, "num_samples = ", num_samples, ", expected >= 2");
  const double dt = impl_->config.dt_s;
  TTLAB_CHECK(std::abs(grid.dt_s - dt) <= 1e-9 * dt, where, "grid dt ", grid.dt_s,
              " s, the model's is ", dt, " s");
  int first = -1;
  for (std::size_t i = 0; i < observations.size(); ++i) {
    if (observations[i].valid()) {
      first = static_cast<int>(i);
      break;
    }
  }
  TTLAB_CHECK(first >= 0, where, "no valid observation to start from");
  const double origin = observations[first].t_s;
  auto stepOf = [&](double t_s, const char* what) {
    const double steps = (t_s - origin) / dt;
    const int k = static_cast<int>(std::lround(steps));
    TTLAB_CHECK(std::abs(steps - k) < 0.25 && k >= 0, where, what, " time ", t_s,
                " s is not on the model's grid at or after the first valid observation (",
                origin, " s, dt ", dt, " s)");
    return k;
  };
  // Observed inputs per step from the first valid observation.
  std::vector<Eigen::Vector3d> observed;
  for (std::size_t i = first; i < observations.size(); ++i) {
    if (!observations[i].valid()) continue;
    const int k = stepOf(observations[i].t_s, "observation");
    if (k >= static_cast<int>(observed.size())) {
      observed.resize(k + 1, Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
    }
    observed[k] = impl_->norm.toNet(observations[i].p_WBall_m);
  }
  std::vector<int> steps(grid.num_steps);
  int last_step = 0;
  for (int j = 0; j < grid.num_steps; ++j) {
    steps[j] = stepOf(grid.time(j), "grid");
    last_step = std::max(last_step, steps[j]);
  }

  c10::InferenceMode inference;
  const int S = num_samples;
  // values[k]: the samples' positions at step k ([S, 3], normalised): the observation at step 0,
  // afterwards each step's prediction from the step before.
  std::vector<std::vector<float>> values(last_step + 1, std::vector<float>(3 * S));
  for (int s = 0; s < S; ++s) {
    for (int d = 0; d < 3; ++d) values[0][3 * s + d] = static_cast<float>(observed[0][d]);
  }
  torch::Tensor input = torch::empty({S, 1, 3});
  std::tuple<torch::Tensor, torch::Tensor> state = {
      torch::zeros({impl_->config.layers, S, impl_->config.hidden_units}),
      torch::zeros({impl_->config.layers, S, impl_->config.hidden_units})};
  std::normal_distribution<float> normal(0.0f, 1.0f);
  const int observed_steps = static_cast<int>(observed.size());
  for (int k = 0; k < last_step; ++k) {
    // Input at step k: the observation if there is one, otherwise the sample's own prediction.
    float* in = input.data_ptr<float>();
    const bool have_obs = k < observed_steps && observed[k].allFinite();
    for (int s = 0; s < S; ++s) {
      for (int d = 0; d < 3; ++d) {
        in[3 * s + d] = have_obs ? static_cast<float>(observed[k][d]) : values[k][3 * s + d];
      }
    }
    auto [h, new_state] = impl_->net->lstm->forward(input, state);
    state = new_state;
    torch::Tensor out = impl_->net->head->forward(h.view({S, -1})).contiguous();
    const float* o = out.data_ptr<float>();
    for (int s = 0; s < S; ++s) {
      for (int d = 0; d < 3; ++d) {
        const float log_sigma = std::clamp(o[6 * s + 3 + d], -12.0f, 5.0f);
        values[k + 1][3 * s + d] =
            in[3 * s + d] + o[6 * s + d] + std::exp(log_sigma) * normal(rng);
      }
    }
  }

  BallForecast f;
  f.t_s.resize(grid.num_steps);
  f.samples_WBall_m.assign(S, std::vector<Eigen::Vector3d>(grid.num_steps));
  for (int j = 0; j < grid.num_steps; ++j) {
    f.t_s[j] = grid.time(j);
    for (int s = 0; s < S; ++s) {
      const float* v = &values[steps[j]][3 * s];
      f.samples_WBall_m[s][j] = impl_->norm.toMetres(Eigen::Vector3d(v[0], v[1], v[2]));
    }
  }
  setMomentsFromSamples(&f);
  return f;
}

const LstmConfig& LstmForecaster::config() const { return impl_->config; }

std::string LstmForecaster::toBytes() const {
  const LstmConfig& c = impl_->config;
  detail::HeaderFields fields = {
      {"dt_s", detail::headerNumber(c.dt_s)},
      {"hidden_units", std::to_string(c.hidden_units)},
      {"layers", std::to_string(c.layers)},
      {"train_window_steps", std::to_string(c.train_window_steps)},
  };
  impl_->norm.write(&fields);
  return detail::modelFileBytes("lstm", fields, *impl_->net);
}

LstmForecaster LstmForecaster::fromBytes(const std::string& bytes, const std::string& source) {
  const detail::ModelFile file = detail::parseModelFile(bytes, source, "lstm");
  auto impl = std::make_shared<Impl>();
  LstmConfig& c = impl->config;
  c.dt_s = file.number("dt_s");
  // Bounds far above any trained model's, so a corrupt header cannot ask for a huge network.
  c.hidden_units = file.integer("hidden_units", 1, 4096);
  c.layers = file.integer("layers", 1, 64);
  c.train_window_steps = file.integer("train_window_steps", 2, 1000000);
  try {
    checkConfig(c);
  } catch (const std::invalid_argument& e) {
    file.fail(std::string("invalid config in header: ") + e.what());
  }
  impl->norm = Normalizer::read(file);
  impl->net = std::make_shared<LstmNet>(c);
  detail::loadParameters(file, impl->net.get());
  impl->net->eval();
  return LstmForecaster(impl);
}

}  // namespace ttlab::nn
