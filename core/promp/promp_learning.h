// Learning a ProMP from demonstrations (thesis section 2.2, Algorithms 1 and 2, eqs. 2.4-2.8).
//
// Methods:
//   kMap          Algorithm 1: EM with the Normal-Inverse-Wishart prior, k0 = 0, v0 = KD + 1 and
//                 S0 = (v0 + KD + 1) blockdiag(Sigma_w*) from the current MLE (eq. 2.4), so
//                 Sigma_w = (N0 blockdiag(Sigma_w*) + N Sigma_w*) / (N + N0), N0 = v0 + KD + 1.
//   kMle          the same EM without the prior.
//   kMleBlockDiag MLE with Sigma_w constrained block-diagonal (DoFs independent).
//   kEmDirac      Algorithm 2: the E-step's Gaussian replaced by a point mass at its mean (2.8);
//                 same prior as kMap.
//   kLsm          eqs. 2.5-2.7: ridge least squares per demonstration, then empirical moments.
// EM starts from line 3 (mu_w = 0, Sigma_w = I, Sigma_y = I). Sigma_y is a full D x D matrix.
// Demonstrations may have different lengths and durations, and missing samples (NaN entries);
// the E-step handles missing entries exactly (each row's observed sub-vector), so the cost stays
// linear in the number of samples. The exact marginal log-likelihood log p(Y | theta) (w
// integrated out) is reported for the initial parameters and after every iteration.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/promp/basis_functions.h"
#include "core/promp/promp.h"

namespace ttlab {

enum class LearningMethod { kMap, kMle, kMleBlockDiag, kEmDirac, kLsm };

// "map", "mle", "mle-blockdiag", "em-dirac", "lsm"; parse throws std::invalid_argument naming
// the value and the choices.
LearningMethod parseLearningMethod(const std::string& name);
std::string learningMethodName(LearningMethod method);

// One demonstration: times t_s (T, seconds, non-decreasing, t_last > t_first) and values y
// (T x D), NaN = missing. Its phase is z = (t - t_first) / (t_last - t_first).
struct Demonstration {
  Eigen::VectorXd t_s;
  Eigen::MatrixXd y;
};

// A demonstration whose phases the caller chose (e.g. ball flights sharing one time scale).
struct PhasedDemonstration {
  Eigen::VectorXd z;
  Eigen::MatrixXd y;
};

struct LearningOptions {
  LearningMethod method = LearningMethod::kMap;
  int iterations = 0;         // > 0: run exactly this many EM iterations
  double tolerance = 1e-4;    // iterations == 0: stop once |delta log-likelihood| < tolerance (nats)
  int max_iterations = 1000;  // cap for the tolerance mode
  double lsm_ridge = 1e-6;    // lambda of eq. 2.5
};

struct LearningReport {
  // [0]: log p(Y | initial parameters); [i]: after EM iteration i. kLsm: one entry, the final.
  std::vector<double> log_likelihood;
  int iterations = 0;
  bool converged = false;  // tolerance reached (tolerance mode only)
  int num_demos = 0;
  long num_samples = 0;          // rows with at least one observed entry
  double mean_duration_s = 0.0;  // mean t_last - t_first (0 for phased input)
};

// Phase of a demonstration; throws std::invalid_argument for < 2 samples, non-finite or
// decreasing times, or zero duration.
Eigen::VectorXd demonstrationPhase(const Eigen::Ref<const Eigen::VectorXd>& t_s);

ProMP learnProMP(const BasisFunctions& basis, const std::vector<Demonstration>& demos,
                 const LearningOptions& options = {}, LearningReport* report = nullptr);
ProMP learnProMP(const BasisFunctions& basis, const std::vector<PhasedDemonstration>& demos,
                 const LearningOptions& options = {}, LearningReport* report = nullptr);

// Zeroes the off-diagonal K x K blocks of a KD x KD matrix (blockdiag in eq. 2.4).
Eigen::MatrixXd blockDiagonal(const Eigen::Ref<const Eigen::MatrixXd>& m, int block_size);

}  // namespace ttlab
