#include "vision/consensus.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "core/check.h"

// The v4d helpers are internal; their ABI across -mavx builds does not matter.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace ttlab::vision {
namespace {

// Four lanes of doubles: AVX on machines that have it (target_clones), two SSE2 halves otherwise.
typedef double v4d __attribute__((vector_size(32)));
typedef long long v4l __attribute__((vector_size(32)));

constexpr int kSoaArrays = 14;  // P00..P23 row-major, u, v

inline v4d load4(const double* p) {
  v4d v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}

struct Score {
  int count = 0;
  double err2_sum = 0.0;
};

// Support of candidate (x, y, z) over `n` observations (arrays padded to n_padded with zero P,
// whose w = 0 makes the error NaN, so padding never counts). Stops as soon as the candidate
// cannot reach `best_count`.
__attribute__((target_clones("avx2", "default"))) Score scoreCandidate(
    const double* soa, int stride, int n, int n_padded, double x, double y, double z,
    double eps2, bool require_in_front, int best_count) {
  const v4d vx = {x, x, x, x};
  const v4d vy = {y, y, y, y};
  const v4d vz = {z, z, z, z};
  const v4d veps2 = {eps2, eps2, eps2, eps2};
  const v4d zero = {0.0, 0.0, 0.0, 0.0};
  v4l count = {0, 0, 0, 0};
  v4d err = zero;
  for (int i = 0; i < n_padded; i += 4) {
    const double* p = soa + i;
    const v4d a = load4(p) * vx + load4(p + stride) * vy + load4(p + 2 * stride) * vz +
                  load4(p + 3 * stride);
    const v4d b = load4(p + 4 * stride) * vx + load4(p + 5 * stride) * vy +
                  load4(p + 6 * stride) * vz + load4(p + 7 * stride);
    const v4d w = load4(p + 8 * stride) * vx + load4(p + 9 * stride) * vy +
                  load4(p + 10 * stride) * vz + load4(p + 11 * stride);
    const v4d du = a / w - load4(p + 12 * stride);
    const v4d dv = b / w - load4(p + 13 * stride);
    const v4d e2 = du * du + dv * dv;
    v4l in = e2 < veps2;  // lanes are -1 (true) or 0; NaN compares false
    if (require_in_front) in &= (w > zero);
    count -= in;
    err += (v4d)((v4l)e2 & in);
    const int remaining = n - (i + 4);
    if (remaining > 0 && count[0] + count[1] + count[2] + count[3] + remaining < best_count) {
      break;
    }
  }
  return {static_cast<int>(count[0] + count[1] + count[2] + count[3]),
          err[0] + err[1] + err[2] + err[3]};
}

}  // namespace

ConsensusMethod parseConsensusMethod(const std::string& name) {
  if (name == "alg7") return ConsensusMethod::kAlg7;
  if (name == "robust") return ConsensusMethod::kRobust;
  throw std::invalid_argument("parseConsensusMethod: method is \"" + name +
                              "\", expected alg7 or robust");
}

const char* consensusMethodName(ConsensusMethod method) {
  return method == ConsensusMethod::kAlg7 ? "alg7" : "robust";
}

ConsensusModel::ConsensusModel(const CameraRig& rig) {
  P_.reserve(rig.cameras.size());
  for (const Camera& cam : rig.cameras) P_.push_back(cam.P());
}

ConsensusWorkspace::ConsensusWorkspace(int max_observations) { reserve(max_observations); }

void ConsensusWorkspace::reserve(int max_observations) {
  TTLAB_CHECK(max_observations >= 0, "ConsensusWorkspace::reserve", "max_observations is ",
              max_observations, ", expected >= 0");
  if (max_observations <= capacity_ && capacity_ > 0) return;
  capacity_ = max_observations;
  stride_ = (capacity_ + 3) / 4 * 4 + 4;
  soa_.assign(static_cast<std::size_t>(kSoaArrays) * stride_, 0.0);
  rows_.resize(capacity_);
  P_fit_.resize(capacity_);
  uv_fit_.resize(capacity_);
  support_.reserve(capacity_);
}

