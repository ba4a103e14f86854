#include "core/forecast/nn/tvae.h"

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <numbers>

#include "core/check.h"
#include "core/forecast/nn/torch_support.h"
#include "core/random.h"

namespace ttlab::nn {
namespace {

using detail::Normalizer;

// Residual output (tvae.h): baseline features appended to the network input after x and x-hat
// (p_0, v, t_n), plus (bounce predicted, contact time) with baseline_bounce.
constexpr int kBaselineFeatures = 7;
constexpr int kBounceFeatures = 2;
// Baseline bounce: observations this close to the plane (or below it) mean the ball has reached
// the table or left it, and this many of them are needed (fewer may be outliers).
constexpr double kBounceReached_m = 0.03;
constexpr int kBounceReachedPoints = 3;
// A fitted point further than this from the baseline is rejected as an outlier (the vision's
// inliers are ~1 cm off; a constant-velocity line misses a 30-frame parabola by < 2 cm).
constexpr double kBaselineOutlier_m = 0.10;
constexpr int kBaselineLinePoints = 5;
// Bound on the line's change over T steps in normalised units (data standard deviations): a
// safety net for the network input; real flights change by < 15.
constexpr double kBaselineMaxChange = 50.0;

int inputSize(const TvaeConfig& c) {
  if (c.output != TvaeOutput::kResidual) return 4 * c.horizon_steps;
  return 4 * c.horizon_steps + kBaselineFeatures + (c.baseline_bounce ? kBounceFeatures : 0);
}

// The baseline's bounce, estimated from the training flights (tvae.h).
struct BounceModel {
  double plane_z_m = std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector3d restitution = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
};

// The baseline's flight model a(v) = g e_z - k |v| v (baseline_drag), fitted to the training
// flights (tvae.h).
struct DragModel {
  double gravity_mps2 = std::numeric_limits<double>::quiet_NaN();
  double drag_per_m = std::numeric_limits<double>::quiet_NaN();

  Eigen::Vector3d accel(const Eigen::Vector3d& v) const {
    return Eigen::Vector3d(0, 0, gravity_mps2) - drag_per_m * v.norm() * v;
  }
  // da/dt along the flight, for the acceleration a = accel(v).
  Eigen::Vector3d jerk(const Eigen::Vector3d& v, const Eigen::Vector3d& a) const {
    const double speed = v.norm();
    if (speed <= 0) return Eigen::Vector3d::Zero();
    return -drag_per_m * (speed * a + (v.dot(a) / speed) * v);
  }
  // One classical Runge-Kutta step of h seconds.
  void step(double h, Eigen::Vector3d* p, Eigen::Vector3d* v) const {
    const Eigen::Vector3d v1 = *v, a1 = accel(v1);
    const Eigen::Vector3d v2 = v1 + 0.5 * h * a1, a2 = accel(v2);
    const Eigen::Vector3d v3 = v1 + 0.5 * h * a2, a3 = accel(v3);
    const Eigen::Vector3d v4 = v1 + h * a3, a4 = accel(v4);
    *p += h / 6 * (v1 + 2 * v2 + 2 * v3 + v4);
    *v += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
  }
};

// The residual output's baseline in normalised units, b_k = c0 + c1 tau + c2 tau^2 with
// tau = (k - anchor) / T and c2 the data's median acceleration (fixed, not fitted), plus
// dv (tau - tau_b) after a predicted bounce at tau_b, or (baseline_drag) the integrated flight
// `path` from the anchor on; and the gain g_k of the network's correction: y-hat_k = b_k + g_k r_k.
struct Baseline {
  Eigen::Vector3d c0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d c1 = Eigen::Vector3d::Zero();
  Eigen::Vector3d c2 = Eigen::Vector3d::Zero();
  int anchor = 0;
  bool fitted = false;  // false: no observations, b = 0 and g = 1 (an absolute prediction)
  bool bounces = false;
  double tau_b = 0.0;
  Eigen::Vector3d dv = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> path;  // baseline_drag: steps anchor, anchor + 1, ..., T - 1

