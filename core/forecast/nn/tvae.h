// Trajectory Variational Auto-Encoder (TVAE, thesis section 4.3): a conditional generative model
// of a ball flight's positions y_1..y_T on a fixed grid of T steps of dt.
//
// Inputs are the masked variables of 4.3.1: x^t (observed positions, zero elsewhere; normalised)
// and the mask x-hat^t (1 where observed), so one network takes any number of observations,
// including gaps. The encoder g_phi maps (x, x-hat) to a diagonal Gaussian over the latent z
// (dimension K); the decoder f_theta maps z (and, unless `decoder_uses_observations` is false — the
// z-only variant of 4.3.4 — also (x, x-hat)) to the whole trajectory y-hat_1..T. Observations are
// y ~ N(y-hat, Sigma_y) with a learned diagonal Sigma_y (eq. 4.1).
//
// Training maximises the lower bound of eq. 4.3 per trajectory and random cut point t:
//   -KL(q(z | y_1:T) || q(z | y_1:t-1)) + E_q(z | y_1:T)[log p(y_t:T | y_1:t-1, z)]
// with the closed-form Gaussian KL and one reparameterised sample z = mu + sigma * eps. Longer
// trajectories are cut to a random window of T steps each time they are drawn; the observed part
// is augmented with missing observations and outliers.
//
// Output parameterisation (`output`): `absolute` (the thesis) decodes normalised absolute positions
// y-hat_k. `residual` (not in the thesis; README: TVAE accuracy) decodes y-hat_k = b_k + g_k r_k:
// a learned correction r_k on a baseline b_k, the constant-acceleration extrapolation
//   b(t) = p_0 + v (t - t_n) + a/2 (t - t_n)^2
// with a fixed (the median acceleration of 30-frame parabolas fitted to the training flights,
// i.e. gravity plus typical drag, stored in the model file) and p_0, v least-squares fitted to
// the newest `baseline_fit_steps` valid observations given (t_n the newest one's time; points
// more than 10 cm off are rejected as outliers; fewer than 5 points: their mean, v = 0). Plain
// least squares, no flight model. The gain g_k = (t_k - t_n) * 1 m/s (r = a velocity change in m/s) makes the
// correction vanish where the fit is exact, so the optimiser's step noise does not blur the next
// frames. The fit's
// p_0, v and t_n are appended to the network input. Training draws the baseline from the
// (augmented) observed part, as prediction does, so the network learns only what the
// extrapolation misses: drag differences and the bounce.
// With `baseline_bounce` the extrapolation also bounces once off a horizontal plane: where it
// first descends through the plane its velocity becomes e * v (per axis). The plane's height and
// e are the medians over the training flights of their observed bounces (parabolas fitted either
// side of each local minimum of z; stored in the model file), so no table or ball constant is
// given; no bounce is predicted once 3 or more observations lie within 3 cm of the plane or
// below it (the ball has reached the table, or left it). The contact time is appended to the
// input.
// With `baseline_drag` the extrapolation is a flight under gravity and quadratic air drag,
//   dv/dt = a(v) = g e_z - k |v| v,
// integrated (RK4, one step per grid step) from p_0, v at t_n instead of the parabola; g and k
// are the least-squares fit of a(v) to the velocities and accelerations of the same 30-frame
// parabolas (stored in the model file; the world's z axis is up, models/README.md). p_0 and v are
// fitted with the fixed terms a(v) t^2 / 2 + a'(v) t^3 / 6 of the drag flight, refitted twice
// with a(v) at the newest estimate (a parabola's velocity at t_n is off by ~5 cm/s, 4 cm after
// 0.8 s). The bounce, if on, applies e at the plane crossing found during the integration.
//
// Prediction (4.3.3): one encoder pass on the observations, `num_samples` latent draws decoded in
// one batch, and the empirical mean and covariance of the decoded trajectories plus Sigma_y.
// Time: the first observation given (valid or not) is grid step 0; observation and grid times
// must lie on that step's dt grid and within T steps.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "core/forecast/ball_forecaster.h"
#include "core/forecast/nn/nn_training.h"

