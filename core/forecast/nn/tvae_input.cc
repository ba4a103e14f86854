#include "core/forecast/nn/tvae_input.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace ttlab::nn::detail {
namespace {

// The baseline's features after x and x-hat in the input (tvae_network.h's layout).
void writeBaselineFeatures(const FlightBaseline& b, int T, bool with_bounce, float* xm) {
  float* f = xm + 4 * T;
  for (int d = 0; d < 3; ++d) {
    f[d] = static_cast<float>(b.c0[d]);
    f[3 + d] = static_cast<float>(b.c1[d]);
  }
  f[6] = static_cast<float>(b.anchor) / static_cast<float>(T);
  if (with_bounce) {
    f[7] = b.bounces ? 1.0f : 0.0f;
    f[8] = b.bounces ? static_cast<float>(b.tau_b) : 0.0f;
  }
}

}  // namespace

FlightBaseline TvaeEncoding::baselineOf(std::span<const TimedPoint> pts) const {
  FlightBaselineModel model;
  model.fit_steps = config.baseline_fit_steps;
  model.horizon_steps = config.horizon_steps;
  model.dt_s = config.dt_s;
  model.half_accel_m = halfAccel_m();
  model.scaling = norm;
  model.bounce = config.baseline_bounce ? &bounce : nullptr;
  model.drag = config.baseline_drag ? &drag : nullptr;
  return fitFlightBaseline(pts, model);
}

Eigen::Vector3d TvaeEncoding::halfAccel_m() const {
  const double span_s = config.horizon_steps * config.dt_s;
  return 0.5 * span_s * span_s * baseline_accel_mps2;
}

TvaeBatch TvaeEncoding::makeBatch(std::span<const SampledTrajectory> data, std::span<const int> indices,
                const Augmentation& aug, std::mt19937_64& rng) const {
  const int T = config.horizon_steps, K = config.latent_dim;
  const int B = static_cast<int>(indices.size());
  const int in = tvaeInputSize(config);
  const bool residual = config.output == TvaeOutput::kResidual;
  TvaeBatch b;
  b.xm_full = torch::zeros({B, in});
  b.xm_part = torch::zeros({B, in});
  b.y = torch::zeros({B, T, 3});
  if (residual) {
    b.baseline = torch::zeros({B, T, 3});
    b.gain = torch::zeros({B, T, 3});
  }
  b.target_mask = torch::zeros({B, T, 1});
  float* full = b.xm_full.data_ptr<float>();
  float* part = b.xm_part.data_ptr<float>();
  float* y = b.y.data_ptr<float>();
  float* tm = b.target_mask.data_ptr<float>();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<TimedPoint> pts_full, pts_part;
  for (int i = 0; i < B; ++i) {
    const SampledTrajectory& traj = data[indices[i]];
    const int L = traj.size();
    // Random window of T steps when the trajectory is longer than the horizon.
    const int start = L > T ? std::uniform_int_distribution<int>(0, L - T)(rng) : 0;
    const int len = std::min(L, T);
    // Random cut point: observed steps 0..cut-1, predicted cut..len-1 (cut may be 0).
    const int cut = std::uniform_int_distribution<int>(0, len - 1)(rng);
    float* fi = full + i * in;
    float* pi = part + i * in;
    pts_full.clear();
    pts_part.clear();
    for (int k = 0; k < len; ++k) {
      const Eigen::Vector3d& p = traj.p_WBall_m[start + k];
      if (!p.allFinite()) continue;
      const Eigen::Vector3d u = norm.toNet(p);
      for (int d = 0; d < 3; ++d) fi[3 * k + d] = static_cast<float>(u[d]);
      fi[3 * T + k] = 1.0f;
      if (residual) pts_full.push_back({k, p});
      if (k >= cut) {
        for (int d = 0; d < 3; ++d) y[(i * T + k) * 3 + d] = static_cast<float>(u[d]);
        tm[i * T + k] = 1.0f;
      } else {
        Eigen::Vector3d x = u;
        if (aug.missing_prob > 0.0 || aug.outlier_prob > 0.0) {
          const double r = unit(rng);
          if (r < aug.missing_prob) continue;
          if (r < aug.missing_prob + aug.outlier_prob) {
            for (int d = 0; d < 3; ++d) x[d] = norm.lo[d] + unit(rng) * (norm.hi[d] - norm.lo[d]);
          }
        }
        for (int d = 0; d < 3; ++d) pi[3 * k + d] = static_cast<float>(x[d]);
        pi[3 * T + k] = 1.0f;
        if (residual) pts_part.push_back({k, norm.toMetres(x)});
      }
    }
    if (residual) {
      writeBaselineFeatures(baselineOf(pts_full), T, config.baseline_bounce, fi);
      const FlightBaseline base = baselineOf(pts_part);
      writeBaselineFeatures(base, T, config.baseline_bounce, pi);
      float* bi = b.baseline.data_ptr<float>() + i * T * 3;
      float* gi = b.gain.data_ptr<float>() + i * T * 3;
      for (int k = 0; k < T; ++k) {
        const Eigen::Vector3d u = base.at(k, T);
        const Eigen::Vector3d g = base.gain(k, config.dt_s, norm);
        for (int d = 0; d < 3; ++d) {
          bi[3 * k + d] = static_cast<float>(u[d]);
          gi[3 * k + d] = static_cast<float>(g[d]);
        }
      }
    }
  }
  b.eps = normalTensor({B, K}, rng);
  if (config.prior_path_weight > 0.0) b.eps_prior = normalTensor({B, K}, rng);
  return b;
}

FlightBaseline TvaeEncoding::fillInput(std::span<const BallObservation> obs, float* xm, double origin_s) const {
  const int T = config.horizon_steps;
  const bool residual = config.output == TvaeOutput::kResidual;
  std::vector<TimedPoint> pts;
  for (const auto& o : obs) {
    if (!o.valid()) continue;
    const int k = stepOf(o.t_s, origin_s, "observation");
    const Eigen::Vector3d u = norm.toNet(o.p_WBall_m);
    for (int d = 0; d < 3; ++d) xm[3 * k + d] = static_cast<float>(u[d]);
    xm[3 * T + k] = 1.0f;
    if (residual) pts.push_back({k, o.p_WBall_m});
  }
  if (!residual) return FlightBaseline{};
  // Observations need not be time-ordered; the fit takes the newest ones.
  std::stable_sort(pts.begin(), pts.end(),
                   [](const TimedPoint& a, const TimedPoint& b) { return a.step < b.step; });
  const FlightBaseline base = baselineOf(pts);
  writeBaselineFeatures(base, T, config.baseline_bounce, xm);
  return base;
}

int TvaeEncoding::stepOf(double t_s, double origin_s, const char* what) const {
  const double steps = (t_s - origin_s) / config.dt_s;
  const int k = static_cast<int>(std::lround(steps));
  TTLAB_CHECK(std::abs(steps - k) < 0.25, "TvaeForecaster::forecast", what, " time ", t_s,
              " s is not on the model's grid (origin ", origin_s, " s, dt ", config.dt_s, " s)");
  TTLAB_CHECK(k >= 0 && k < config.horizon_steps, "TvaeForecaster::forecast", what, " time ",
              t_s, " s is step ", k, ", outside the model's horizon [0, ",
              config.horizon_steps, ")");
  return k;
}

}  // namespace ttlab::nn::detail