  Eigen::Vector3d at(int k, int T) const {
    if (!path.empty() && k >= anchor) return path[k - anchor];
    const double tau = static_cast<double>(k - anchor) / T;
    Eigen::Vector3d b = c0 + tau * c1 + (tau * tau) * c2;
    if (bounces && tau > tau_b) b += (tau - tau_b) * dv;
    return b;
  }
  // Per axis, normalised units per unit of r: r = 1 is a velocity change of 1 m/s at the newest
  // fitted point, i.e. (t_k - t_anchor) * 1 m/s / scale. The extrapolation is right at its
  // newest point and drifts from the flight with the time since; scaling the correction the same
  // way keeps the optimiser's step noise on the output proportional to the horizon, so the next
  // frames stay as precise as the fit, while a bounce's ~5 m/s change is r ~ 5.
  Eigen::Vector3d gain(int k, double dt_s, const Normalizer& norm) const {
    if (!fitted) return Eigen::Vector3d::Ones();
    const double since_s = std::max(0, k - anchor) * dt_s;
    return norm.scale_m.cwiseInverse() * since_s;
  }
  void writeFeatures(float* xm, int T, bool with_bounce) const {
    float* f = xm + 4 * T;
    for (int d = 0; d < 3; ++d) {
      f[d] = static_cast<float>(c0[d]);
      f[3 + d] = static_cast<float>(c1[d]);
    }
    f[6] = static_cast<float>(anchor) / static_cast<float>(T);
    if (with_bounce) {
      f[7] = bounces ? 1.0f : 0.0f;
      f[8] = bounces ? static_cast<float>(tau_b) : 0.0f;
    }
  }
};

struct TimedPoint {
  int step;
  Eigen::Vector3d p_m;
};

// True once the observations have reached the bounce plane (no bounce is predicted then).
bool bounceReached(std::span<const TimedPoint> all, const BounceModel& bounce) {
  int reached = 0;
  for (const TimedPoint& p : all) reached += p.p_m.z() < bounce.plane_z_m + kBounceReached_m;
  return reached >= kBounceReachedPoints;
}

// The first descending crossing (tau > 0) of the baseline z(tau) = c0 + c1 tau + h tau^2
// (metres) through the bounce plane, and the velocity change there; none if the observations
// have already reached the plane.
void addBounce(std::span<const TimedPoint> all, const Eigen::Vector3d& c0_m,
               const Eigen::Vector3d& c1_m, const Eigen::Vector3d& h_m, const Normalizer& norm,
               const BounceModel& bounce, Baseline* b) {
  if (bounceReached(all, bounce) || c0_m.z() <= bounce.plane_z_m) return;
  // h tau^2 + c1 tau + (c0 - plane) = 0; with h < 0 (gravity) and c0 above the plane exactly one
  // root is positive, and z descends there.
  const double qa = h_m.z(), qb = c1_m.z(), qc = c0_m.z() - bounce.plane_z_m;
  double tau_b;
  if (std::abs(qa) < 1e-12) {
    if (qb >= 0) return;
    tau_b = -qc / qb;
  } else {
    const double disc = qb * qb - 4 * qa * qc;
    if (disc < 0) return;
    const double r1 = (-qb + std::sqrt(disc)) / (2 * qa), r2 = (-qb - std::sqrt(disc)) / (2 * qa);
    tau_b = std::numeric_limits<double>::infinity();
    for (double r : {r1, r2}) {
      if (r > 0 && 2 * qa * r + qb < 0) tau_b = std::min(tau_b, r);
    }
    if (!std::isfinite(tau_b)) return;
  }
  const Eigen::Vector3d v_m = c1_m + 2 * tau_b * h_m;  // metres per unit tau at contact
  b->bounces = true;
  b->tau_b = tau_b;
  b->dv = (bounce.restitution - Eigen::Vector3d::Ones())
              .cwiseProduct(v_m)
              .cwiseQuotient(norm.scale_m);
}

// The baseline_drag flight from p0_m, v0_mps at the anchor to step T - 1 (grid step dt_s), with
// the bounce (`bounce` may be null) at the first crossing of the plane during the integration.
void addDragFlight(std::span<const TimedPoint> all, const Eigen::Vector3d& p0_m,
                   const Eigen::Vector3d& v0_mps, int T, double dt_s, const DragModel& drag,
                   const Normalizer& norm, const BounceModel* bounce, Baseline* b) {
  bool may_bounce =
      bounce != nullptr && !bounceReached(all, *bounce) && p0_m.z() > bounce->plane_z_m;
  b->path.resize(T - b->anchor);
  Eigen::Vector3d p = p0_m, v = v0_mps;
  b->path[0] = norm.toNet(p);
  for (int k = 1; k < T - b->anchor; ++k) {
    Eigen::Vector3d p1 = p, v1 = v;
    drag.step(dt_s, &p1, &v1);
    if (may_bounce && p1.z() <= bounce->plane_z_m) {
      // p is above the plane (else the crossing would have come earlier): 0 <= f < 1.
      const double f = (p.z() - bounce->plane_z_m) / (p.z() - p1.z());
      drag.step(f * dt_s, &p, &v);
      v = v.cwiseProduct(bounce->restitution);
      drag.step((1 - f) * dt_s, &p, &v);
      b->bounces = true;
      b->tau_b = (k - 1 + f) / T;
      may_bounce = false;
    } else {
      p = p1;
      v = v1;
    }
    b->path[k] = norm.toNet(p);
  }
}

// Least-squares line c0 + c1 tau (metres; tau = (step - anchor) / T) on top of the fixed terms
// h tau^2 + j tau^3 (metres) of the newest `pts` (oldest first), with the worst point dropped
// while it is more than kBaselineOutlier_m off (at most a third of them). With fewer than
// kBaselineLinePoints points the slope of a few noisy (or outlying) points would extrapolate
// wildly: their mean instead.
void fitNewestLine(std::span<const TimedPoint> pts, int anchor, int T, const Eigen::Vector3d& h_m,
                   const Eigen::Vector3d& j_m, Eigen::Vector3d* c0_m, Eigen::Vector3d* c1_m) {
  const int n = static_cast<int>(pts.size());
  auto fixed = [&](double tau) -> Eigen::Vector3d { return (tau * tau) * (h_m + tau * j_m); };
  std::vector<char> used(n, 1);
  int n_used = n;
  for (int removed = 0;; ++removed) {
    const int deg = n_used >= kBaselineLinePoints ? 1 : 0;
    double s0 = 0, s1 = 0, s2 = 0;
    Eigen::Vector3d y0 = Eigen::Vector3d::Zero(), y1 = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) {
      if (!used[i]) continue;
      const double tau = static_cast<double>(pts[i].step - anchor) / T;
      const Eigen::Vector3d p = pts[i].p_m - fixed(tau);
      s0 += 1;
      s1 += tau;
      s2 += tau * tau;
      y0 += p;
      y1 += tau * p;
    }
    const double det = s0 * s2 - s1 * s1;
    if (deg >= 1 && det > 1e-12 * s0 * s2) {
      *c1_m = (s0 * y1 - s1 * y0) / det;
      *c0_m = (y0 - s1 * *c1_m) / s0;
    } else {
      c1_m->setZero();
      *c0_m = y0 / s0;
    }
    if (n_used <= deg + 2 || 3 * (removed + 1) > n) break;
    int worst = -1;
    double worst_m = kBaselineOutlier_m;
    for (int i = 0; i < n; ++i) {
      if (!used[i]) continue;
      const double tau = static_cast<double>(pts[i].step - anchor) / T;
      const double r = (pts[i].p_m - *c0_m - tau * *c1_m - fixed(tau)).norm();
      if (r > worst_m) {
        worst_m = r;
        worst = i;
      }
    }
    if (worst < 0) break;
    used[worst] = 0;
    --n_used;
  }
}

// The residual output's baseline (tvae.h) from the newest `fit_steps` of `all` (oldest first):
// the line of fitNewestLine on the fixed quadratic term half_accel_m tau^2 (metres) or, with
// `drag` (may be null), on the drag flight's terms and then the integrated flight. No points: the
// zero baseline (the data's mean). `bounce` (may be null) adds the predicted bounce.
Baseline fitBaseline(std::span<const TimedPoint> all, int fit_steps, int T, double dt_s,
                     const Eigen::Vector3d& half_accel_m, const Normalizer& norm,
                     const BounceModel* bounce, const DragModel* drag) {
  Baseline b;
  if (all.empty()) return b;
  b.fitted = true;
  const std::span<const TimedPoint> pts =
      all.size() > static_cast<std::size_t>(fit_steps) ? all.last(fit_steps) : all;
  b.anchor = pts.back().step;
  const double span_s = T * dt_s;
  auto clampedSlope = [&](const Eigen::Vector3d& c1_m) -> Eigen::Vector3d {
    return c1_m.cwiseQuotient(norm.scale_m)
        .cwiseMax(-kBaselineMaxChange)
        .cwiseMin(kBaselineMaxChange)
        .cwiseProduct(norm.scale_m);
  };
  Eigen::Vector3d h_m = half_accel_m, j_m = Eigen::Vector3d::Zero(), c0_m, c1_m;
  fitNewestLine(pts, b.anchor, T, h_m, j_m, &c0_m, &c1_m);
  if (drag != nullptr) {
    for (int refit = 0; refit < 2; ++refit) {
      const Eigen::Vector3d v = clampedSlope(c1_m) / span_s;
      const Eigen::Vector3d a = drag->accel(v);
      h_m = 0.5 * span_s * span_s * a;
      j_m = drag->jerk(v, a) * (span_s * span_s * span_s / 6);
      fitNewestLine(pts, b.anchor, T, h_m, j_m, &c0_m, &c1_m);
    }
  }
  c1_m = clampedSlope(c1_m);
  b.c0 = norm.toNet(c0_m);
  b.c1 = c1_m.cwiseQuotient(norm.scale_m);
  b.c2 = h_m.cwiseQuotient(norm.scale_m);
  if (drag != nullptr) {
    addDragFlight(all, c0_m, c1_m / span_s, T, dt_s, *drag, norm, bounce, &b);
  } else if (bounce != nullptr) {
    addBounce(all, c0_m, c1_m, half_accel_m, norm, *bounce, &b);
  }
  return b;
}

// Encoder g_phi and decoder f_theta, dense with ReLU (thesis 4.3.5). The decoder's first layer is
// split into a z part and an (x, x-hat) part: the same affine map as one layer on the
// concatenation, but at prediction the observation part is computed once for all samples.
struct TvaeNet : torch::nn::Module {
  TvaeNet(const TvaeConfig& c) : T(c.horizon_steps), K(c.latent_dim), conditioned(c.decoder_uses_observations) {
    const int in = inputSize(c);  // x (3 T), x-hat (T), then the residual output's baseline features
    const int H = c.hidden_units;
    enc.push_back(register_module("enc0", torch::nn::Linear(in, H)));
    for (int i = 1; i < c.hidden_layers; ++i) {
      enc.push_back(register_module("enc" + std::to_string(i), torch::nn::Linear(H, H)));
    }
    enc_out = register_module("enc_out", torch::nn::Linear(H, 2 * K));
    dec_z = register_module("dec_z", torch::nn::Linear(K, H));
    if (conditioned) {
      dec_x = register_module("dec_x", torch::nn::Linear(torch::nn::LinearOptions(in, H).bias(false)));
    }
    for (int i = 1; i < c.hidden_layers; ++i) {
      dec.push_back(register_module("dec" + std::to_string(i), torch::nn::Linear(H, H)));
    }
    dec_out = register_module("dec_out", torch::nn::Linear(H, 3 * T));
    if (conditioned && c.linear_skip) {
      dec_skip = register_module("dec_skip", torch::nn::Linear(torch::nn::LinearOptions(in, 3 * T).bias(false)));
    }
    if (c.output == TvaeOutput::kResidual) {
      // Start at the baseline: the network then learns the correction only.
      torch::NoGradGuard no_grad;
      dec_out->weight.zero_();
      dec_out->bias.zero_();
    }
    // Initial observation noise: 5% of the data's spread per axis.
    log_sigma_y = register_parameter("log_sigma_y", torch::full({3}, std::log(0.05f)));
  }

