// Recursive LSTM baseline for ball forecasting (thesis 4.2, 4.4): an LSTM reads one normalised
// position per step and outputs a Gaussian over the next position (mean = input + predicted
// increment, learned diagonal variance). To forecast farther it feeds its own sampled predictions
// back as inputs ("recursive"), which is why its error grows with the horizon.
//
// Training: teacher forcing on whole trajectories (random windows of train_window_steps when
// longer), Gaussian negative log-likelihood of every valid next step; missing inputs are filled by
// linear interpolation between valid neighbours. At prediction a missing observation is replaced
// by the model's own prediction, as beyond the last observation.
// Time: the first valid observation is the first input; grid times must be on its dt grid and
// after it. Mean and covariance are the empirical moments of the samples.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "core/forecast/ball_forecaster.h"
#include "core/forecast/nn/nn_training.h"

namespace ttlab::nn {

struct LstmConfig {
  double dt_s = 1.0 / 180.0;
  int hidden_units = 128;
  int layers = 1;
  int train_window_steps = 200;  // longest training sequence; longer ones are windowed
};

class LstmForecaster final : public BallForecaster {
 public:
  // NnTrainOptions' augmentation probabilities are not used (see above).
  static LstmForecaster train(std::span<const SampledTrajectory> trajectories,
                              const LstmConfig& config, const NnTrainOptions& options,
                              TrainReport* report = nullptr);
  // A model file's bytes (format: core/forecast/nn/model_file.h) and back. fromBytes throws
  // std::runtime_error "model file <source>: ..." for a corrupt or mismatched file.
  static LstmForecaster fromBytes(const std::string& bytes, const std::string& source);
  std::string toBytes() const;

  std::string name() const override { return "lstm"; }
  // num_samples >= 2.
  BallForecast forecast(std::span<const BallObservation> observations, const ForecastGrid& grid,
                        int num_samples, std::mt19937_64& rng) const override;

  const LstmConfig& config() const;

  struct Impl;

 private:
  explicit LstmForecaster(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<Impl> impl_;
};

}  // namespace ttlab::nn
