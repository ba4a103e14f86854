// Simulated ball-flight data sets for the forecasting experiments and `ttlab train forecaster`,
// and their CSV file format.
//
// Flights come from core/ball_physics (drag, Magnus lift, table bounces): gun launches from the
// y > 0 end towards the robot at y < 0 (the world's convention, models/README.md), with launch
// position, velocity and spin drawn from the ranges below, sampled at 180 Hz until the ball
// reaches the floor or `max_steps` frames. Observations add the vision pipeline's error model:
// Gaussian noise, missing frames and gross outliers (uniform over a box around the table).
// `ttlab record` (the world issue) will replace the simulated observations with recorded ones;
// the CSV format is the interface.
//
// CSV (one row per frame; readable with pandas.read_csv):
//   flight,frame,t_s,obs_x_m,obs_y_m,obs_z_m,true_x_m,true_y_m,true_z_m
// obs_* empty = missing frame; true_* empty if the ground truth is unknown (recorded data).
// Frames of a flight are consecutive from 0, t_s = frame / 180.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <memory>

#include "core/forecast/ball_forecaster.h"
#include "core/forecast/nn/lstm_forecaster.h"
#include "core/forecast/nn/nn_training.h"
#include "core/forecast/nn/tvae.h"
#include "experiments/harness/params.h"

namespace ttlab::experiments {

struct FlightDataConfig {
  int count = 200;
  int max_steps = 200;
  double noise_m = 0.01;
  double missing_prob = 0.0;
  double outlier_prob = 0.0;
  // Launch: p = (x, 1.6, z), v = (vx, -vy, vz), each uniform in its range. vy and vz span the
  // world's BallGun (sim/ball_gun.h: 6 +- 0.3 m/s at 0.35 +- 0.05 rad elevation), so the balls
  // clear the net and bounce on the robot's half (y in [-0.95, -0.45] m for 90% of them); slower
  // launches land on the gun's half and hit the net.
  double x_range_m[2] = {-0.3, 0.3};
  double z_range_m[2] = {0.9, 1.1};
  double vx_range_mps[2] = {-0.5, 0.5};
  double vy_range_mps[2] = {5.2, 6.0};
  double vz_range_mps[2] = {1.6, 2.4};
  // Spin: magnitude uniform in [0, spin_max_rad_s] about a uniformly random axis (0 = no spin).
  double spin_max_rad_s = 0.0;
};

// Reads FlightDataConfig's keys from `p` (all optional).
FlightDataConfig readFlightDataConfig(const Params& p);

struct FlightDataSet {
  std::vector<SampledTrajectory> observed;  // what a forecaster sees
  std::vector<SampledTrajectory> truth;     // noise-free positions (NaN where unknown)
  // Per flight: the ball touched the net within its frames (a spin-free physics model that knows
  // the net predicts these; a learned one has seen few). Empty = unknown.
  std::vector<char> hit_net;
};

// Deterministic in (config, seed): flight i draws from makeRng(seed, {i}).
FlightDataSet simulateFlights(const FlightDataConfig& config, std::uint64_t seed);

// Config sections shared by `ttlab train forecaster` and the experiment runners; every key is
// optional and defaults to the struct's value.
nn::TvaeConfig readTvaeConfig(const Params& p);
nn::LstmConfig readLstmConfig(const Params& p);
// readTrainOptions: unset keys keep `defaults`' values; training stops when a stop is requested
// (experiments/harness/cancel.h).
nn::NnTrainOptions readTrainOptions(const Params& p, const nn::NnTrainOptions& defaults = {});

// A saved TVAE or LSTM, whichever the file holds (std::runtime_error naming the path otherwise).
std::shared_ptr<const BallForecaster> loadForecasterModel(const std::string& path);

void writeFlightCsv(const std::string& path, const FlightDataSet& data);
// Throws std::runtime_error naming path and line on a malformed file.
FlightDataSet readFlightCsv(const std::string& path);
// The same from the file's text; `path` names it in errors.
FlightDataSet parseFlightCsv(const std::string& text, const std::string& path);

}  // namespace ttlab::experiments