  // -> (mu, log sigma), each [B, K].
  std::pair<torch::Tensor, torch::Tensor> encode(const torch::Tensor& xm) {
    torch::Tensor h = xm;
    for (auto& layer : enc) h = torch::relu(layer->forward(h));
    torch::Tensor out = enc_out->forward(h);
    // Bounded log sigma keeps exp() and the KL finite early in training.
    return {out.slice(1, 0, K), torch::clamp(out.slice(1, K, 2 * K), -12.0, 5.0)};
  }

  // z [B, K], xm [B or 1, inputSize] -> y-hat [B, T, 3] (normalised; for the residual output the
  // correction to the baseline).
  torch::Tensor decode(const torch::Tensor& z, const torch::Tensor& xm) {
    torch::Tensor h = dec_z->forward(z);
    if (conditioned) h = h + dec_x->forward(xm);
    h = torch::relu(h);
    for (auto& layer : dec) h = torch::relu(layer->forward(h));
    torch::Tensor y = dec_out->forward(h);
    if (dec_skip) y = y + dec_skip->forward(xm);
    return y.view({-1, T, 3});
  }

  int T, K;
  bool conditioned;
  std::vector<torch::nn::Linear> enc, dec;
  torch::nn::Linear enc_out{nullptr}, dec_z{nullptr}, dec_x{nullptr}, dec_out{nullptr}, dec_skip{nullptr};
  torch::Tensor log_sigma_y;
};

// One mini-batch of training examples (normalised units).
struct Batch {
  torch::Tensor xm_full;      // [B, inputSize]: the whole window (encoder of q(z | y_1:T))
  torch::Tensor xm_part;      // [B, inputSize]: the observed part, augmented (q(z | y_1:t-1), decoder)
  torch::Tensor baseline;     // [B, T, 3]: residual output's baseline from xm_part (else undefined)
  torch::Tensor gain;         // [B, T, 3]: residual output's correction gain (else undefined)
  torch::Tensor y;            // [B, T, 3]
  torch::Tensor target_mask;  // [B, T, 1]: 1 on valid future steps t..T_n
  torch::Tensor eps;          // [B, K] reparameterisation noise
  torch::Tensor eps_prior;    // [B, K] noise for the prior path (undefined if unused)
};

struct Augmentation {
  double missing_prob = 0.0;
  double outlier_prob = 0.0;
};

}  // namespace

