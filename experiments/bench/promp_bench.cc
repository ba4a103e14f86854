// Latency of the ProMP adaptation operators (thesis table 2.1): joint-space conditioning on an
// exact joint state (eqs. 2.9-2.10) and task-space conditioning by Laplace approximation
// (Algorithm 3) through the Barrett WAM kinematics, for D = 7 DoFs and KD in {35, ..., 350}
// (K = KD / 7 basis functions: experiments::syntheticStrikeProMP). Models are random but fixed
// (seeded); workspaces are sized once, so the timed loop allocates nothing.
//
// BM_LatentLogLikelihood/<n>/<alone>: the log marginal likelihood of observations under a
// Gaussian latent of dimension n (the ball ProMP's n = 66 is its launch-time search's unit of
// work), by the whole posterior (alone = 0: latentPosterior) or the marginal alone (alone = 1:
// latentLogMarginalLikelihood), so the two versions are compared in one run.
#include <benchmark/benchmark.h>

#include <random>

#include "core/gaussian.h"
#include "core/promp/promp.h"
#include "core/promp/promp_task_space.h"
#include "core/kinematics/wam_kinematics.h"
#include "experiments/lab/synthetic_promp.h"

namespace ttlab {
namespace {

constexpr int kDofs = 7;
using experiments::strikeKinematics;
using experiments::syntheticStrikeProMP;

void BM_ConditionJointSpace(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0)) / kDofs;
  const ProMP prior = syntheticStrikeProMP(k, 2020);
  ProMP out = prior;
  ConditionWorkspace ws(kDofs, k);
  Vector7d q;
  q << 0.35, 0.65, -0.15, 1.25, 0.35, -0.45, 0.05;
  for (auto _ : state) {
    prior.conditionJoint(0.0, Derivative::kPosition, 1.0, q, ws, out);
    benchmark::DoNotOptimize(out.weightCov().data());
    benchmark::ClobberMemory();
  }
}

void BM_ConditionTaskSpace(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0)) / kDofs;
  const ProMP prior = syntheticStrikeProMP(k, 2020);
  ProMP out = prior;
  TaskSpaceWorkspace ws(kDofs, k);
  const WamKinematics wam = strikeKinematics();
  const double z = 0.5;
  // A ball 8 cm from the mean racket position, known to 1 cm.
  const Eigen::Vector3d mu_x =
      taskSpaceDistribution(prior, wam, z).mean + Eigen::Vector3d(0.05, -0.05, 0.04);
  const Eigen::Matrix3d sigma_x = 1e-4 * Eigen::Matrix3d::Identity();
  int iterations = 0;
  for (auto _ : state) {
    iterations = conditionTaskSpace(prior, wam, z, mu_x, sigma_x, ws, out).iterations;
    benchmark::DoNotOptimize(out.weightCov().data());
    benchmark::ClobberMemory();
  }
  state.counters["gauss_newton_iterations"] = iterations;
}

void BM_LatentLogLikelihood(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::mt19937_64 rng(66);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto randomMatrix = [&](int rows, int cols) {
    Eigen::MatrixXd m(rows, cols);
    for (double& v : m.reshaped()) v = normal(rng);
    return m;
  };
  // A well-conditioned prior and the information of 3n scalar observations.
  const Eigen::MatrixXd a = randomMatrix(n, n);
  const Eigen::MatrixXd prior_cov = a * a.transpose() / n + Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd prior_sqrt = covarianceSquareRoot(prior_cov);
  const Eigen::VectorXd mu = randomMatrix(n, 1);
  const Eigen::MatrixXd h = randomMatrix(3 * n, n);
  LinearGaussianEvidence evidence;
  evidence.reset(n);
  evidence.information = h.transpose() * h;
  evidence.b = h.transpose() * randomMatrix(3 * n, 1);
  evidence.quad = 3.0 * n;
  evidence.num_obs = 3 * n;
  const bool alone = state.range(1) != 0;
  for (auto _ : state) {
    const double ll = alone ? latentLogMarginalLikelihood(mu, prior_sqrt, evidence)
                            : latentPosterior(mu, prior_sqrt, evidence).log_marginal_likelihood;
    benchmark::DoNotOptimize(ll);
  }
}

BENCHMARK(BM_ConditionJointSpace)->Arg(35)->Arg(70)->Arg(140)->Arg(210)->Arg(280)->Arg(350)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ConditionTaskSpace)->Arg(35)->Arg(70)->Arg(140)->Arg(210)->Arg(280)->Arg(350)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LatentLogLikelihood)->ArgsProduct({{66}, {0, 1}})->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ttlab

BENCHMARK_MAIN();
