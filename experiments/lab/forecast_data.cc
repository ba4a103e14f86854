#include "experiments/lab/forecast_data.h"

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>

#include "core/ball/ball_physics.h"
#include "core/random.h"
#include "experiments/harness/atomic_file.h"
#include "experiments/harness/cancel.h"
#include "experiments/harness/csv.h"
#include "experiments/lab/nn_models.h"

namespace ttlab::experiments {
namespace {

constexpr double kFrameDt = 1.0 / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void readRange(const Params& p, const char* key, double range[2]) {
  const std::vector<double> v = p.numbers(key, std::vector<double>{range[0], range[1]});
  if (v.size() != 2 || v[0] > v[1]) p.fail(key, "expected [min, max] with min <= max");
  range[0] = v[0];
  range[1] = v[1];
}

}  // namespace

FlightDataConfig readFlightDataConfig(const Params& p) {
  FlightDataConfig c;
  c.count = static_cast<int>(p.integer("count", c.count, 1, 1000000));
  c.max_steps = static_cast<int>(p.integer("max_steps", c.max_steps, 2, 100000));
  c.noise_m = p.number("noise_m", c.noise_m, 0.0, 1.0);
  c.missing_prob = p.number("missing_prob", c.missing_prob, 0.0, 1.0);
  c.outlier_prob = p.number("outlier_prob", c.outlier_prob, 0.0, 1.0);
  if (c.missing_prob + c.outlier_prob > 1.0) {
    p.fail("outlier_prob", "missing_prob + outlier_prob must not exceed 1");
  }
  readRange(p, "x_range_m", c.x_range_m);
  readRange(p, "z_range_m", c.z_range_m);
  readRange(p, "vx_range_mps", c.vx_range_mps);
  readRange(p, "vy_range_mps", c.vy_range_mps);
  readRange(p, "vz_range_mps", c.vz_range_mps);
  c.spin_max_rad_s = p.number("spin_max_rad_s", c.spin_max_rad_s, 0.0, 2000.0);
  return c;
}

FlightDataSet simulateFlights(const FlightDataConfig& c, std::uint64_t seed) {
  FlightDataSet d;
  FlightOptions options;
  options.duration_s = (c.max_steps - 1) * kFrameDt;
  options.sample_dt_s = kFrameDt;
  for (int i = 0; i < c.count; ++i) {
    auto rng = makeRng(seed, {static_cast<std::uint64_t>(i)});
    auto uniform = [&](const double r[2]) {
      return std::uniform_real_distribution<double>(r[0], r[1])(rng);
    };
    BallState s;
    s.p_W = {uniform(c.x_range_m), 1.6, uniform(c.z_range_m)};
    s.v_W = {uniform(c.vx_range_mps), -uniform(c.vy_range_mps), uniform(c.vz_range_mps)};
    std::normal_distribution<double> normal(0.0, 1.0);
    if (c.spin_max_rad_s > 0) {
      Eigen::Vector3d axis(normal(rng), normal(rng), normal(rng));
      const double spin_norm = std::uniform_real_distribution<double>(0.0, c.spin_max_rad_s)(rng);
      s.w_W = spin_norm * axis.normalized();
    }
    const Flight f = simulateBallFlight(BallParams{}, TableGeometry{}, tableSurface(), s, options);
    SampledTrajectory truth, seen;
    truth.dt_s = seen.dt_s = kFrameDt;
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (const auto& sample : f.samples) {
      const Eigen::Vector3d& p = sample.state.p_W;
      truth.p_WBall_m.push_back(p);
      const double r = unit(rng);
      Eigen::Vector3d o = p + c.noise_m * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      if (r < c.missing_prob) {
        o.setConstant(kNaN);
      } else if (r < c.missing_prob + c.outlier_prob) {
        // Anywhere over the table, up to 1 m above it: what a wrong detection triangulates to.
        o = {unit(rng) * 1.6 - 0.8, unit(rng) * 3.0 - 1.5, 0.76 + unit(rng)};
      }
      seen.p_WBall_m.push_back(o);
    }
    d.truth.push_back(std::move(truth));
    d.observed.push_back(std::move(seen));
    d.hit_net.push_back(f.hit_net);
  }
  return d;
}

nn::TvaeConfig readTvaeConfig(const Params& p) {
  nn::TvaeConfig c;
  c.horizon_steps = static_cast<int>(p.integer("horizon_steps", c.horizon_steps, 2, 100000));
  c.hidden_units = static_cast<int>(p.integer("hidden_units", c.hidden_units, 1, 65536));
  c.hidden_layers = static_cast<int>(p.integer("hidden_layers", c.hidden_layers, 1, 16));
  c.latent_dim = static_cast<int>(p.integer("latent_dim", c.latent_dim, 1, 4096));
  c.decoder_uses_observations = p.boolean("decoder_uses_observations", c.decoder_uses_observations);
  c.linear_skip = p.boolean("linear_skip", c.linear_skip);
  c.prior_path_weight = p.number("prior_path_weight", c.prior_path_weight, 0.0, 1.0);
  c.output = nn::parseTvaeOutput(
      p.choice("output", {"absolute", "residual"}, nn::tvaeOutputName(c.output)));
  c.baseline_fit_steps =
      static_cast<int>(p.integer("baseline_fit_steps", c.baseline_fit_steps, 2, 100000));
  c.baseline_bounce = p.boolean("baseline_bounce", c.baseline_bounce);
  c.baseline_drag = p.boolean("baseline_drag", c.baseline_drag);
  return c;
}

nn::LstmConfig readLstmConfig(const Params& p) {
  nn::LstmConfig c;
  c.hidden_units = static_cast<int>(p.integer("hidden_units", c.hidden_units, 1, 65536));
  c.layers = static_cast<int>(p.integer("layers", c.layers, 1, 16));
  c.train_window_steps =
      static_cast<int>(p.integer("train_window_steps", c.train_window_steps, 2, 100000));
  return c;
}

nn::NnTrainOptions readTrainOptions(const Params& p, const nn::NnTrainOptions& defaults) {
  nn::NnTrainOptions o = defaults;
  o.max_epochs = static_cast<int>(p.integer("max_epochs", o.max_epochs, 1, 1000000));
  o.batch_size = static_cast<int>(p.integer("batch_size", o.batch_size, 1, 100000));
  o.learning_rate = p.number("learning_rate", o.learning_rate, 1e-9, 10.0);
  o.lr_decay = p.number("lr_decay", o.lr_decay, 1e-6, 1.0);
  o.validation_fraction = p.number("validation_fraction", o.validation_fraction, 0.001, 0.999);
  o.patience = static_cast<int>(p.integer("patience", o.patience, 1, 1000000));
  o.threads = static_cast<int>(p.integer("threads", o.threads, 1, 256));
  o.missing_prob = p.number("missing_prob", o.missing_prob, 0.0, 1.0);
  o.outlier_prob = p.number("outlier_prob", o.outlier_prob, 0.0, 1.0);
  o.clean_outliers_m = p.number("clean_outliers_m", o.clean_outliers_m, 0.0, 10.0);
  // Minutes of training must yield to an interrupt (cancel.h).
  o.stop_requested = [] { return stopRequested(); };
  return o;
}

std::shared_ptr<const BallForecaster> loadForecasterModel(const std::string& path) {
  const std::string text = readFile(path);
  const auto kind_at = text.find("\nkind ");
  const std::string kind =
      kind_at == std::string::npos ? "" : text.substr(kind_at + 6, text.find('\n', kind_at + 1) - kind_at - 6);
  // Anything but an LSTM goes to the TVAE loader, whose error names what is wrong with the file.
  return nnModels().fromBytes(kind == "lstm" ? "lstm" : "tvae", text, path);
}

void writeFlightCsv(const std::string& path, const FlightDataSet& data) {
  CsvWriter w;
  w.header({"flight", "frame", "t_s", "obs_x_m", "obs_y_m", "obs_z_m", "true_x_m", "true_y_m",
            "true_z_m"});
  for (std::size_t i = 0; i < data.observed.size(); ++i) {
    const SampledTrajectory& o = data.observed[i];
    for (int k = 0; k < o.size(); ++k) {
      std::vector<std::string> row = {std::to_string(i), std::to_string(k),
                                      formatNumber(o.time(k))};
      for (int a = 0; a < 3; ++a) row.push_back(formatNumber(o.p_WBall_m[k][a]));
      for (int a = 0; a < 3; ++a) {
        row.push_back(i < data.truth.size() && k < data.truth[i].size()
                          ? formatNumber(data.truth[i].p_WBall_m[k][a])
                          : "");
      }
      w.row(row);
    }
  }
  writeFileAtomically(path, w.str());
}

FlightDataSet readFlightCsv(const std::string& path) { return parseFlightCsv(readFile(path), path); }

FlightDataSet parseFlightCsv(const std::string& text, const std::string& path) {
  const CsvTable t = parseCsv(text, path);
  const char* names[] = {"flight", "frame", "t_s", "obs_x_m", "obs_y_m", "obs_z_m",
                         "true_x_m", "true_y_m", "true_z_m"};
  int col[9];
  for (int j = 0; j < 9; ++j) {
    col[j] = t.column(names[j]);
    if (col[j] < 0) {
      throw std::runtime_error(path + ": missing column '" + names[j] + "'");
    }
  }
  auto value = [&](std::size_t r, int c) {
    return t.rows[r][c].empty() ? kNaN : csvNumber(t, r, c);
  };
  // A whole number in [0, 1e9]: a flight id or frame index.
  auto index_value = [&](std::size_t r, int c) {
    const double v = csvNumber(t, r, c);
    if (v < 0 || v > 1e9 || v != std::floor(v)) {
      throw std::runtime_error(path + ":" + std::to_string(t.row_lines[r]) + ":" +
                               std::to_string(c + 1) + ": column '" + t.header[c] +
                               "': expected a whole number in [0, 1e9], got \"" +
                               t.rows[r][c].substr(0, 40) + "\"");
    }
    return static_cast<long>(v);
  };
  FlightDataSet d;
  std::map<long, std::size_t> index;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const long flight = index_value(r, col[0]);
    const long frame = index_value(r, col[1]);
    auto [it, inserted] = index.emplace(flight, d.observed.size());
    if (inserted) {
      d.observed.emplace_back();
      d.truth.emplace_back();
      d.observed.back().t0_s = d.truth.back().t0_s = csvNumber(t, r, col[2]);
    }
    SampledTrajectory& o = d.observed[it->second];
    if (frame != o.size()) {
      throw std::runtime_error(path + ":" + std::to_string(t.row_lines[r]) + ": flight " +
                               std::to_string(flight) + " frame " + std::to_string(frame) +
                               ", expected " + std::to_string(o.size()) +
                               " (frames must be consecutive from 0)");
    }
    o.p_WBall_m.emplace_back(value(r, col[3]), value(r, col[4]), value(r, col[5]));
    d.truth[it->second].p_WBall_m.emplace_back(value(r, col[6]), value(r, col[7]),
                                               value(r, col[8]));
  }
  if (d.observed.empty()) throw std::runtime_error(path + ": no flights");
  return d;
}

}  // namespace ttlab::experiments