struct TvaeForecaster::Impl {
  TvaeConfig config;
  Normalizer norm;
  // Residual output: the training data's median acceleration (m/s^2) and the baseline's
  // quadratic coefficient it gives, 0.5 a (T dt)^2 (metres per tau^2).
  Eigen::Vector3d baseline_accel_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d halfAccel_m() const {
    const double span_s = config.horizon_steps * config.dt_s;
    return 0.5 * span_s * span_s * baseline_accel_mps2;
  }
  BounceModel bounce;  // baseline_bounce only
  const BounceModel* baselineBounce() const { return config.baseline_bounce ? &bounce : nullptr; }
  DragModel drag;  // baseline_drag only
  const DragModel* baselineDrag() const { return config.baseline_drag ? &drag : nullptr; }
  Baseline baselineOf(std::span<const TimedPoint> pts) const {
    return fitBaseline(pts, config.baseline_fit_steps, config.horizon_steps, config.dt_s,
                       halfAccel_m(), norm, baselineBounce(), baselineDrag());
  }
  std::shared_ptr<TvaeNet> net;

  Batch makeBatch(std::span<const SampledTrajectory> data, std::span<const int> indices,
                  const Augmentation& aug, std::mt19937_64& rng) const {
    const int T = config.horizon_steps, K = config.latent_dim;
    const int B = static_cast<int>(indices.size());
    const int in = inputSize(config);
    const bool residual = config.output == TvaeOutput::kResidual;
    Batch b;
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
        baselineOf(pts_full).writeFeatures(fi, T, config.baseline_bounce);
        const Baseline base = baselineOf(pts_part);
        base.writeFeatures(pi, T, config.baseline_bounce);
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
    b.eps = detail::normalTensor({B, K}, rng);
    if (config.prior_path_weight > 0.0) b.eps_prior = detail::normalTensor({B, K}, rng);
    return b;
  }

  // Negative lower bound of eq. 4.3 per example, [B]; with prior_weight w > 0 mixed with the
  // prior path's negative log-likelihood (TvaeConfig::prior_path_weight).
  torch::Tensor loss(const Batch& b, double prior_weight) const {
    auto [mu_q, log_sigma_q] = net->encode(b.xm_full);
    auto [mu_p, log_sigma_p] = net->encode(b.xm_part);
    // KL(N(mu_q, s_q) || N(mu_p, s_p)), closed form, summed over the K latent dimensions.
    torch::Tensor kl = (log_sigma_p - log_sigma_q +
                        (torch::exp(2 * log_sigma_q) + (mu_q - mu_p).pow(2)) /
                            (2 * torch::exp(2 * log_sigma_p)) -
                        0.5)
                           .sum(1);
    torch::Tensor z = mu_q + torch::exp(log_sigma_q) * b.eps;
    auto decode = [&](const torch::Tensor& z) {
      torch::Tensor out = net->decode(z, b.xm_part);
      return b.baseline.defined() ? b.baseline + b.gain * out : out;
    };
    torch::Tensor y_hat = decode(z);
    const torch::Tensor& ls = net->log_sigma_y;  // [3], broadcast over [B, T, 3]
    auto nll = [&](const torch::Tensor& y_hat) {
      torch::Tensor terms = 0.5 * ((b.y - y_hat).pow(2) * torch::exp(-2 * ls) + 2 * ls +
                                   std::log(2 * std::numbers::pi));
      return (terms * b.target_mask).sum({1, 2});
    };
    torch::Tensor elbo_loss = kl + nll(y_hat);
    if (prior_weight <= 0.0) return elbo_loss;
    torch::Tensor z_prior = mu_p + torch::exp(log_sigma_p) * b.eps_prior;
    return (1.0 - prior_weight) * elbo_loss + prior_weight * nll(decode(z_prior));
  }

  // Writes the network input for `obs`; returns the residual output's baseline (zero otherwise).
  Baseline fillInput(std::span<const BallObservation> obs, float* xm, double origin_s) const {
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
    if (!residual) return Baseline{};
    // Observations need not be time-ordered; the fit takes the newest ones.
    std::stable_sort(pts.begin(), pts.end(),
                     [](const TimedPoint& a, const TimedPoint& b) { return a.step < b.step; });
    const Baseline base = baselineOf(pts);
    base.writeFeatures(xm, T, config.baseline_bounce);
    return base;
  }

  int stepOf(double t_s, double origin_s, const char* what) const {
    const double steps = (t_s - origin_s) / config.dt_s;
    const int k = static_cast<int>(std::lround(steps));
    TTLAB_CHECK(std::abs(steps - k) < 0.25, "TvaeForecaster::forecast", what, " time ", t_s,
                " s is not on the model's grid (origin ", origin_s, " s, dt ", config.dt_s, " s)");
    TTLAB_CHECK(k >= 0 && k < config.horizon_steps, "TvaeForecaster::forecast", what, " time ",
                t_s, " s is step ", k, ", outside the model's horizon [0, ",
                config.horizon_steps, ")");
    return k;
  }
};

