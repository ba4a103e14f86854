#include "core/forecast/promp_ball_forecaster.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "core/check.h"

namespace ttlab {
namespace {

constexpr int kDofs = 3;

void checkConfig(const BallProMPConfig& c) {
  const char* where = "BallProMPForecaster";
  TTLAB_CHECK(c.span_s > 0, where, "span_s = ", c.span_s, ", expected > 0");
  TTLAB_CHECK(c.span_margin >= 0, where, "span_margin = ", c.span_margin, ", expected >= 0");
  TTLAB_CHECK(c.max_launch_lead_s >= 0, where, "max_launch_lead_s = ", c.max_launch_lead_s,
              ", expected >= 0");
  TTLAB_CHECK(c.lead_coarse_step_s > 0 && c.lead_fine_step_s > 0, where,
              "lead_coarse_step_s = ", c.lead_coarse_step_s, ", lead_fine_step_s = ",
              c.lead_fine_step_s, ", expected both > 0");
  TTLAB_CHECK(c.gate_chi2 > 0, where, "gate_chi2 = ", c.gate_chi2, ", expected > 0");
  TTLAB_CHECK(c.min_observations >= 1, where, "min_observations = ", c.min_observations,
              ", expected >= 1");
}

std::vector<BallObservation> validObservations(std::span<const BallObservation> observations) {
  std::vector<BallObservation> valid;
  valid.reserve(observations.size());
  for (const BallObservation& o : observations) {
    if (o.valid()) valid.push_back(o);
  }
  return valid;
}

}  // namespace

BallProMPForecaster::BallProMPForecaster(ProMP promp, const BallProMPConfig& config)
    : promp_(std::move(promp)), config_(config) {
  checkConfig(config_);
  TTLAB_CHECK(promp_.dofs() == kDofs, "BallProMPForecaster", "the ProMP has ", promp_.dofs(),
              " DoFs, expected 3 (ball positions)");
}

BallProMPForecaster BallProMPForecaster::train(std::span<const SampledTrajectory> flights,
                                               const BallProMPConfig& config,
                                               LearningReport* report) {
  const char* where = "BallProMPForecaster::train";
  checkConfig(config);
  TTLAB_CHECK(flights.size() >= 2, where, "got ", flights.size(), " flights, expected >= 2");
  std::vector<PhasedDemonstration> demos;
  demos.reserve(flights.size());
  for (std::size_t i = 0; i < flights.size(); ++i) {
    const SampledTrajectory& f = flights[i];
    TTLAB_CHECK(f.dt_s > 0, where, "flight ", i, " has dt ", f.dt_s, " s, expected > 0");
    // Entries within the span (phase <= 1); later ones are outside the model.
    int n = 0;
    while (n < f.size() && (f.time(n) - f.t0_s) <= config.span_s * (1.0 + 1e-9)) ++n;
    PhasedDemonstration d;
    d.z.resize(n);
    d.y.resize(n, kDofs);
    int valid = 0;
    for (int k = 0; k < n; ++k) {
      d.z[k] = (f.time(k) - f.t0_s) / config.span_s;
      d.y.row(k) = f.p_WBall_m[k].transpose();
      valid += f.p_WBall_m[k].allFinite();
    }
    TTLAB_CHECK(valid >= 1, where, "flight ", i, " has no valid position within span_s = ",
                config.span_s, " s of its launch");
    demos.push_back(std::move(d));
  }
  ProMP promp = learnProMP(BasisFunctions(config.basis), demos, config.learning, report);
  return BallProMPForecaster(std::move(promp), config);
}

double BallProMPForecaster::logLikelihoodAt(std::span<const BallObservation> valid,
                                            double t_launch_s) const {
  Eigen::VectorXd z(valid.size());
  Eigen::MatrixXd y(valid.size(), kDofs);
  for (std::size_t i = 0; i < valid.size(); ++i) {
    z[i] = (valid[i].t_s - t_launch_s) / config_.span_s;
    y.row(i) = valid[i].p_WBall_m.transpose();
  }
  return promp_.logLikelihood(z, y);
}

double BallProMPForecaster::estimateLaunchTime(
    std::span<const BallObservation> observations) const {
  const std::vector<BallObservation> valid = validObservations(observations);
  TTLAB_CHECK(static_cast<int>(valid.size()) >= config_.min_observations,
              "BallProMPForecaster::estimateLaunchTime", valid.size(),
              " valid observations, expected >= ", config_.min_observations);
  const double t_first = valid.front().t_s;
  // Coarse grid over the lead, then a fine grid around its best point. The log-likelihood is
  // smooth in the lead on the coarse step's scale (the ball moves ~3 cm in 5 ms, the learned
  // launch spread is a few cm).
  auto search = [&](double lo, double hi, double step, double* best_lead) {
    double best = -std::numeric_limits<double>::infinity();
    const int n = static_cast<int>(std::floor((hi - lo) / step + 1e-9)) + 1;
    for (int i = 0; i < n; ++i) {
      const double lead = std::min(hi, lo + i * step);
      const double ll = logLikelihoodAt(valid, t_first - lead);
      if (ll > best) {
        best = ll;
        *best_lead = lead;
      }
    }
  };
  double lead = 0.0;
  search(0.0, config_.max_launch_lead_s, config_.lead_coarse_step_s, &lead);
  const double lo = std::max(0.0, lead - config_.lead_coarse_step_s);
  const double hi = std::min(config_.max_launch_lead_s, lead + config_.lead_coarse_step_s);
  search(lo, hi, config_.lead_fine_step_s, &lead);
  return t_first - lead;
}

BallForecast BallProMPForecaster::forecast(std::span<const BallObservation> observations,
                                           const ForecastGrid& grid, int num_samples,
                                           std::mt19937_64& rng) const {
  const char* where = "BallProMPForecaster::forecast";
  TTLAB_CHECK(num_samples >= 0, where, "num_samples = ", num_samples, ", expected >= 0");
  TTLAB_CHECK(grid.num_steps >= 0 && grid.dt_s > 0, where, "grid has ", grid.num_steps,
              " steps of ", grid.dt_s, " s, expected >= 0 steps of > 0 s");
  const std::vector<BallObservation> valid = validObservations(observations);
  TTLAB_CHECK(static_cast<int>(valid.size()) >= config_.min_observations, where, valid.size(),
              " valid observations, expected >= ", config_.min_observations);
  double t_launch = estimateLaunchTime(valid);
  // Sequential conditioning on the valid observations, gated by the predictive distribution.
  // If the gate rejects any, the launch time is searched again without them (an outlier pulls
  // the likelihood-based search too) and the conditioning repeated.
  ProMP posterior = promp_;
  ConditionWorkspace ws(kDofs, promp_.basisSize());
  Eigen::Vector3d mean;
  Eigen::Matrix3d cov;
  std::vector<BallObservation> accepted;
  auto condition = [&](std::span<const BallObservation> obs) {
    posterior = promp_;
    accepted.clear();
    for (const BallObservation& o : obs) {
      const double z = (o.t_s - t_launch) / config_.span_s;
      posterior.marginal(z, Derivative::kPosition, 1.0, true, mean, cov);
      const Eigen::Vector3d r = o.p_WBall_m - mean;
      const Eigen::LLT<Eigen::Matrix3d> llt(cov);
      if (llt.info() != Eigen::Success || r.dot(llt.solve(r)) > config_.gate_chi2) continue;
      posterior.conditionJoint(z, Derivative::kPosition, 1.0, o.p_WBall_m, ws, posterior);
      accepted.push_back(o);
    }
  };
  condition(valid);
  if (accepted.size() < valid.size() &&
      static_cast<int>(accepted.size()) >= config_.min_observations) {
    t_launch = estimateLaunchTime(accepted);
    const std::vector<BallObservation> inliers = accepted;
    condition(inliers);
  }

  const double z_max = 1.0 + config_.span_margin;
  if (grid.num_steps > 0) {
    const double z_last = (grid.time(grid.num_steps - 1) - t_launch) / config_.span_s;
    TTLAB_CHECK(z_last <= z_max + 1e-9, where, "grid ends at ", grid.time(grid.num_steps - 1),
                " s, phase ", z_last, " of a flight launched at ", t_launch,
                " s; the model covers phases up to ", z_max, " (span_s = ", config_.span_s,
                " s)");
  }

  BallForecast out;
  out.t_s.resize(grid.num_steps);
  out.mean_WBall_m.resize(grid.num_steps);
  out.cov_WBall_m2.resize(grid.num_steps);
  Eigen::VectorXd z(grid.num_steps);
  for (int k = 0; k < grid.num_steps; ++k) {
    out.t_s[k] = grid.time(k);
    z[k] = (out.t_s[k] - t_launch) / config_.span_s;
    posterior.marginal(z[k], Derivative::kPosition, 1.0, true, mean, cov);
    out.mean_WBall_m[k] = mean;
    out.cov_WBall_m2[k] = 0.5 * (cov + cov.transpose());
  }
  out.samples_WBall_m.resize(num_samples);
  for (int s = 0; s < num_samples; ++s) {
    const Eigen::MatrixXd y = posterior.sampleTrajectory(z, rng, true);
    out.samples_WBall_m[s].resize(grid.num_steps);
    for (int k = 0; k < grid.num_steps; ++k) out.samples_WBall_m[s][k] = y.row(k).transpose();
  }
  return out;
}

}  // namespace ttlab
