// Likelihood of hitting the ball with a ProMP striking movement (thesis section 2.3.5,
// eqs. 2.14-2.16), the start time that maximises it, and the likelihood threshold used as the
// safety check.
//
// The ball x_b(t) ~ N(mu_b(t), Sigma_b(t)) (e.g. from a ball model) and the racket
// x_r(t) ~ N(mu_r(z), Sigma_r(z)) (eq. 2.11 at phase z = (t - t0) / T) are independent, so the
// density of hitting, p(x_b - x_r = 0) (eq. 2.15), is N(mu_b | mu_r, Sigma_b + Sigma_r) in closed
// form. Eq. 2.16 marginalises the hitting time with a prior p_h over t in [t0, t0 + T]; written in
// the phase, dt p_h(t) = dz p_h(z), so
//   H(t0, T) = int_0^1 p(x_b(t0 + z T) = x_r(z)) p_h(z) dz,
// with p_h uniform on [0, 1] or N(z | 0.5, 0.1) (not renormalised to [0, 1], as in the thesis).
// The integral is a trapezoid rule on a fixed phase grid at which the racket distribution is
// precomputed once per ProMP. The ball distribution is linearly interpolated between its time
// samples; outside its time span the ball is unknown and contributes nothing. All results are
// logs (the densities underflow). Positions in metres, world frame W; times in seconds.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/kinematics/forward_kinematics.h"
#include "core/promp/promp.h"
#include "core/promp/promp_task_space.h"

namespace ttlab {

enum class HitTimePrior { kUniform, kGaussian };

struct HittingOptions {
  HitTimePrior prior = HitTimePrior::kGaussian;
  double prior_mean_z = 0.5;  // thesis section 2.3.5
  double prior_sd_z = 0.1;
};

// Ball position distributions at strictly increasing times.
struct BallTrajectoryGaussian {
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> mean_W;
  std::vector<Eigen::Matrix3d> cov_W;
};

// Racket distribution (eq. 2.11) on the uniform phase grid z_i = i / (n - 1).
struct RacketPhaseTable {
  std::vector<double> z;
  std::vector<TaskSpaceGaussian> racket;
};
RacketPhaseTable racketPhaseTable(const ProMP& promp, const ForwardKinematics& fk,
                                  int phase_samples = 101);

// log N(mu_b | mu_r, Sigma_b + Sigma_r): log density of ball and racket coinciding (eq. 2.15).
double logHitDensity(const TaskSpaceGaussian& ball, const TaskSpaceGaussian& racket);

// log H(t0, T) of eq. 2.16; -infinity if the ball is unknown over the whole movement.
double logHittingLikelihood(const RacketPhaseTable& racket, const BallTrajectoryGaussian& ball,
                            double t0_s, double duration_s, const HittingOptions& options = {});

struct HitTimeSearch {
  double t0_min_s = 0.0;
  double t0_max_s = 1.0;
  int t0_steps = 101;                 // grid points in [t0_min_s, t0_max_s]
  std::vector<double> durations_s;    // candidate durations T (at least one)
};

struct HitTimeResult {
  double t0_s = 0.0;
  double duration_s = 0.0;
  double log_likelihood = 0.0;  // log H at the maximiser
};

// Grid maximisation of log H over t0 (and T among the candidates).
HitTimeResult maximiseHittingLikelihood(const RacketPhaseTable& racket,
                                        const BallTrajectoryGaussian& ball,
                                        const HitTimeSearch& search,
                                        const HittingOptions& options = {});

// The safety check of section 2.3.5: execute only if log H reaches the threshold.
inline bool hittingIsSafe(double log_likelihood, double log_threshold) {
  return log_likelihood >= log_threshold;
}

}  // namespace ttlab
