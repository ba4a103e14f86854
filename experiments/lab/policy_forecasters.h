// The ball models the table-tennis runner (experiments/runners/table_tennis.cc) gives its policy,
// chosen by the `forecaster` param (thesis section 4.4.4):
//   physics, ekf  core's spin-free flight models; nothing to learn.
//   promp         a ball ProMP (core/forecast/promp_ball_forecaster.h) learned with Algorithm 1 from
//                 `promp.flights` recorded gun flights (80, as in section 2.2.3).
//   tvae          the TVAE (core/forecast/nn/tvae.h) trained on `flights` recorded gun flights, or loaded from
//                 `ball_model.tvae_model`.
// Recorded flights: gun launches in sim/'s Episode with the robot parked out of the ball's way,
// seen from the launch for `flight_s` through the cell's own vision (experiments/lab/
// policy_vision.h: in geometric mode the cameras' projections, pixel noise, missed and outlier
// detections, consensus and tracker; the policy's ball observer, so the models learn what the
// policy will show them), and kept only while the true ball is above `min_z_m` (below the table
// top the ball has left play; its floor bounces would otherwise take basis functions and inflate
// the ball ProMP's Sigma_y). The gun is the cell's, with the means of `ball_model.train_gun`
// (speed_mps, elevation_rad, azimuth_rad, muzzle_x_m) when given, so a sweep can test them on a gun
// setting they were not trained on. The flights' streams come from `ball_model.seed`, not from
// the cell: every cell with the same training gun and vision learns the same model.
//
// Time: both learned models need the observations from the launch on (the runner's episodes
// start at the launch, t = 0). The TVAE works on its own 180 Hz lattice from the first
// observation and T = tvae.horizon_steps steps; its forecasts are linearly interpolated to the
// policy's grid, which must end within that horizon (else std::invalid_argument, and the policy
// plans nothing that cycle). Its moments come from `tvae_samples` (30, as in 4.4.4) decoded
// trajectories whatever number of samples the policy asks for.
//
// Params (strict), all under `ball_model` except `forecaster`:
//   forecaster: physics | ekf | tvae | promp
//   ball_model: {seed, flights, flight_s, min_z_m, train_gun: {speed_mps, elevation_rad, azimuth_rad,
//                muzzle_x_m},
//                promp: {flights, num_rbf, rbf_width, poly_degree, span_s, max_launch_lead_s},
//                tvae: {horizon_steps, hidden_units, hidden_layers, latent_dim, ...},
//                training: {max_epochs, batch_size, ...}, tvae_model, tvae_samples}
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/forecast/ball_forecaster.h"
#include "core/forecast/nn/nn_training.h"
#include "core/forecast/nn/tvae.h"
#include "core/forecast/promp_ball_forecaster.h"
#include "experiments/harness/params.h"
#include "experiments/lab/policy_vision.h"
#include "sim/episode.h"

namespace ttlab::experiments {

struct PolicyForecasterSetup {
  std::string kind = "physics";
  std::uint64_t seed = 1;
  int flights = 200;
  double flight_s = 2.0;
  double min_z_m = 0.6;
  std::optional<double> train_speed_mps, train_elevation_rad, train_azimuth_rad, train_muzzle_x_m;
  int promp_flights = 80;
  BallProMPConfig promp;
  nn::TvaeConfig tvae;
  nn::NnTrainOptions training;
  std::string tvae_model;
  int tvae_samples = 30;
};

// Reads `forecaster` and the `ball_model` section of the runner's params. Every ball_model key
// is read whatever the forecaster, so the strict check accepts one section for all cells.
PolicyForecasterSetup readPolicyForecasterSetup(const Params& p);

// The planning time of one re-planning cycle with forecaster `kind` (policies/promp_policy.h's
// planning_time_s): the CPU-time median of BM_ReplanCycle/<kind> (experiments/bench/policy_bench.cc,
// `nice build/bin/policy_bench --benchmark_repetitions=5 --benchmark_filter=Replan`, one core),
// rounded up to the next millisecond. Throws std::invalid_argument on an unknown kind.
double defaultPlanningTimeS(const std::string& kind);

// Gun launches in an Episode with the robot parked, observed through `vision` (a VisionObserver
// per flight) from the launch (t = 0) for duration_s: entry k is the observation of the frame
// captured at k / rate_hz (NaN = missing, rejected by the tracker, or the true ball below
// min_z_m), whatever its latency. Flight i draws from makeRng(seed, {i}). Needs
// cameras.phase_s = 0 (entry 0 is the launch); rendered vision must be prepared.
std::vector<SampledTrajectory> recordGunFlights(const sim::EpisodeConfig& episode,
                                                const PolicyVision& vision, int count,
                                                double duration_s, double min_z_m,
                                                std::uint64_t seed);

// The forecaster of `setup` for the cell whose episode is `episode` (learning at call time).
std::shared_ptr<const BallForecaster> makePolicyForecaster(const PolicyForecasterSetup& setup,
                                                           const sim::EpisodeConfig& episode,
                                                           const PolicyVision& vision);

// Forecasts of a model defined on the lattice origin + k dt, k in [0, horizon_steps) (origin =
// first observation), on any grid inside it: the covering lattice steps are forecast with
// `model_samples` samples and interpolated linearly in time (mean, covariance, samples).
class LatticeForecaster final : public BallForecaster {
 public:
  LatticeForecaster(std::shared_ptr<const BallForecaster> model, double dt_s, int horizon_steps,
                    int model_samples);
  std::string name() const override { return model_->name(); }
  BallForecast forecast(std::span<const BallObservation> observations, const ForecastGrid& grid,
                        int num_samples, std::mt19937_64& rng) const override;

 private:
  std::shared_ptr<const BallForecaster> model_;
  double dt_s_;
  int horizon_steps_;
  int model_samples_;
};

}  // namespace ttlab::experiments
