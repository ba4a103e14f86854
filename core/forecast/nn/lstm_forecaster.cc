#include "core/forecast/nn/lstm_forecaster.h"

#include <chrono>
#include <cmath>
#include <numbers>

#include "core/check.h"
#include "core/forecast/nn/early_stopping.h"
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
  detail::checkTrainingInputs(trajectories, config.dt_s, options, where);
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

  detail::EarlyStoppingTask task;
  task.train_size = static_cast<int>(train_set.size());
  task.batch_loss = [&](std::span<const int> indices, std::mt19937_64& rng) {
    return impl->loss(impl->makeBatch(train_set, indices, rng));
  };
  task.validation_loss = validate;
  // LSTMs on long sequences need clipped gradients to train stably.
  task.before_step = [&] { torch::nn::utils::clip_grad_norm_(impl->net->parameters(), 10.0); };
  const TrainReport rep = detail::trainWithEarlyStopping(impl->net.get(), options, task, t_start);
  if (report != nullptr) *report = rep;
  return LstmForecaster(impl);
}

namespace {

// The grid step of t_s from `origin_s`; std::invalid_argument naming `what` off the grid or before
// the origin.
int lstmStep(double t_s, double origin_s, double dt_s, const char* what) {
  const double steps = (t_s - origin_s) / dt_s;
  const int k = static_cast<int>(std::lround(steps));
  TTLAB_CHECK(std::abs(steps - k) < 0.25 && k >= 0, "LstmForecaster::forecast", what, " time ",
              t_s, " s is not on the model's grid at or after the first valid observation (",
              origin_s, " s, dt ", dt_s, " s)");
  return k;
}

// Normalised observed inputs per step from the first valid observation (NaN = none at a step);
// *origin_s = that observation's time.
std::vector<Eigen::Vector3d> observedInputs(std::span<const BallObservation> observations,
                                            double dt_s, const Normalizer& norm,
                                            double* origin_s) {
  int first = -1;
  for (std::size_t i = 0; i < observations.size(); ++i) {
    if (observations[i].valid()) {
      first = static_cast<int>(i);
      break;
    }
  }
  TTLAB_CHECK(first >= 0, "LstmForecaster::forecast", "no valid observation to start from");
  *origin_s = observations[first].t_s;
  std::vector<Eigen::Vector3d> observed;
  for (std::size_t i = first; i < observations.size(); ++i) {
    if (!observations[i].valid()) continue;
    const int k = lstmStep(observations[i].t_s, *origin_s, dt_s, "observation");
    if (k >= static_cast<int>(observed.size())) {
      observed.resize(k + 1, Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
    }
    observed[k] = norm.toNet(observations[i].p_WBall_m);
  }
  return observed;
}

// values[k]: the S samples' positions at step k ([S, 3], normalised): the observation at step 0,
// afterwards each step's prediction from the step before, fed the observation where there is
// one and the sample's own prediction otherwise.
std::vector<std::vector<float>> rollOut(LstmNet& net, const LstmConfig& config,
                                        const std::vector<Eigen::Vector3d>& observed,
                                        int last_step, int S, std::mt19937_64& rng) {
  std::vector<std::vector<float>> values(last_step + 1, std::vector<float>(3 * S));
  for (int s = 0; s < S; ++s) {
    for (int d = 0; d < 3; ++d) values[0][3 * s + d] = static_cast<float>(observed[0][d]);
  }
  torch::Tensor input = torch::empty({S, 1, 3});
  std::tuple<torch::Tensor, torch::Tensor> state = {
      torch::zeros({config.layers, S, config.hidden_units}),
      torch::zeros({config.layers, S, config.hidden_units})};
  std::normal_distribution<float> normal(0.0f, 1.0f);
  const int observed_steps = static_cast<int>(observed.size());
  for (int k = 0; k < last_step; ++k) {
    float* in = input.data_ptr<float>();
    const bool have_obs = k < observed_steps && observed[k].allFinite();
    for (int s = 0; s < S; ++s) {
      for (int d = 0; d < 3; ++d) {
        in[3 * s + d] = have_obs ? static_cast<float>(observed[k][d]) : values[k][3 * s + d];
      }
    }
    auto [h, new_state] = net.lstm->forward(input, state);
    state = new_state;
    torch::Tensor out = net.head->forward(h.view({S, -1})).contiguous();
    const float* o = out.data_ptr<float>();
    for (int s = 0; s < S; ++s) {
      for (int d = 0; d < 3; ++d) {
        const float log_sigma = std::clamp(o[6 * s + 3 + d], -12.0f, 5.0f);
        values[k + 1][3 * s + d] =
            in[3 * s + d] + o[6 * s + d] + std::exp(log_sigma) * normal(rng);
      }
    }
  }
  return values;
}

}  // namespace

BallForecast LstmForecaster::forecast(std::span<const BallObservation> observations,
                                      const ForecastGrid& grid, int num_samples,
                                      std::mt19937_64& rng) const {
  const char* where = "LstmForecaster::forecast";
  TTLAB_CHECK(num_samples >= 2, where, "num_samples = ", num_samples, ", expected >= 2");
  const double dt = impl_->config.dt_s;
  TTLAB_CHECK(std::abs(grid.dt_s - dt) <= 1e-9 * dt, where, "grid dt ", grid.dt_s,
              " s, the model's is ", dt, " s");
  double origin = 0.0;
  const std::vector<Eigen::Vector3d> observed =
      observedInputs(observations, dt, impl_->norm, &origin);
  std::vector<int> steps(grid.num_steps);
  int last_step = 0;
  for (int j = 0; j < grid.num_steps; ++j) {
    steps[j] = lstmStep(grid.time(j), origin, dt, "grid");
    last_step = std::max(last_step, steps[j]);
  }

  c10::InferenceMode inference;
  const int S = num_samples;
  const std::vector<std::vector<float>> values =
      rollOut(*impl_->net, impl_->config, observed, last_step, S, rng);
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
