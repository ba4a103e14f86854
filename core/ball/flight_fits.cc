#include "core/ball/flight_fits.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "core/order_statistics.h"

namespace ttlab {
namespace {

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

// Calls visit(v, a) with the velocity (at the middle) and the acceleration of the least-squares
// parabola of each consecutive 30-step block of the training flights that has >= 20 valid
// points, every residual < kFlightFitOutlier_m (so bounces and outliers are left out).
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
      if (t.size() < 20 || !fitParabola(t, p, kFlightFitOutlier_m, &C)) continue;
      visit(Eigen::Vector3d(C.row(1).transpose()), Eigen::Vector3d(2 * C.row(2).transpose()));
    }
  }
}

}  // namespace

Eigen::Vector3d medianFlightAcceleration(std::span<const SampledTrajectory> data) {
  std::vector<double> a[3];
  forEachParabolaBlock(data, [&](const Eigen::Vector3d&, const Eigen::Vector3d& acc) {
    for (int d = 0; d < 3; ++d) a[d].push_back(acc[d]);
  });
  if (a[0].empty()) return Eigen::Vector3d::Zero();
  return {median(a[0]), median(a[1]), median(a[2])};
}

// The misfit cut: a 30-frame parabola across a bounce can stay within the blocks'
// 10 cm and its acceleration is then far off (these moved plain least squares from g = -9.6 to
// -6.2 m/s^2 on the simulated flights).
DragFlightModel fitDragFlightModel(std::span<const SampledTrajectory> data, const char* where) {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> blocks;
  forEachParabolaBlock(data, [&](const Eigen::Vector3d& v, const Eigen::Vector3d& a) {
    blocks.emplace_back(v, a);
  });
  TTLAB_CHECK(blocks.size() >= 2, where, "baseline_drag: ", blocks.size(),
              " 30-frame stretches of flight without bounce or outlier in the training data, "
              "expected at least 2");
  DragFlightModel m;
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
    max_misfit = 3.0 * median(misfit);
  }
  return m;
}

// A bounce is the first local minimum of z (over +-8
// steps) with >= 12 valid points in each of the 25-step windows 2 steps either side whose
// trajectories under the acceleration `accel_mps2` fit within 5 cm and descend / rise
// at > 0.5 m/s at the contact, taken where the two sides' z meet. A ratio on x or y needs
// > 0.5 m/s of approach speed along it (else it is 1 if no flight gives one).
BouncePlaneModel medianBounce(std::span<const SampledTrajectory> data,
                              const Eigen::Vector3d& accel_mps2, const char* where) {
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
  BouncePlaneModel m;
  TTLAB_CHECK(!plane.empty(), where,
              "baseline_bounce: no bounce found in the training flights (expected a local minimum "
              "of z with a parabola descending into it and one rising out of it)");
  m.plane_z_m = median(plane);
  for (int d = 0; d < 3; ++d) m.restitution[d] = ratio[d].empty() ? 1.0 : median(ratio[d]);
  return m;
}

}  // namespace ttlab