// Algorithm 7's core, and the one function left over 80 lines on purpose: it reads against the
// thesis's listing line by line (pair proposals, support, refit, the robust checks between them),
// and its hot loops share the workspace's arrays, which helpers would have to pass around.
void consensusTriangulate(const ConsensusModel& model, std::span<const Observation> observations,
                          const ConsensusOptions& options, ConsensusWorkspace* ws,
                          ConsensusResult* result) {
  TTLAB_CHECK(ws != nullptr && result != nullptr, "consensusTriangulate",
              "workspace and result must not be null");
  TTLAB_CHECK(std::isfinite(options.epsilon_px) && options.epsilon_px > 0.0,
              "consensusTriangulate", "epsilon_px is ", options.epsilon_px, ", expected > 0");
  const int n = static_cast<int>(observations.size());
  for (int i = 0; i < n; ++i) {
    const Observation& o = observations[i];
    TTLAB_CHECK(o.camera >= 0 && o.camera < model.cameraCount(), "consensusTriangulate",
                "observation ", i, " names camera ", o.camera, ", expected 0..",
                model.cameraCount() - 1);
    TTLAB_CHECK(std::isfinite(o.u_px) && std::isfinite(o.v_px), "consensusTriangulate",
                "observation ", i, " has a non-finite pixel (", o.u_px, ", ", o.v_px, ")");
  }
  result->found = false;
  result->p_W.setConstant(std::numeric_limits<double>::quiet_NaN());
  result->support = 0;
  result->reproj_px = std::numeric_limits<double>::quiet_NaN();
  result->inliers.clear();
  if (n < 2) return;
  if (n > ws->capacity_) ws->reserve(n);
  // The support set moves between these two buffers; with full capacity neither reallocates.
  if (static_cast<int>(result->inliers.capacity()) < ws->capacity_) {
    result->inliers.reserve(ws->capacity_);
  }
  if (static_cast<int>(ws->support_.capacity()) < ws->capacity_) {
    ws->support_.reserve(ws->capacity_);
  }

  const bool robust = options.method == ConsensusMethod::kRobust;
  const bool cheirality = robust && options.cheirality;
  const bool gate = robust && options.workspace_gate;
  const bool reverify = robust && options.reverify;
  const double eps2 = options.epsilon_px * options.epsilon_px;
  const int stride = ws->stride_;
  const int n_padded = (n + 3) / 4 * 4;
  double* soa = ws->soa_.data();
  for (int i = 0; i < n_padded; ++i) {
    for (int k = 0; k < kSoaArrays; ++k) soa[k * stride + i] = 0.0;
  }
  for (int i = 0; i < n; ++i) {
    const Observation& o = observations[i];
    const Matrix34d& P = model.P(o.camera);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) soa[(4 * r + c) * stride + i] = P(r, c);
    }
    soa[12 * stride + i] = o.u_px;
    soa[13 * stride + i] = o.v_px;
    Eigen::Matrix<double, 2, 4>& rows = ws->rows_[i];
    rows.row(0) = o.u_px * P.row(2) - P.row(0);
    rows.row(1) = o.v_px * P.row(2) - P.row(1);
    for (int r = 0; r < 2; ++r) {
      const double norm = rows.row(r).norm();
      if (norm > 0.0) rows.row(r) /= norm;
    }
  }

  auto inFront = [&](int i, const Eigen::Vector3d& p) {
    const Matrix34d& P = model.P(observations[i].camera);
    return P.row(2).head<3>().dot(p) + P(2, 3) > 0.0;
  };

  // Lines 1-17 of Algorithm 7: every pair proposes; keep the best-supported candidate.
  int best_count = 0;
  double best_err2 = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  for (int i = 0; i + 1 < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (observations[i].camera == observations[j].camera) continue;
      // Two-view linear triangulation: least squares on the 4 normalised DLT rows with X_4 = 1.
      Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
      Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
      for (const Eigen::Matrix<double, 2, 4>* rows : {&ws->rows_[i], &ws->rows_[j]}) {
        for (int r = 0; r < 2; ++r) {
          const Eigen::Vector3d a = rows->row(r).head<3>().transpose();
          N.noalias() += a * a.transpose();
          rhs -= a * (*rows)(r, 3);
        }
      }
      const Eigen::LDLT<Eigen::Matrix3d> ldlt(N);
      const Eigen::Vector3d d = ldlt.vectorD();
      // Parallel or identical rays: no unique intersection, no candidate.
      if (ldlt.info() != Eigen::Success || !(d.minCoeff() > 1e-12 * d.maxCoeff())) continue;
      const Eigen::Vector3d cand = ldlt.solve(rhs);
      if (!cand.allFinite()) continue;
      if (cheirality && !(inFront(i, cand) && inFront(j, cand))) continue;
      if (gate && !options.workspace_W.contains(cand)) continue;
      const Score s = scoreCandidate(soa, stride, n, n_padded, cand.x(), cand.y(), cand.z(), eps2,
                                     cheirality, best_count);
      if (s.count > best_count || (s.count == best_count && s.err2_sum < best_err2)) {
        best_count = s.count;
        best_err2 = s.err2_sum;
        best = cand;
      }
    }
  }
  if (best_count < 2) return;

  // The support set of a point: cameras with error < epsilon (and, robust, in front).
  auto supportOf = [&](const Eigen::Vector3d& p, std::vector<int>* out) {
    out->clear();
    for (int i = 0; i < n; ++i) {
      const Matrix34d& P = model.P(observations[i].camera);
      const Eigen::Vector3d h = P.leftCols<3>() * p + P.col(3);
      if (cheirality && !(h.z() > 0.0)) continue;
      const double e2 = (h.head<2>() / h.z() - Eigen::Vector2d(observations[i].u_px,
                                                                observations[i].v_px))
                            .squaredNorm();
      if (e2 < eps2) out->push_back(i);
    }
  };
  auto fit = [&](const std::vector<int>& set) -> std::optional<Eigen::Vector3d> {
    const int m = static_cast<int>(set.size());
    for (int k = 0; k < m; ++k) {
      const Observation& o = observations[set[k]];
      ws->P_fit_[k] = model.P(o.camera);
      ws->uv_fit_[k] = Eigen::Vector2d(o.u_px, o.v_px);
    }
    return triangulate(std::span<const Matrix34d>(ws->P_fit_.data(), m),
                       std::span<const Eigen::Vector2d>(ws->uv_fit_.data(), m));
  };

  std::vector<int>& support = result->inliers;
  supportOf(best, &support);
  if (support.size() < 2) return;
  std::optional<Eigen::Vector3d> p = fit(support);
  if (!p) return;
  if (reverify) {
    std::vector<int>& next = ws->support_;
    for (int round = 0; round < 3; ++round) {
      supportOf(*p, &next);
      if (next == support) break;
      if (next.size() < 2) return;
      support.swap(next);
      p = fit(support);
      if (!p) return;
    }
  }
  if (gate && !options.workspace_W.contains(*p)) return;
  const int m = static_cast<int>(support.size());
  if (m < 2) return;
  result->found = true;
  result->p_W = *p;
  result->support = m;
  result->reproj_px = reprojectionRms(std::span<const Matrix34d>(ws->P_fit_.data(), m),
                                      std::span<const Eigen::Vector2d>(ws->uv_fit_.data(), m), *p);
}

}  // namespace ttlab::vision