namespace {

void checkConfig(const TvaeConfig& c) {
  const char* where = "TvaeForecaster";
  TTLAB_CHECK(c.horizon_steps >= 2, where, "horizon_steps = ", c.horizon_steps, ", expected >= 2");
  TTLAB_CHECK(c.dt_s > 0, where, "dt_s = ", c.dt_s, ", expected > 0");
  TTLAB_CHECK(c.hidden_units >= 1, where, "hidden_units = ", c.hidden_units, ", expected >= 1");
  TTLAB_CHECK(c.hidden_layers >= 1, where, "hidden_layers = ", c.hidden_layers, ", expected >= 1");
  TTLAB_CHECK(c.latent_dim >= 1, where, "latent_dim = ", c.latent_dim, ", expected >= 1");
  TTLAB_CHECK(c.baseline_fit_steps >= 2, where, "baseline_fit_steps = ", c.baseline_fit_steps,
              ", expected >= 2");
  TTLAB_CHECK(c.prior_path_weight >= 0.0 && c.prior_path_weight <= 1.0, where,
              "prior_path_weight = ", c.prior_path_weight, ", expected in [0, 1]");
  TTLAB_CHECK(!c.baseline_bounce || c.output == TvaeOutput::kResidual, where,
              "baseline_bounce needs output residual, got output ", tvaeOutputName(c.output));
  TTLAB_CHECK(!c.baseline_drag || c.output == TvaeOutput::kResidual, where,
              "baseline_drag needs output residual, got output ", tvaeOutputName(c.output));
}

// Least-squares parabola p(t) = C^T (1, t, t^2) through (t_i, p_i); false unless every residual
// is below max_residual_m.
bool fitParabola(const std::vector<double>& t, const std::vector<Eigen::Vector3d>& p,
                 double max_residual_m, Eigen::Matrix3d* C) {
  const int n = static_cast<int>(t.size());
  Eigen::MatrixXd A(n, 3), Y(n, 3);
  for (int i = 0; i < n; ++i) {
    A.row(i) << 1.0, t[i], t[i] * t[i];
    Y.row(i) = p[i].transpose();
  }
  *C = (A.transpose() * A).ldlt().solve(A.transpose() * Y);
  return (Y - A * *C).rowwise().norm().maxCoeff() < max_residual_m;
}

// Least-squares line p(t) = c0 + c1 t + a t^2 / 2 through (t_i, p_i) for a fixed acceleration a;
// false unless every residual is below max_residual_m.
bool fitLine(const std::vector<double>& t, const std::vector<Eigen::Vector3d>& p,
             const Eigen::Vector3d& a, double max_residual_m, Eigen::Vector3d* c0,
             Eigen::Vector3d* c1) {
  const int n = static_cast<int>(t.size());
  double s1 = 0, s2 = 0;
  Eigen::Vector3d y0 = Eigen::Vector3d::Zero(), y1 = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d y = p[i] - 0.5 * t[i] * t[i] * a;
    s1 += t[i];
    s2 += t[i] * t[i];
    y0 += y;
    y1 += t[i] * y;
  }
  const double det = n * s2 - s1 * s1;
  if (n < 2 || det <= 0) return false;
  *c1 = (n * y1 - s1 * y0) / det;
  *c0 = (y0 - s1 * *c1) / n;
  for (int i = 0; i < n; ++i) {
    if ((p[i] - *c0 - t[i] * *c1 - 0.5 * t[i] * t[i] * a).norm() >= max_residual_m) return false;
  }
  return true;
}

double median(std::vector<double>& v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Calls visit(v, a) with the velocity (at the middle) and the acceleration of the least-squares
// parabola of each consecutive 30-step block of the training flights that has >= 20 valid
// points, every residual < kBaselineOutlier_m (so bounces and outliers are left out).
template <typename Visit>
void forEachParabolaBlock(std::span<const SampledTrajectory> data, Visit visit) {
  constexpr int kBlock = 30;
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  for (const auto& traj : data) {
    for (int s = 0; s + kBlock <= traj.size(); s += kBlock) {
      t.clear();
      p.clear();
      for (int k = s; k < s + kBlock; ++k) {
        if (!traj.p_WBall_m[k].allFinite()) continue;
        t.push_back((k - s - 0.5 * (kBlock - 1)) * traj.dt_s);
        p.push_back(traj.p_WBall_m[k]);
      }
      Eigen::Matrix3d C;
      if (t.size() < 20 || !fitParabola(t, p, kBaselineOutlier_m, &C)) continue;
      visit(Eigen::Vector3d(C.row(1).transpose()), Eigen::Vector3d(2 * C.row(2).transpose()));
    }
  }
}

// Median over the parabola blocks' accelerations (gravity plus typical drag); zero if no block
// qualifies.
Eigen::Vector3d medianAcceleration(std::span<const SampledTrajectory> data) {
  std::vector<double> a[3];
  forEachParabolaBlock(data, [&](const Eigen::Vector3d&, const Eigen::Vector3d& acc) {
    for (int d = 0; d < 3; ++d) a[d].push_back(acc[d]);
  });
  if (a[0].empty()) return Eigen::Vector3d::Zero();
  return {median(a[0]), median(a[1]), median(a[2])};
}

// The baseline_drag flight model: least squares of a = g e_z - k |v| v over the parabola blocks'
// (v, a), all three axes, in the unknowns (g, k), refitted twice without the blocks whose misfit
// is over 3 times the median: a 30-frame parabola across a bounce can stay within the blocks'
// 10 cm and its acceleration is then far off (these moved plain least squares from g = -9.6 to
// -6.2 m/s^2 on the simulated flights).
DragModel fitDrag(std::span<const SampledTrajectory> data) {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> blocks;
  forEachParabolaBlock(data, [&](const Eigen::Vector3d& v, const Eigen::Vector3d& a) {
    blocks.emplace_back(v, a);
  });
  const char* where = "TvaeForecaster::train";
  TTLAB_CHECK(blocks.size() >= 2, where, "baseline_drag: ", blocks.size(),
              " 30-frame stretches of flight without bounce or outlier in the training data, "
              "expected at least 2");
  DragModel m;
  std::vector<double> misfit(blocks.size(), 0.0);
  double max_misfit = std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < 3; ++pass) {
    Eigen::Matrix2d AtA = Eigen::Matrix2d::Zero();
    Eigen::Vector2d Atb = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      if (misfit[i] > max_misfit) continue;
      const auto& [v, a] = blocks[i];
      const Eigen::Vector3d q = -v.norm() * v;  // the k column
      for (int d = 0; d < 3; ++d) {
        const Eigen::Vector2d row(d == 2 ? 1.0 : 0.0, q[d]);
        AtA += row * row.transpose();
        Atb += row * a[d];
      }
    }
    const Eigen::LDLT<Eigen::Matrix2d> ldlt(AtA);
    TTLAB_CHECK(ldlt.info() == Eigen::Success && ldlt.isPositive() &&
                    AtA(0, 0) * AtA(1, 1) - AtA(0, 1) * AtA(1, 0) > 1e-12 * AtA(0, 0) * AtA(1, 1),
                where, "baseline_drag: the training flights' speeds do not determine the drag");
    const Eigen::Vector2d x = ldlt.solve(Atb);
    m.gravity_mps2 = x[0];
    m.drag_per_m = x[1];
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      misfit[i] = (blocks[i].second - m.accel(blocks[i].first)).norm();
    }
    std::vector<double> sorted = misfit;
    max_misfit = 3.0 * median(sorted);
  }
  return m;
}

