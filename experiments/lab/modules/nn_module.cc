// The module ttlab_nn_module (experiments/lab/nn_models.h): core/forecast/nn with LibTorch.
#include <stdexcept>

#include "experiments/lab/nn_models.h"

namespace ttlab::experiments {
namespace {

class TorchNnModels final : public NnModels {
 public:
  std::shared_ptr<const BallForecaster> trainTvae(std::span<const SampledTrajectory> trajectories,
                                                  const nn::TvaeConfig& config,
                                                  const nn::NnTrainOptions& options,
                                                  nn::TrainReport* report) const override {
    return std::make_shared<const nn::TvaeForecaster>(
        nn::TvaeForecaster::train(trajectories, config, options, report));
  }

  std::shared_ptr<const BallForecaster> trainLstm(std::span<const SampledTrajectory> trajectories,
                                                  const nn::LstmConfig& config,
                                                  const nn::NnTrainOptions& options,
                                                  nn::TrainReport* report) const override {
    return std::make_shared<const nn::LstmForecaster>(
        nn::LstmForecaster::train(trajectories, config, options, report));
  }

  std::shared_ptr<const BallForecaster> fromBytes(const std::string& kind, const std::string& bytes,
                                                  const std::string& source) const override {
    if (kind == "lstm") {
      return std::make_shared<const nn::LstmForecaster>(nn::LstmForecaster::fromBytes(bytes, source));
    }
    return std::make_shared<const nn::TvaeForecaster>(nn::TvaeForecaster::fromBytes(bytes, source));
  }

  std::string toBytes(const BallForecaster& model) const override {
    if (const auto* tvae = dynamic_cast<const nn::TvaeForecaster*>(&model)) return tvae->toBytes();
    if (const auto* lstm = dynamic_cast<const nn::LstmForecaster*>(&model)) return lstm->toBytes();
    throw std::invalid_argument("NnModels::toBytes: " + model.name() + " is not a network");
  }

  nn::TvaeConfig tvaeConfig(const BallForecaster& tvae) const override {
    const auto* model = dynamic_cast<const nn::TvaeForecaster*>(&tvae);
    if (model == nullptr) {
      throw std::invalid_argument("NnModels::tvaeConfig: " + tvae.name() + " is not a TVAE");
    }
    return model->config();
  }

  void setTorchThreads(int threads) const override { nn::setTorchThreads(threads); }
  std::string blasLibraryPath() const override { return nn::blasLibraryPath(); }
};

}  // namespace
}  // namespace ttlab::experiments

extern "C" const void* ttlab_module_ttlab_nn_module() {
  static const ttlab::experiments::TorchNnModels models;
  return &models;
}