namespace ttlab::nn {

enum class TvaeOutput { kAbsolute, kResidual };

// "absolute" / "residual" <-> TvaeOutput (std::invalid_argument naming the text otherwise).
TvaeOutput parseTvaeOutput(const std::string& text);
const char* tvaeOutputName(TvaeOutput output);

struct TvaeConfig {
  int horizon_steps = 200;       // T
  double dt_s = 1.0 / 180.0;     // grid step
  int hidden_units = 256;        // width of each hidden layer
  int hidden_layers = 1;         // dense hidden layers in encoder and decoder (thesis: 1)
  int latent_dim = 32;           // K
  bool decoder_uses_observations = true;  // false: decoder conditioned on z only
  // Adds a linear map from (x, x-hat) to y-hat beside the dense decoder (conditioned decoder
  // only). Not in the thesis; meant to carry the near-linear extrapolation of a flight, but it
  // did not train faster here (2000 flights, 60 epochs: 9.6 vs 8.7 cm), so it is off by default.
  bool linear_skip = false;
  TvaeOutput output = TvaeOutput::kAbsolute;  // see the top comment
  int baseline_fit_steps = 30;                // residual output only: newest valid observations fitted
  bool baseline_bounce = false;               // residual output only: see the top comment
  bool baseline_drag = false;                 // residual output only: see the top comment
  // Training only (not stored in model files). Weight w of the "prior path" beside the ELBO:
  // the loss is (1 - w) * (-ELBO) + w * (-E_{q(z | y_1:t-1)} log p(y_t:T | y_1:t-1, z)), i.e. the
  // decoder is also trained on latents drawn as at prediction time (the hybrid CVAE objective of
  // Sohn et al. 2015). w = 0 is the thesis's eq. 4.3. Without it the decoder learns to read the
  // future from z ~ q(z | y_1:T), which prediction never has (README: TVAE quality).
  double prior_path_weight = 0.0;
};

class TvaeForecaster final : public BallForecaster {
 public:
  // Trains on `trajectories` (validation split, early stopping and determinism as in
  // NnTrainOptions). Every trajectory must have the config's dt and >= 2 valid positions.
  static TvaeForecaster train(std::span<const SampledTrajectory> trajectories,
                              const TvaeConfig& config, const NnTrainOptions& options,
                              TrainReport* report = nullptr);
  // A model file's bytes (format: core/forecast/nn/model_file.h) and back. fromBytes throws
  // std::runtime_error "model file <source>: ..." for a corrupt or mismatched file.
  static TvaeForecaster fromBytes(const std::string& bytes, const std::string& source);
  std::string toBytes() const;

  std::string name() const override { return "tvae"; }
  // num_samples >= 2 (the thesis used 30).
  BallForecast forecast(std::span<const BallObservation> observations, const ForecastGrid& grid,
                        int num_samples, std::mt19937_64& rng) const override;

  const TvaeConfig& config() const;
  // Mean negative lower bound (eq. 4.3, nats per trajectory) over `trajectories` with cut points,
  // windows and noise drawn from `seed` and no augmentation.
  double negativeElbo(std::span<const SampledTrajectory> trajectories, std::uint64_t seed) const;
  // The residual output's baseline acceleration a (m/s^2, world frame); zero for `absolute`.
  Eigen::Vector3d baselineAcceleration_mps2() const;
  // The baseline's bounce (baseline_bounce only; else NaN): plane height (m, world z) and the
  // per-axis velocity ratio e (after / before contact; e.z < 0).
  double baselineBouncePlane_m() const;
  Eigen::Vector3d baselineBounceRestitution() const;
  // The baseline's flight model (baseline_drag only; else NaN): g (m/s^2, signed, world z) and
  // the drag factor k (1/m) of a(v) = g e_z - k |v| v.
  double baselineGravity_mps2() const;
  double baselineDrag_per_m() const;
  // sqrt(diag Sigma_y) in metres.
  Eigen::Vector3d observationStd_m() const;

  struct Impl;

 private:
  explicit TvaeForecaster(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<Impl> impl_;
};

}  // namespace ttlab::nn