// The baseline bounce (tvae.h): medians over the training flights of the plane height and the
// velocity ratios of their first bounce. A bounce is the first local minimum of z (over +-8
// steps) with >= 12 valid points in each of the 25-step windows 2 steps either side whose
// trajectories under the baseline's acceleration `accel_mps2` fit within 5 cm and descend / rise
// at > 0.5 m/s at the contact, taken where the two sides' z meet. A ratio on x or y needs
// > 0.5 m/s of approach speed along it (else it is 1 if no flight gives one).
BounceModel medianBounce(std::span<const SampledTrajectory> data,
                         const Eigen::Vector3d& accel_mps2) {
  constexpr int kLocal = 8, kGap = 2, kWindow = 25, kMinPoints = 12;
  constexpr double kMinSpeed_mps = 0.5, kMaxResidual_m = 0.05;
  std::vector<double> plane, ratio[3];
  for (const auto& traj : data) {
    const int L = traj.size();
    for (int k = kGap + kMinPoints; k + kGap + kMinPoints < L; ++k) {
      const Eigen::Vector3d& pk = traj.p_WBall_m[k];
      if (!pk.allFinite()) continue;
      bool local_min = true;
      for (int j = std::max(0, k - kLocal); j <= std::min(L - 1, k + kLocal) && local_min; ++j) {
        const Eigen::Vector3d& pj = traj.p_WBall_m[j];
        local_min = !pj.allFinite() || pj.z() >= pk.z();
      }
      if (!local_min) continue;
      // Lines c0 + c1 t under the fixed acceleration a either side of `center` (2 steps left out
      // each side; t in seconds from frame k) and their meeting time t_c; false if a side does
      // not fit. (Free parabolas would extrapolate the noise to the contact ~5x more.)
      Eigen::Vector3d b0, b1, a0, a1;
      double t_c = 0.0;
      auto fitSides = [&](int center) {
        std::vector<double> tb, ta;
        std::vector<Eigen::Vector3d> pb, pa;
        const int j_end = std::min(L - 1, center + kGap + kWindow);
        for (int j = std::max(0, center - kGap - kWindow); j <= j_end; ++j) {
          if (!traj.p_WBall_m[j].allFinite() || std::abs(j - center) < kGap) continue;
          (j < center ? tb : ta).push_back((j - k) * traj.dt_s);
          (j < center ? pb : pa).push_back(traj.p_WBall_m[j]);
        }
        if (static_cast<int>(tb.size()) < kMinPoints || static_cast<int>(ta.size()) < kMinPoints ||
            !fitLine(tb, pb, accel_mps2, kMaxResidual_m, &b0, &b1) ||
            !fitLine(ta, pa, accel_mps2, kMaxResidual_m, &a0, &a1)) {
          return false;
        }
        const double t0 = (center - k) * traj.dt_s;
        const double slope = b1.z() - a1.z();
        t_c = std::abs(slope) > 1e-9 ? (a0.z() - b0.z()) / slope : t0;
        if (std::abs(t_c - t0) > kLocal * traj.dt_s) t_c = t0;
        return true;
      };
      // The minimum frame of noisy positions may be a step or two off the contact: fit again
      // around the frame nearest the first estimate, so neither side holds the other's points.
      if (!fitSides(k)) continue;
      const int center = k + static_cast<int>(std::lround(t_c / traj.dt_s));
      if (center != k && !fitSides(center)) continue;
      const Eigen::Vector3d v_before = b1 + t_c * accel_mps2;
      const Eigen::Vector3d v_after = a1 + t_c * accel_mps2;
      if (v_before.z() > -kMinSpeed_mps || v_after.z() < kMinSpeed_mps) continue;
      plane.push_back(b0.z() + t_c * b1.z() + 0.5 * t_c * t_c * accel_mps2.z());
      for (int d = 0; d < 3; ++d) {
        if (std::abs(v_before[d]) > kMinSpeed_mps) ratio[d].push_back(v_after[d] / v_before[d]);
      }
      break;  // the first bounce only
    }
  }
  BounceModel m;
  TTLAB_CHECK(!plane.empty(), "TvaeForecaster::train",
              "baseline_bounce: no bounce found in the training flights (expected a local minimum "
              "of z with a parabola descending into it and one rising out of it)");
  m.plane_z_m = median(plane);
  for (int d = 0; d < 3; ++d) m.restitution[d] = ratio[d].empty() ? 1.0 : median(ratio[d]);
  return m;
}

std::vector<int> iota(int n) {
  std::vector<int> v(n);
  for (int i = 0; i < n; ++i) v[i] = i;
  return v;
}

}  // namespace

TvaeOutput parseTvaeOutput(const std::string& text) {
  if (text == "absolute") return TvaeOutput::kAbsolute;
  if (text == "residual") return TvaeOutput::kResidual;
  throw std::invalid_argument("TVAE output \"" + text + "\", expected absolute or residual");
}

const char* tvaeOutputName(TvaeOutput output) {
  return output == TvaeOutput::kResidual ? "residual" : "absolute";
}

