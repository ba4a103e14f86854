// Internal to core/forecast/nn (LibTorch): the TVAE's inputs and training examples (thesis
// 4.3.1, 4.3.4) in tvae_network.h's layout, and the quantities fitted to the training flights
// that they depend on (the normalisation and the residual output's baseline models, all stored
// in the model file).
//
// Time: an input's grid step 0 is its first observation; steps k = round((t - t_0) / dt) must lie
// within 0.25 steps of the grid and in [0, T). A training example is a random window of T steps
// of a flight (when it is longer), cut at a random step: the part before is observed (augmented
// with missing observations and outliers), the valid steps from the cut on are the targets.
#pragma once

#include <Eigen/Core>
#include <random>
#include <span>

#include "core/ball/flight_fits.h"
#include "core/forecast/flight_baseline.h"
#include "core/forecast/nn/torch_support.h"
#include "core/forecast/nn/tvae_network.h"

namespace ttlab::nn::detail {

struct Augmentation {
  double missing_prob = 0.0;
  double outlier_prob = 0.0;
};

struct TvaeEncoding {
  TvaeConfig config;
  Normalizer norm;
  // Residual output: the training data's median acceleration (m/s^2).
  Eigen::Vector3d baseline_accel_mps2 = Eigen::Vector3d::Zero();
  BouncePlaneModel bounce;  // baseline_bounce only
  DragFlightModel drag;     // baseline_drag only

  // The baseline's quadratic coefficient 0.5 a (T dt)^2 (metres per tau^2).
  Eigen::Vector3d halfAccel_m() const;
  // The residual output's baseline of `pts` (oldest first).
  FlightBaseline baselineOf(std::span<const TimedPoint> pts) const;
  // The training examples of data[indices], with cut points, windows, augmentation and noise
  // (eps, and eps_prior when prior_path_weight > 0) drawn from `rng`.
  TvaeBatch makeBatch(std::span<const SampledTrajectory> data, std::span<const int> indices,
                      const Augmentation& aug, std::mt19937_64& rng) const;
  // Writes the network input for `obs` into xm (zeroed, tvaeInputSize floats); returns the
  // residual output's baseline (the zero baseline otherwise).
  FlightBaseline fillInput(std::span<const BallObservation> obs, float* xm, double origin_s) const;
  // The grid step of time t_s; std::invalid_argument naming `what` off the grid or horizon.
  int stepOf(double t_s, double origin_s, const char* what) const;
};

}  // namespace ttlab::nn::detail
