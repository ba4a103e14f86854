#include "core/forecast/nn/tvae_network.h"

#include <cmath>
#include <numbers>
#include <string>

namespace ttlab::nn::detail {

TvaeNet::TvaeNet(const TvaeConfig& c)
  : T(c.horizon_steps), K(c.latent_dim), conditioned(c.decoder_uses_observations) {
  const int in = tvaeInputSize(c);  // x (3 T), x-hat (T), then the residual output's baseline features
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

std::pair<torch::Tensor, torch::Tensor> TvaeNet::encode(const torch::Tensor& xm) {
  torch::Tensor h = xm;
  for (auto& layer : enc) h = torch::relu(layer->forward(h));
  torch::Tensor out = enc_out->forward(h);
  // Bounded log sigma keeps exp() and the KL finite early in training.
  return {out.slice(1, 0, K), torch::clamp(out.slice(1, K, 2 * K), -12.0, 5.0)};
}

torch::Tensor TvaeNet::decode(const torch::Tensor& z, const torch::Tensor& xm) {
  torch::Tensor h = dec_z->forward(z);
  if (conditioned) h = h + dec_x->forward(xm);
  h = torch::relu(h);
  for (auto& layer : dec) h = torch::relu(layer->forward(h));
  torch::Tensor y = dec_out->forward(h);
  if (dec_skip) y = y + dec_skip->forward(xm);
  return y.view({-1, T, 3});
}

torch::Tensor tvaeLoss(TvaeNet& net, const TvaeBatch& b, double prior_weight) {
  auto [mu_q, log_sigma_q] = net.encode(b.xm_full);
  auto [mu_p, log_sigma_p] = net.encode(b.xm_part);
  // KL(N(mu_q, s_q) || N(mu_p, s_p)), closed form, summed over the K latent dimensions.
  torch::Tensor kl = (log_sigma_p - log_sigma_q +
                      (torch::exp(2 * log_sigma_q) + (mu_q - mu_p).pow(2)) /
                          (2 * torch::exp(2 * log_sigma_p)) -
                      0.5)
                         .sum(1);
  torch::Tensor z = mu_q + torch::exp(log_sigma_q) * b.eps;
  auto decode = [&](const torch::Tensor& z) {
    torch::Tensor out = net.decode(z, b.xm_part);
    return b.baseline.defined() ? b.baseline + b.gain * out : out;
  };
  torch::Tensor y_hat = decode(z);
  const torch::Tensor& ls = net.log_sigma_y;  // [3], broadcast over [B, T, 3]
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

}  // namespace ttlab::nn::detail