TvaeForecaster TvaeForecaster::train(std::span<const SampledTrajectory> trajectories,
                                     const TvaeConfig& config, const NnTrainOptions& options,
                                     TrainReport* report) {
  const char* where = "TvaeForecaster::train";
  checkConfig(config);
  TTLAB_CHECK(trajectories.size() >= 2, where, "got ", trajectories.size(),
              " trajectories, expected at least 2");
  for (std::size_t i = 0; i < trajectories.size(); ++i) {
    TTLAB_CHECK(std::abs(trajectories[i].dt_s - config.dt_s) <= 1e-9 * config.dt_s, where,
                "trajectory ", i, " has dt ", trajectories[i].dt_s, " s, the model ",
                config.dt_s, " s");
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
  const std::vector<SampledTrajectory> cleaned =
      detail::cleanedTrainingSet(trajectories, options.clean_outliers_m, where);
  if (!cleaned.empty()) trajectories = cleaned;
  const auto t_start = std::chrono::steady_clock::now();
  setTorchThreads(options.threads);

  auto split_rng = makeRng(options.seed, {1});
  auto [train_idx, val_idx] =
      detail::splitIndices(static_cast<int>(trajectories.size()), options.validation_fraction,
                           split_rng);
  std::vector<SampledTrajectory> train_set;
  for (int i : train_idx) train_set.push_back(trajectories[i]);

  auto impl = std::make_shared<Impl>();
  impl->config = config;
  impl->norm = Normalizer::fit(train_set);
  if (config.output == TvaeOutput::kResidual) impl->baseline_accel_mps2 = medianAcceleration(train_set);
  if (config.output == TvaeOutput::kResidual && config.baseline_bounce) {
    impl->bounce = medianBounce(train_set, impl->baseline_accel_mps2);
  }
  if (config.output == TvaeOutput::kResidual && config.baseline_drag) {
    impl->drag = fitDrag(train_set);
  }
  torch::manual_seed(options.seed);
  impl->net = std::make_shared<TvaeNet>(config);

  const Augmentation aug{options.missing_prob, options.outlier_prob};
  // Fixed validation batches (same cut points, augmentation and noise every epoch), so the
  // validation loss changes only with the weights.
  std::vector<Batch> val_batches;
  {
    auto val_rng = makeRng(options.seed, {2});
    for (std::size_t s = 0; s < val_idx.size(); s += options.batch_size) {
      const std::size_t e = std::min(val_idx.size(), s + options.batch_size);
      val_batches.push_back(impl->makeBatch(
          trajectories, std::span<const int>(val_idx).subspan(s, e - s), aug, val_rng));
    }
  }
  auto validate = [&] {
    torch::NoGradGuard no_grad;
    double sum = 0;
    for (const auto& b : val_batches) {
      sum += impl->loss(b, config.prior_path_weight).sum().item<double>();
    }
    return sum / val_idx.size();
  };

  torch::optim::Adam optimizer(impl->net->parameters(),
                               torch::optim::AdamOptions(options.learning_rate));
  TrainReport rep;
  rep.best_validation_loss = std::numeric_limits<double>::infinity();
  std::vector<torch::Tensor> best = detail::snapshotParameters(*impl->net);
  std::vector<int> order = iota(static_cast<int>(train_set.size()));
  const int batches = static_cast<int>((order.size() + options.batch_size - 1) / options.batch_size);
  int since_best = 0;
  for (int epoch = 1; epoch <= options.max_epochs; ++epoch) {
    auto rng = makeRng(options.seed, {3, static_cast<std::uint64_t>(epoch)});
    std::shuffle(order.begin(), order.end(), rng);
    for (auto& group : optimizer.param_groups()) {
      static_cast<torch::optim::AdamOptions&>(group.options())
          .lr(options.learning_rate * std::pow(options.lr_decay, epoch - 1));
    }
    double train_sum = 0;
    for (int bi = 0; bi < batches; ++bi) {
      const std::size_t s = static_cast<std::size_t>(bi) * options.batch_size;
      const std::size_t e = std::min(order.size(), s + options.batch_size);
      Batch b = impl->makeBatch(train_set, std::span<const int>(order).subspan(s, e - s), aug, rng);
      optimizer.zero_grad();
      torch::Tensor per_example = impl->loss(b, config.prior_path_weight);
      torch::Tensor loss = per_example.mean();
      loss.backward();
      optimizer.step();
      train_sum += per_example.sum().item<double>();
      if (options.on_batch) options.on_batch(epoch, bi + 1, batches);
    }
    EpochReport er;
    er.epoch = epoch;
    er.train_loss = train_sum / order.size();
    er.validation_loss = validate();
    er.improved = er.validation_loss < rep.best_validation_loss;
    er.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    if (er.improved) {
      rep.best_validation_loss = er.validation_loss;
      rep.best_epoch = epoch;
      best = detail::snapshotParameters(*impl->net);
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
  detail::restoreParameters(best, impl->net.get());
  impl->net->eval();
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (report != nullptr) *report = rep;
  return TvaeForecaster(impl);
}

BallForecast TvaeForecaster::forecast(std::span<const BallObservation> observations,
                                      const ForecastGrid& grid, int num_samples,
                                      std::mt19937_64& rng) const {
  const char* where = "TvaeForecaster::forecast";
  TTLAB_CHECK(num_samples >= 2, where, "num_samples = ", num_samples, ", expected >= 2");
  TTLAB_CHECK(!observations.empty(), where,
              "no observations (the first one fixes the time origin)");
  TTLAB_CHECK(std::abs(grid.dt_s - impl_->config.dt_s) <= 1e-9 * impl_->config.dt_s, where,
              "grid dt ", grid.dt_s, " s, the model's is ", impl_->config.dt_s, " s");
  const int T = impl_->config.horizon_steps, K = impl_->config.latent_dim;
  const double origin = observations.front().t_s;
  std::vector<int> steps(grid.num_steps);
  for (int j = 0; j < grid.num_steps; ++j) steps[j] = impl_->stepOf(grid.time(j), origin, "grid");

  c10::InferenceMode inference;
  torch::Tensor xm = torch::zeros({1, inputSize(impl_->config)});
  const Baseline base = impl_->fillInput(observations, xm.data_ptr<float>(), origin);
  const bool residual = impl_->config.output == TvaeOutput::kResidual;
  auto [mu, log_sigma] = impl_->net->encode(xm);
  torch::Tensor z = mu + torch::exp(log_sigma) * detail::normalTensor({num_samples, K}, rng);
  torch::Tensor y_hat = impl_->net->decode(z, xm).contiguous();
  const float* y = y_hat.data_ptr<float>();

  BallForecast out;
  out.t_s.resize(grid.num_steps);
  for (int j = 0; j < grid.num_steps; ++j) out.t_s[j] = grid.time(j);
  out.samples_WBall_m.assign(num_samples, std::vector<Eigen::Vector3d>(grid.num_steps));
  std::vector<Eigen::Vector3d> base_u(grid.num_steps, Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> gain(grid.num_steps, Eigen::Vector3d::Ones());
  if (residual) {
    for (int j = 0; j < grid.num_steps; ++j) {
      base_u[j] = base.at(steps[j], T);
      gain[j] = base.gain(steps[j], impl_->config.dt_s, impl_->norm);
    }
  }
  for (int s = 0; s < num_samples; ++s) {
    for (int j = 0; j < grid.num_steps; ++j) {
      const float* u = y + (static_cast<std::int64_t>(s) * T + steps[j]) * 3;
      out.samples_WBall_m[s][j] =
          impl_->norm.toMetres(gain[j].cwiseProduct(Eigen::Vector3d(u[0], u[1], u[2])) + base_u[j]);
    }
  }
  const Eigen::Vector3d sigma_y = observationStd_m();
  setMomentsFromSamples(&out, sigma_y.cwiseAbs2().asDiagonal().toDenseMatrix());
  return out;
}

Eigen::Vector3d TvaeForecaster::baselineAcceleration_mps2() const {
  return impl_->baseline_accel_mps2;
}

double TvaeForecaster::baselineBouncePlane_m() const { return impl_->bounce.plane_z_m; }

Eigen::Vector3d TvaeForecaster::baselineBounceRestitution() const {
  return impl_->bounce.restitution;
}

double TvaeForecaster::baselineGravity_mps2() const { return impl_->drag.gravity_mps2; }

double TvaeForecaster::baselineDrag_per_m() const { return impl_->drag.drag_per_m; }

Eigen::Vector3d TvaeForecaster::observationStd_m() const {
  torch::NoGradGuard no_grad;
  torch::Tensor s = torch::exp(impl_->net->log_sigma_y);
  const float* p = s.data_ptr<float>();
  return Eigen::Vector3d(p[0], p[1], p[2]).cwiseProduct(impl_->norm.scale_m);
}

double TvaeForecaster::negativeElbo(std::span<const SampledTrajectory> trajectories,
                                    std::uint64_t seed) const {
  TTLAB_CHECK(!trajectories.empty(), "TvaeForecaster::negativeElbo", "no trajectories");
  torch::NoGradGuard no_grad;
  auto rng = makeRng(seed, {4});
  const std::vector<int> idx = iota(static_cast<int>(trajectories.size()));
  double sum = 0;
  for (std::size_t s = 0; s < idx.size(); s += 64) {
    const std::size_t e = std::min(idx.size(), s + 64);
    Batch b = impl_->makeBatch(trajectories, std::span<const int>(idx).subspan(s, e - s), {}, rng);
    sum += impl_->loss(b, 0.0).sum().item<double>();
  }
  return sum / idx.size();
}

const TvaeConfig& TvaeForecaster::config() const { return impl_->config; }

std::string TvaeForecaster::toBytes() const {
  const TvaeConfig& c = impl_->config;
  detail::HeaderFields fields = {
      {"horizon_steps", std::to_string(c.horizon_steps)},
      {"dt_s", detail::headerNumber(c.dt_s)},
      {"hidden_units", std::to_string(c.hidden_units)},
      {"hidden_layers", std::to_string(c.hidden_layers)},
      {"latent_dim", std::to_string(c.latent_dim)},
      {"decoder_uses_observations", c.decoder_uses_observations ? "1" : "0"},
      {"linear_skip", c.linear_skip ? "1" : "0"},
      {"output", tvaeOutputName(c.output)},
      {"baseline_fit_steps", std::to_string(c.baseline_fit_steps)},
  };
  impl_->norm.write(&fields);
  if (c.output == TvaeOutput::kResidual) {
    fields.emplace_back("baseline_accel_mps2", detail::headerVector3(impl_->baseline_accel_mps2));
    fields.emplace_back("baseline_bounce", c.baseline_bounce ? "1" : "0");
    if (c.baseline_bounce) {
      fields.emplace_back("bounce_plane_z_m", detail::headerNumber(impl_->bounce.plane_z_m));
      fields.emplace_back("bounce_restitution", detail::headerVector3(impl_->bounce.restitution));
    }
    fields.emplace_back("baseline_drag", c.baseline_drag ? "1" : "0");
    if (c.baseline_drag) {
      fields.emplace_back("drag_gravity_mps2", detail::headerNumber(impl_->drag.gravity_mps2));
      fields.emplace_back("drag_per_m", detail::headerNumber(impl_->drag.drag_per_m));
    }
  }
  return detail::modelFileBytes("tvae", fields, *impl_->net);
}

TvaeForecaster TvaeForecaster::fromBytes(const std::string& bytes, const std::string& source) {
  const detail::ModelFile file = detail::parseModelFile(bytes, source, "tvae");
  auto impl = std::make_shared<Impl>();
  TvaeConfig& c = impl->config;
  // Bounds far above any trained model's, so a corrupt header cannot ask for a huge network.
  c.horizon_steps = file.integer("horizon_steps", 2, 100000);
  c.dt_s = file.number("dt_s");
  c.hidden_units = file.integer("hidden_units", 1, 4096);
  c.hidden_layers = file.integer("hidden_layers", 1, 64);
  c.latent_dim = file.integer("latent_dim", 1, 4096);
  c.decoder_uses_observations = file.integer("decoder_uses_observations", 0, 1) != 0;
  c.linear_skip = file.integer("linear_skip", 0, 1) != 0;
  // Files written before the residual output existed have no "output" field: absolute.
  if (file.fields.count("output") != 0) {
    try {
      c.output = parseTvaeOutput(file.field("output"));
    } catch (const std::invalid_argument& e) {
      file.fail(e.what());
    }
    c.baseline_fit_steps = file.integer("baseline_fit_steps", 2, 100000);
    // Residual files written before the baseline bounce existed have no such field.
    c.baseline_bounce =
        file.fields.count("baseline_bounce") != 0 && file.integer("baseline_bounce", 0, 1) != 0;
    c.baseline_drag =
        file.fields.count("baseline_drag") != 0 && file.integer("baseline_drag", 0, 1) != 0;
  }
  try {
    checkConfig(c);
  } catch (const std::invalid_argument& e) {
    file.fail(std::string("invalid config in header: ") + e.what());
  }
  impl->norm = Normalizer::read(file);
  if (c.output == TvaeOutput::kResidual) {
    impl->baseline_accel_mps2 = file.vector3("baseline_accel_mps2");
  }
  if (c.baseline_bounce) {
    impl->bounce.plane_z_m = file.number("bounce_plane_z_m");
    impl->bounce.restitution = file.vector3("bounce_restitution");
  }
  if (c.baseline_drag) {
    impl->drag.gravity_mps2 = file.number("drag_gravity_mps2");
    impl->drag.drag_per_m = file.number("drag_per_m");
  }
  impl->net = std::make_shared<TvaeNet>(c);
  detail::loadParameters(file, impl->net.get());
  impl->net->eval();
  return TvaeForecaster(impl);
}

}  // namespace ttlab::nn
