// Forecasting subcommands:
//   ttlab train forecaster CONFIG.yaml --data DATASET.csv --out MODEL
//       trains a TVAE or LSTM (config below) on the observed positions of a flight CSV
//       (experiments/lab/forecast_data.h), with a progress bar, the validation loss of every epoch,
//       early stopping on the validation split, deterministic under `seed` with threads: 1.
//   ttlab forecast simulate CONFIG.yaml --out DATASET.csv
//       writes a simulated flight data set (keys: seed, flights: {FlightDataConfig keys}).
// Train config keys (strict):
//   model: tvae | lstm
//   seed: 1
//   tvae: {horizon_steps, hidden_units, hidden_layers, latent_dim, decoder_uses_observations,
//          linear_skip}
//   lstm: {hidden_units, layers, train_window_steps}
//   training: {max_epochs, batch_size, learning_rate, lr_decay, validation_fraction, patience,
//              threads, missing_prob, outlier_prob}
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <unistd.h>

#include "experiments/cli/interrupt.h"
#include "experiments/harness/atomic_file.h"
#include "experiments/harness/cancel.h"
#include "experiments/harness/config_tree.h"
#include "experiments/lab/forecast_data.h"
#include "experiments/lab/nn_models.h"
#include "experiments/harness/params.h"
#include "experiments/cli/subcommand.h"

namespace ttlab::experiments {
namespace {

struct TrainArgs {
  std::string config;
  std::string data;
  std::string out;
};

int trainForecaster(const TrainArgs& args) {
  const ConfigValue root = loadYamlFile(args.config);
  const Params p(root, "");
  const std::string model = p.choice("model", {"tvae", "lstm"});
  const std::uint64_t seed = static_cast<std::uint64_t>(p.integer("seed", 1, 0));
  const nn::TvaeConfig tvae = readTvaeConfig(p.section("tvae"));
  const nn::LstmConfig lstm = readLstmConfig(p.section("lstm"));
  nn::NnTrainOptions options = readTrainOptions(p.section("training"));
  options.seed = seed;
  rejectUnreadKeys(root, "");

  const FlightDataSet data = readFlightCsv(args.data);
  std::fprintf(stderr, "train forecaster: %s on %zu flights from %s, %d thread(s), BLAS %s\n",
               model.c_str(), data.observed.size(), args.data.c_str(), options.threads,
               nnModels().blasLibraryPath().c_str());
  const bool terminal = isatty(fileno(stderr));
  options.on_batch = [&](int epoch, int batch, int batches) {
    if (!terminal) return;
    const int width = 30;
    const int filled = batch * width / batches;
    std::fprintf(stderr, "\repoch %4d [%s%s] %d/%d", epoch, std::string(filled, '#').c_str(),
                 std::string(width - filled, ' ').c_str(), batch, batches);
    std::fflush(stderr);
  };
  options.on_epoch = [&](const nn::EpochReport& e) {
    std::fprintf(stderr, "%sepoch %4d: train loss %.4f  validation loss %.4f%s  (%.1f s)\n",
                 terminal ? "\r" : "", e.epoch, e.train_loss, e.validation_loss,
                 e.improved ? " *" : "", e.elapsed_s);
  };
  nn::TrainReport report;
  if (model == "tvae") {
    const auto m = nnModels().trainTvae(data.observed, tvae, options, &report);
    writeFileAtomically(args.out, nnModels().toBytes(*m));
  } else {
    const auto m = nnModels().trainLstm(data.observed, lstm, options, &report);
    writeFileAtomically(args.out, nnModels().toBytes(*m));
  }
  std::fprintf(stderr,
               "train forecaster: best validation loss %.4f at epoch %d of %zu%s, %.1f s; "
               "saved %s\n",
               report.best_validation_loss, report.best_epoch, report.epochs.size(),
               report.stopped_early ? " (early stop)" : "", report.seconds, args.out.c_str());
  return 0;
}

struct SimulateArgs {
  std::string config;
  std::string out;
};

int simulateDataset(const SimulateArgs& args) {
  const ConfigValue root = loadYamlFile(args.config);
  const Params p(root, "");
  const std::uint64_t seed = static_cast<std::uint64_t>(p.integer("seed", 1, 0));
  const FlightDataConfig flights = readFlightDataConfig(p.section("flights"));
  rejectUnreadKeys(root, "");
  const FlightDataSet data = simulateFlights(flights, seed);
  writeFlightCsv(args.out, data);
  std::fprintf(stderr, "forecast simulate: %zu flights -> %s\n", data.observed.size(),
               args.out.c_str());
  return 0;
}

const bool kTrainGroup = registerSubcommandGroup("train", "Train learned models");
const bool kForecastGroup = registerSubcommandGroup("forecast", "Ball forecasting data sets");

TTLAB_REGISTER_SUBCOMMAND(
    "train forecaster", "Train a TVAE or LSTM ball forecaster on a flight data set",
    [](CLI::App& app) {
      auto args = std::make_shared<TrainArgs>();
      app.add_option("config", args->config, "Training config (YAML)")->required();
      app.add_option("--data", args->data, "Flight data set (CSV)")->required();
      app.add_option("--out", args->out, "Model file to write")->required();
      return [args] {
        installInterruptHandlers();
        try {
          return trainForecaster(*args);
        } catch (const nn::TrainingStopped& e) {
          throw Interrupted(std::string(e.what()) + "; " + args->out +
                            " not written; rerun the command to train");
        }
      };
    });

TTLAB_REGISTER_SUBCOMMAND(
    "forecast simulate", "Write a simulated ball-flight data set (CSV)", [](CLI::App& app) {
      auto args = std::make_shared<SimulateArgs>();
      app.add_option("config", args->config, "Data set config (YAML)")->required();
      app.add_option("--out", args->out, "CSV file to write")->required();
      return [args] { return simulateDataset(*args); };
    });

}  // namespace
}  // namespace ttlab::experiments
