// Training options and reports shared by the neural forecasters (TVAE, LSTM), and the LibTorch
// run-time settings they depend on. No torch types here: callers stay free of torch headers.
//
// Determinism: given the same data, options and seed, training gives bit-identical weights when
// `threads` is 1 (weights initialised after torch::manual_seed(seed); every other random draw —
// split, shuffles, cut points, augmentation, reparameterisation noise — comes from
// ttlab::makeRng(seed, {...})). With more threads BLAS reductions may be reordered.
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ttlab::nn {

struct EpochReport {
  int epoch = 0;                // 1-based
  double train_loss = 0.0;      // mean loss per trajectory over the epoch's mini-batches
  double validation_loss = 0.0; // same loss on the fixed validation batches
  bool improved = false;        // best validation loss so far
  double elapsed_s = 0.0;       // wall time since training started
};

struct NnTrainOptions {
  int max_epochs = 200;
  int batch_size = 64;
  double learning_rate = 1e-3;       // Adam, first epoch
  // Learning rate of epoch e (1-based) = learning_rate * lr_decay^(e - 1): a slow exponential
  // decay lets the last epochs settle the fine detail that a constant rate keeps shaking.
  double lr_decay = 1.0;
  double validation_fraction = 0.1;  // of the trajectories, held out after a seeded shuffle
  int patience = 20;                 // stop after this many epochs without improvement
  std::uint64_t seed = 1;
  int threads = 1;                   // LibTorch intra-op threads while training
  // Input augmentation of the observed part (thesis 4.3.4): each observed step is dropped with
  // missing_prob, or replaced by a uniform draw over the training data's bounding box with
  // outlier_prob.
  double missing_prob = 0.1;
  double outlier_prob = 0.02;
  // > 0: every training trajectory first loses the observations that withoutOutliers
  // (core/ball/trajectory_cleaning.h) cannot confirm within this distance (m), so vision's gross
  // outliers are not learned as targets. 0 (the thesis): every report is a target.
  double clean_outliers_m = 0.0;
  std::function<void(const EpochReport&)> on_epoch;                 // optional
  std::function<void(int epoch, int batch, int batches)> on_batch;  // optional progress
  // Optional: polled before every mini-batch; true ends training with TrainingStopped, so that a
  // caller can honour an interrupt within one batch.
  std::function<bool()> stop_requested;
};

// Training ended early because NnTrainOptions::stop_requested returned true; no model results.
class TrainingStopped : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TrainReport {
  std::vector<EpochReport> epochs;
  int best_epoch = 0;  // the returned model holds this epoch's weights
  double best_validation_loss = 0.0;
  bool stopped_early = false;
  double seconds = 0.0;
};

// Sets LibTorch's intra-op and (once per process) inter-op thread counts; threads >= 1.
void setTorchThreads(int threads);
int torchThreads();

// Path of the shared library that provides the BLAS sgemm_ LibTorch calls (resolved through the
// dynamic linker), e.g. ".../openblas-openmp/libblas.so.3"; empty if it cannot be determined.
std::string blasLibraryPath();

}  // namespace ttlab::nn
