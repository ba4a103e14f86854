// Internal to core/forecast/nn (LibTorch): the training loop the TVAE and the LSTM share. Adam on
// mini-batches of a seeded shuffle of the training set, the learning rate decayed per epoch
// (NnTrainOptions::lr_decay), a validation loss after each epoch, and early stopping: after
// `patience` epochs without a lower validation loss training stops and the network gets back the
// best epoch's weights.
//
// Random streams: epoch e shuffles and draws its batches from makeRng(seed, {3, e}); the callers
// use {1} for the split and {2} for the validation batches.
#pragma once

#include <torch/torch.h>

#include <chrono>
#include <functional>
#include <random>
#include <span>

#include "core/forecast/ball_forecaster.h"
#include "core/forecast/nn/nn_training.h"

namespace ttlab::nn::detail {

struct EarlyStoppingTask {
  int train_size = 0;  // training examples, indexed [0, train_size)
  // Per-example loss [B] of the mini-batch of these training examples, drawn from `rng`.
  std::function<torch::Tensor(std::span<const int> indices, std::mt19937_64& rng)> batch_loss;
  // Mean loss per example on the (fixed) validation set, without gradients.
  std::function<double()> validation_loss;
  // Optional: called between the backward pass and the optimiser step (e.g. gradient clipping).
  std::function<void()> before_step;
};

// Trains `net` in place; times in the report are from `t_start`.
TrainReport trainWithEarlyStopping(torch::nn::Module* net, const NnTrainOptions& options,
                                   const EarlyStoppingTask& task,
                                   std::chrono::steady_clock::time_point t_start);

// The checks both trainers make on their inputs: >= 2 trajectories of the model's dt with >= 2
// steps each, and usable options (std::invalid_argument naming `where`).
void checkTrainingInputs(std::span<const SampledTrajectory> trajectories, double dt_s,
                         const NnTrainOptions& options, const char* where);

}  // namespace ttlab::nn::detail
