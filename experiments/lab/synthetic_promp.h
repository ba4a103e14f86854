// Synthetic models and demonstrations shared by the ProMP experiment runners (experiments/runners/
// promp_*.cc) and the latency benchmark (experiments/bench/promp_bench.cc), so that the benchmark
// times the problem the runners check.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "core/promp/promp.h"
#include "core/promp/promp_learning.h"
#include "core/kinematics/wam_kinematics.h"

namespace ttlab::experiments {

// A dense random symmetric positive definite n x n matrix (A A^T / n + 0.5 I, A standard normal).
Eigen::MatrixXd randomSpd(int n, std::mt19937_64& rng);

// A 7-DoF WAM striking-movement ProMP with K basis functions per DoF (K - 2 RBFs of width 1/K
// plus z^0, z^1; K = 5 is the thesis's 3 RBFs + linear): the mean stays near a forehand hitting
// pose, Sigma_w is a dense random SPD matrix (joints correlated) scaled so the joint spread at
// mid-movement is spread_rad per joint, Sigma_y = (1e-3 rad)^2 I (the thesis's sensor noise).
// Deterministic in (k, seed). Requires k >= 3.
ProMP syntheticStrikeProMP(int k, std::uint64_t seed, double spread_rad = 0.15);

// `count` demonstrations sampled from `p` (with its observation noise): durations U(0.4, 0.6) s
// (thesis figure 2.3), sample counts U(min_samples, max_samples) at a uniform rate.
std::vector<Demonstration> sampleDemonstrations(const ProMP& p, int count, int min_samples,
                                                int max_samples, std::mt19937_64& rng);

// The WAM with a racket centre 0.3 m beyond the tool plate along its z axis.
WamKinematics strikeKinematics();

}  // namespace ttlab::experiments
