// The neural ball forecasters (core/forecast/nn: TVAE and LSTM, LibTorch) behind an interface
// that the module ttlab_nn_module implements (module_loader.h), so that only the commands that
// train or run a network load LibTorch. Configs and options are core/forecast/nn's plain structs.
#pragma once

#include <memory>
#include <span>
#include <string>

#include "core/forecast/ball_forecaster.h"
#include "core/forecast/nn/lstm_forecaster.h"
#include "core/forecast/nn/nn_training.h"
#include "core/forecast/nn/tvae.h"

namespace ttlab::experiments {

class NnModels {
 public:
  virtual ~NnModels() = default;

  // nn::TvaeForecaster::train, nn::LstmForecaster::train.
  virtual std::shared_ptr<const BallForecaster> trainTvae(
      std::span<const SampledTrajectory> trajectories, const nn::TvaeConfig& config,
      const nn::NnTrainOptions& options, nn::TrainReport* report = nullptr) const = 0;
  virtual std::shared_ptr<const BallForecaster> trainLstm(
      std::span<const SampledTrajectory> trajectories, const nn::LstmConfig& config,
      const nn::NnTrainOptions& options, nn::TrainReport* report = nullptr) const = 0;
  // A model file's bytes: kind "tvae" or "lstm" (the file's `kind` line); errors as fromBytes.
  virtual std::shared_ptr<const BallForecaster> fromBytes(const std::string& kind,
                                                          const std::string& bytes,
                                                          const std::string& source) const = 0;
  // `model` must come from this interface. toBytes: its model file; tvaeConfig: a TVAE's config.
  virtual std::string toBytes(const BallForecaster& model) const = 0;
  virtual nn::TvaeConfig tvaeConfig(const BallForecaster& tvae) const = 0;

  // nn::setTorchThreads, nn::blasLibraryPath.
  virtual void setTorchThreads(int threads) const = 0;
  virtual std::string blasLibraryPath() const = 0;
};

// Loads the module on first use (std::runtime_error if it cannot be loaded).
const NnModels& nnModels();

}  // namespace ttlab::experiments
