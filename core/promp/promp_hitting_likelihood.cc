#include "core/promp/promp_hitting_likelihood.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/check.h"
#include "core/gaussian.h"

namespace ttlab {
namespace {

constexpr double kMinusInf = -std::numeric_limits<double>::infinity();

void checkBall(const BallTrajectoryGaussian& ball, const char* where) {
  TTLAB_CHECK(ball.t_s.size() == ball.mean_W.size() && ball.t_s.size() == ball.cov_W.size(),
              where, "ball has ", ball.t_s.size(), " times, ", ball.mean_W.size(), " means and ",
              ball.cov_W.size(), " covariances, expected equal counts");
  TTLAB_CHECK(!ball.t_s.empty(), where, "ball trajectory is empty");
  for (std::size_t i = 1; i < ball.t_s.size(); ++i) {
    TTLAB_CHECK(ball.t_s[i] > ball.t_s[i - 1], where, "ball times are not increasing at sample ",
                i);
  }
}

// Ball distribution at time t by linear interpolation; false outside the sampled span.
bool ballAt(const BallTrajectoryGaussian& ball, double t, TaskSpaceGaussian& out) {
  const auto& ts = ball.t_s;
  if (t < ts.front() || t > ts.back()) return false;
  const auto it = std::upper_bound(ts.begin(), ts.end(), t);
  if (it == ts.end()) {
    out.mean = ball.mean_W.back();
    out.cov = ball.cov_W.back();
    return true;
  }
  const std::size_t j = static_cast<std::size_t>(it - ts.begin());
  const double w = (t - ts[j - 1]) / (ts[j] - ts[j - 1]);
  out.mean = (1 - w) * ball.mean_W[j - 1] + w * ball.mean_W[j];
  out.cov = (1 - w) * ball.cov_W[j - 1] + w * ball.cov_W[j];
  return true;
}

double logPrior(double z, const HittingOptions& options) {
  if (options.prior == HitTimePrior::kUniform) return 0.0;  // density 1 on [0, 1]
  const double u = (z - options.prior_mean_z) / options.prior_sd_z;
  return -0.5 * (kLog2Pi + u * u) - std::log(options.prior_sd_z);
}

}  // namespace

RacketPhaseTable racketPhaseTable(const ProMP& promp, const ForwardKinematics& fk,
                                  int phase_samples) {
  TTLAB_CHECK(phase_samples >= 2, "racketPhaseTable", "phase_samples is ", phase_samples,
              ", expected >= 2");
  RacketPhaseTable table;
  TaskSpaceWorkspace ws(promp.dofs(), promp.basisSize());
  for (int i = 0; i < phase_samples; ++i) {
    const double z = static_cast<double>(i) / (phase_samples - 1);
    table.z.push_back(z);
    table.racket.push_back(taskSpaceDistribution(promp, fk, z, /*with_noise=*/false, ws));
  }
  return table;
}

double logHitDensity(const TaskSpaceGaussian& ball, const TaskSpaceGaussian& racket) {
  const Eigen::LLT<Eigen::Matrix3d> llt(ball.cov + racket.cov);
  TTLAB_CHECK(llt.info() == Eigen::Success, "logHitDensity",
              "ball + racket covariance is not positive definite");
  const Eigen::Vector3d white = llt.matrixL().solve(ball.mean - racket.mean);
  const double log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
  return -0.5 * (3.0 * kLog2Pi + log_det + white.squaredNorm());
}

double logHittingLikelihood(const RacketPhaseTable& racket, const BallTrajectoryGaussian& ball,
                            double t0_s, double duration_s, const HittingOptions& options) {
  const char* where = "logHittingLikelihood";
  checkBall(ball, where);
  TTLAB_CHECK(racket.z.size() >= 2 && racket.z.size() == racket.racket.size(), where,
              "racket table has ", racket.z.size(), " phases, expected >= 2");
  TTLAB_CHECK(std::isfinite(duration_s) && duration_s > 0, where, "duration_s is ", duration_s,
              ", expected > 0");
  TTLAB_CHECK(options.prior == HitTimePrior::kUniform || options.prior_sd_z > 0, where,
              "prior_sd_z is ", options.prior_sd_z, ", expected > 0");
  // Trapezoid rule in log space: log sum_i w_i exp(l_i) with the running maximum factored out.
  const std::size_t n = racket.z.size();
  double max_term = kMinusInf;
  double scaled_sum = 0.0;
  TaskSpaceGaussian ball_at;
  for (std::size_t i = 0; i < n; ++i) {
    if (!ballAt(ball, t0_s + racket.z[i] * duration_s, ball_at)) continue;
    const double dz_left = i > 0 ? racket.z[i] - racket.z[i - 1] : 0.0;
    const double dz_right = i + 1 < n ? racket.z[i + 1] - racket.z[i] : 0.0;
    const double weight = 0.5 * (dz_left + dz_right);
    const double term = std::log(weight) + logHitDensity(ball_at, racket.racket[i]) +
                        logPrior(racket.z[i], options);
    if (term > max_term) {
      scaled_sum = scaled_sum * std::exp(max_term - term) + 1.0;
      max_term = term;
    } else {
      scaled_sum += std::exp(term - max_term);
    }
  }
  if (max_term == kMinusInf) return kMinusInf;
  return max_term + std::log(scaled_sum);
}

HitTimeResult maximiseHittingLikelihood(const RacketPhaseTable& racket,
                                        const BallTrajectoryGaussian& ball,
                                        const HitTimeSearch& search,
                                        const HittingOptions& options) {
  const char* where = "maximiseHittingLikelihood";
  TTLAB_CHECK(search.t0_steps >= 1 && search.t0_max_s >= search.t0_min_s, where,
              "t0 grid [", search.t0_min_s, ", ", search.t0_max_s, "] with ", search.t0_steps,
              " steps is empty");
  TTLAB_CHECK(!search.durations_s.empty(), where, "no candidate durations");
  HitTimeResult best{search.t0_min_s, search.durations_s.front(), kMinusInf};
  for (double duration : search.durations_s) {
    TTLAB_CHECK(std::isfinite(duration) && duration > 0, where, "duration ", duration,
                " s, expected > 0");
    for (int i = 0; i < search.t0_steps; ++i) {
      const double t0 = search.t0_steps == 1
                            ? search.t0_min_s
                            : search.t0_min_s + (search.t0_max_s - search.t0_min_s) * i /
                                                    (search.t0_steps - 1);
      const double value = logHittingLikelihood(racket, ball, t0, duration, options);
      if (value > best.log_likelihood) best = {t0, duration, value};
    }
  }
  return best;
}

}  // namespace ttlab
