// Internal to core/forecast/nn (LibTorch): the TVAE's network and its loss (thesis 4.3; the
// model and its options are described in tvae.h). All tensors are float32 in the normalised
// units of the model's Normalizer; B = batch size, T = horizon_steps, K = latent_dim.
//
// Input layout (tvaeInputSize): x (3 T: the observed positions, zero elsewhere), the mask x-hat
// (T: 1 where observed), then for the residual output the baseline's features (p_0, v, t_n / T:
// 7 numbers) and, with baseline_bounce, (bounce predicted, contact tau: 2 numbers).
#pragma once

#include <torch/torch.h>

#include <utility>
#include <vector>

#include "core/forecast/nn/tvae.h"

namespace ttlab::nn::detail {

inline constexpr int kTvaeBaselineFeatures = 7;
inline constexpr int kTvaeBounceFeatures = 2;

inline int tvaeInputSize(const TvaeConfig& c) {
  if (c.output != TvaeOutput::kResidual) return 4 * c.horizon_steps;
  return 4 * c.horizon_steps + kTvaeBaselineFeatures + (c.baseline_bounce ? kTvaeBounceFeatures : 0);
}

// One mini-batch of training examples (normalised units).
struct TvaeBatch {
  torch::Tensor xm_full;      // [B, tvaeInputSize]: the whole window (encoder of q(z | y_1:T))
  torch::Tensor xm_part;      // [B, tvaeInputSize]: the observed part, augmented (q(z | y_1:t-1), decoder)
  torch::Tensor baseline;     // [B, T, 3]: residual output's baseline from xm_part (else undefined)
  torch::Tensor gain;         // [B, T, 3]: residual output's correction gain (else undefined)
  torch::Tensor y;            // [B, T, 3]
  torch::Tensor target_mask;  // [B, T, 1]: 1 on valid future steps t..T_n
  torch::Tensor eps;          // [B, K] reparameterisation noise
  torch::Tensor eps_prior;    // [B, K] noise for the prior path (undefined if unused)
};

// Encoder g_phi and decoder f_theta, dense with ReLU (thesis 4.3.5). The decoder's first layer is
// split into a z part and an (x, x-hat) part: the same affine map as one layer on the
// concatenation, but at prediction the observation part is computed once for all samples.
struct TvaeNet : torch::nn::Module {
  explicit TvaeNet(const TvaeConfig& c);
  // -> (mu, log sigma), each [B, K].
  std::pair<torch::Tensor, torch::Tensor> encode(const torch::Tensor& xm);
  // z [B, K], xm [B or 1, tvaeInputSize] -> y-hat [B, T, 3] (normalised; for the residual output
  // the correction to the baseline).
  torch::Tensor decode(const torch::Tensor& z, const torch::Tensor& xm);

  int T, K;
  bool conditioned;
  std::vector<torch::nn::Linear> enc, dec;
  torch::nn::Linear enc_out{nullptr}, dec_z{nullptr}, dec_x{nullptr}, dec_out{nullptr}, dec_skip{nullptr};
  torch::Tensor log_sigma_y;
};


// Negative lower bound of eq. 4.3 per example, [B]:
//   KL(q(z | y_1:T) || q(z | y_1:t-1)) - log p(y_t:T | y_1:t-1, z),  z ~ q(z | y_1:T) by b.eps,
// with y ~ N(y-hat, Sigma_y). With prior_weight w > 0 mixed with the prior path's negative
// log-likelihood (z ~ q(z | y_1:t-1) by b.eps_prior; TvaeConfig::prior_path_weight).
torch::Tensor tvaeLoss(TvaeNet& net, const TvaeBatch& b, double prior_weight);

}  // namespace ttlab::nn::detail
