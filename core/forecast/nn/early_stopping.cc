#include "core/forecast/nn/early_stopping.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/check.h"
#include "core/forecast/nn/torch_support.h"
#include "core/random.h"

namespace ttlab::nn::detail {
namespace {

double secondsSince(std::chrono::steady_clock::time_point t_start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
}

// One pass over the training set in the epoch's order; returns the summed per-example loss.
double trainEpoch(int epoch, const NnTrainOptions& options, const EarlyStoppingTask& task,
                  torch::optim::Adam* optimizer, std::vector<int>* order) {
  auto rng = makeRng(options.seed, {3, static_cast<std::uint64_t>(epoch)});
  std::shuffle(order->begin(), order->end(), rng);
  for (auto& group : optimizer->param_groups()) {
    static_cast<torch::optim::AdamOptions&>(group.options())
        .lr(options.learning_rate * std::pow(options.lr_decay, epoch - 1));
  }
  const int batches = static_cast<int>((order->size() + options.batch_size - 1) / options.batch_size);
  double train_sum = 0;
  for (int bi = 0; bi < batches; ++bi) {
    if (options.stop_requested && options.stop_requested()) {
      throw TrainingStopped("training stopped on request in epoch " + std::to_string(epoch) +
                            ", batch " + std::to_string(bi + 1) + " of " + std::to_string(batches));
    }
    const std::size_t s = static_cast<std::size_t>(bi) * options.batch_size;
    const std::size_t e = std::min(order->size(), s + options.batch_size);
    optimizer->zero_grad();
    torch::Tensor per_example = task.batch_loss(std::span<const int>(*order).subspan(s, e - s), rng);
    per_example.mean().backward();
    if (task.before_step) task.before_step();
    optimizer->step();
    train_sum += per_example.sum().item<double>();
    if (options.on_batch) options.on_batch(epoch, bi + 1, batches);
  }
  return train_sum;
}

}  // namespace

TrainReport trainWithEarlyStopping(torch::nn::Module* net, const NnTrainOptions& options,
                                   const EarlyStoppingTask& task,
                                   std::chrono::steady_clock::time_point t_start) {
  torch::optim::Adam optimizer(net->parameters(), torch::optim::AdamOptions(options.learning_rate));
  TrainReport rep;
  rep.best_validation_loss = std::numeric_limits<double>::infinity();
  std::vector<torch::Tensor> best = snapshotParameters(*net);
  std::vector<int> order(task.train_size);
  for (int i = 0; i < task.train_size; ++i) order[i] = i;
  int since_best = 0;
  for (int epoch = 1; epoch <= options.max_epochs; ++epoch) {
    const double train_sum = trainEpoch(epoch, options, task, &optimizer, &order);
    EpochReport er;
    er.epoch = epoch;
    er.train_loss = train_sum / order.size();
    er.validation_loss = task.validation_loss();
    er.improved = er.validation_loss < rep.best_validation_loss;
    er.elapsed_s = secondsSince(t_start);
    if (er.improved) {
      rep.best_validation_loss = er.validation_loss;
      rep.best_epoch = epoch;
      best = snapshotParameters(*net);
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
  restoreParameters(best, net);
  net->eval();
  rep.seconds = secondsSince(t_start);
  return rep;
}

void checkTrainingInputs(std::span<const SampledTrajectory> trajectories, double dt_s,
                         const NnTrainOptions& options, const char* where) {
  TTLAB_CHECK(trajectories.size() >= 2, where, "got ", trajectories.size(),
              " trajectories, expected at least 2");
  for (std::size_t i = 0; i < trajectories.size(); ++i) {
    TTLAB_CHECK(std::abs(trajectories[i].dt_s - dt_s) <= 1e-9 * dt_s, where, "trajectory ", i,
                " has dt ", trajectories[i].dt_s, " s, the model ", dt_s, " s");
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
}

}  // namespace ttlab::nn::detail
