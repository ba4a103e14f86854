#include "core/forecast/physics_forecaster.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "core/check.h"

namespace ttlab {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

BallState toState(const Vector6d& x) {
  BallState s;
  s.p_W = x.head<3>();
  s.v_W = x.tail<3>();
  return s;
}

// An estimate just past an impact (centre below the table plane, over the table, moving down)
// would fall through the table, since the simulator detects contacts only when they start in
// flight: bounce it at once.
BallState resolvePenetration(const NoSpinFlightModel& m, BallState s) {
  const double gap = s.p_W.z() - m.ball.radius_m - m.table.height_m;
  if (gap < 0.0 && gap > -0.05 && s.v_W.z() < 0.0 && m.table.onTable(s.p_W.x(), s.p_W.y())) {
    s = bounce(m.ball, m.table_surface, s, Eigen::Vector3d::UnitZ()).state;
  }
  return s;
}

FlightOptions flightOptions(const NoSpinFlightModel& m, double duration_s, double sample_dt_s) {
  FlightOptions o;
  o.duration_s = duration_s;
  o.sample_dt_s = sample_dt_s;
  o.max_integration_dt_s = m.max_integration_dt_s;
  o.collide_net = true;
  o.stop_at_floor = false;
  return o;
}

// Cholesky factor of a covariance, with a tiny jitter if it is only semi-definite.
Matrix6d choleskyFactor(const Matrix6d& cov) {
  Eigen::LLT<Matrix6d> llt(cov);
  if (llt.info() == Eigen::Success) return llt.matrixL();
  llt.compute(cov + 1e-12 * Matrix6d::Identity());
  TTLAB_CHECK(llt.info() == Eigen::Success, "propagateStateForecast",
              "state covariance is not positive semi-definite");
  return llt.matrixL();
}

// Index (into `valid`) of the last table bounce: a local minimum of z over +-3 frames, near the
// table, with z rising by >= 5 mm on both sides. -1 if none.
int lastBounce(const NoSpinFlightModel& m, std::span<const BallObservation> obs,
               const std::vector<int>& valid) {
  const double z_table = m.table.height_m + m.ball.radius_m;
  const int n = static_cast<int>(valid.size());
  for (int i = n - 4; i >= 3; --i) {
    const double z = obs[valid[i]].p_WBall_m.z();
    if (z > z_table + 0.05) continue;
    bool minimum = true;
    for (int j = i - 3; j <= i + 3 && minimum; ++j) {
      if (j != i && obs[valid[j]].p_WBall_m.z() < z) minimum = false;
    }
    if (minimum && obs[valid[i - 3]].p_WBall_m.z() > z + 0.005 &&
        obs[valid[i + 3]].p_WBall_m.z() > z + 0.005) {
      return i;
    }
  }
  return -1;
}

}  // namespace

Vector6d NoSpinFlightModel::propagate(const Vector6d& x, double dt_s) const {
  if (dt_s <= 0.0) return x;
  const Flight f = simulateBallFlight(ball, table, table_surface, resolvePenetration(*this, toState(x)),
                                      flightOptions(*this, dt_s, dt_s));
  const BallState& s = f.samples.back().state;
  Vector6d out;
  out << s.p_W, s.v_W;
  // Came to rest before dt_s: the ball lies on the table.
  if (f.samples.size() < 2) out.tail<3>().setZero();
  return out;
}

void NoSpinFlightModel::positionsAt(const Vector6d& x, double first_offset_s, double step_s,
                                    int steps, std::vector<Eigen::Vector3d>* out) const {
  out->resize(steps);
  if (steps == 0) return;
  const Vector6d x0 = propagate(x, first_offset_s);
  if (steps == 1) {
    (*out)[0] = x0.head<3>();
    return;
  }
  const Flight f = simulateBallFlight(ball, table, table_surface, resolvePenetration(*this, toState(x0)),
                                      flightOptions(*this, (steps - 1) * step_s, step_s));
  for (int k = 0; k < steps; ++k) {
    const std::size_t i = std::min<std::size_t>(k, f.samples.size() - 1);
    (*out)[k] = f.samples[i].state.p_W;
  }
}

namespace {

// The newest fit_points valid observations on one side of the last bounce (indices into obs).
std::vector<int> fitWindow(const NoSpinFlightModel& model, std::span<const BallObservation> obs,
                           const StateFitOptions& o, int min_points) {
  const char* where = "fitBallState";
  std::vector<int> valid;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (obs[i].valid()) valid.push_back(static_cast<int>(i));
  }
  TTLAB_CHECK(static_cast<int>(valid.size()) >= min_points, where, "got ", valid.size(),
              " valid observations, expected at least ", min_points);
  const int bounce = lastBounce(model, obs, valid);
  int begin = 0, end = static_cast<int>(valid.size());
  if (bounce >= 0) {
    const int after = end - (bounce + 1);
    if (after >= std::max(min_points, std::min(o.fit_points, 10)) || after >= bounce) {
      begin = bounce + 1;
    } else {
      end = bounce;
    }
  }
  begin = std::max(begin, end - o.fit_points);
  std::vector<int> window(valid.begin() + begin, valid.begin() + end);
  TTLAB_CHECK(static_cast<int>(window.size()) >= min_points, where, "only ", window.size(),
              " valid observations on one side of the bounce, expected at least ", min_points);
  return window;
}

// Polynomial least squares in tau = t - t_ref over the window, the worst point dropped while it
// is more than outlier_sigma noise_std_m off (down to min_points points).
struct PolynomialFit {
  Eigen::MatrixXd coeffs;      // (degree + 1) x 3
  Eigen::MatrixXd normal_inv;  // (A^T A)^-1, for the state's covariance
  std::vector<char> keep;      // per window entry
  int used = 0;
  int dropped = 0;
};

PolynomialFit fitPolynomial(std::span<const BallObservation> obs, const std::vector<int>& window,
                            double t_ref, const StateFitOptions& o, int min_points) {
  const int d = o.poly_degree;
  PolynomialFit fit;
  fit.keep.assign(window.size(), 1);
  fit.used = static_cast<int>(window.size());
  while (true) {
    Eigen::MatrixXd A(fit.used, d + 1);
    Eigen::MatrixXd Y(fit.used, 3);
    for (std::size_t i = 0, r = 0; i < window.size(); ++i) {
      if (!fit.keep[i]) continue;
      const double tau = obs[window[i]].t_s - t_ref;
      double pw = 1.0;
      for (int j = 0; j <= d; ++j, pw *= tau) A(r, j) = pw;
      Y.row(r) = obs[window[i]].p_WBall_m.transpose();
      ++r;
    }
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(A.transpose() * A);
    TTLAB_CHECK(ldlt.info() == Eigen::Success && ldlt.isPositive(), "fitBallState",
                "observation times do not determine a degree-", d, " polynomial");
    fit.coeffs = ldlt.solve(A.transpose() * Y);
    fit.normal_inv = ldlt.solve(Eigen::MatrixXd::Identity(d + 1, d + 1));
    int worst = -1;
    double worst_err = o.outlier_sigma * o.noise_std_m;
    for (std::size_t i = 0; i < window.size(); ++i) {
      if (!fit.keep[i]) continue;
      const double tau = obs[window[i]].t_s - t_ref;
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      double pw = 1.0;
      for (int j = 0; j <= d; ++j, pw *= tau) p += pw * fit.coeffs.row(j).transpose();
      const double err = (p - obs[window[i]].p_WBall_m).norm();
      if (err > worst_err) {
        worst_err = err;
        worst = static_cast<int>(i);
      }
    }
    if (worst < 0 || fit.used <= min_points) break;
    fit.keep[worst] = 0;
    --fit.used;
    ++fit.dropped;
  }
  return fit;
}

// The kept observations' frames on one grid of `step` seconds from t_ref (one simulation call
// samples them all); step = 0 if they are not on one.
struct FrameGrid {
  double step = 0.0;
  std::vector<int> frame;
};

FrameGrid frameGrid(std::span<const BallObservation> obs, const std::vector<int>& kept,
                    double t_ref) {
  FrameGrid g;
  for (std::size_t i = 1; i < kept.size(); ++i) {
    const double gap = obs[kept[i]].t_s - obs[kept[i - 1]].t_s;
    if (gap > 1e-9 && (g.step == 0.0 || gap < g.step)) g.step = gap;
  }
  g.frame.resize(kept.size());
  bool on_grid = g.step > 0.0;
  for (std::size_t i = 0; i < kept.size() && on_grid; ++i) {
    const double f = (obs[kept[i]].t_s - t_ref) / g.step;
    g.frame[i] = static_cast<int>(std::lround(f));
    on_grid = std::abs(f - g.frame[i]) < 1e-3;
  }
  if (!on_grid) g.step = 0.0;
  return g;
}

// Gauss-Newton on the flight model from fit->x (central-difference Jacobian); updates fit->x
// and fit->cov.
void refineWithPhysics(const NoSpinFlightModel& model, std::span<const BallObservation> obs,
                       const std::vector<int>& kept, const FrameGrid& g, const StateFitOptions& o,
                       BallStateFit* fit) {
  const double var = o.noise_std_m * o.noise_std_m;
  const int m = static_cast<int>(kept.size());
  const int frames = g.frame.back() + 1;
  std::vector<Eigen::Vector3d> p, pp, pm;
  Eigen::MatrixXd J(3 * m, 6);
  Eigen::VectorXd r(3 * m);
  Matrix6d JtJ = Matrix6d::Identity();
  for (int it = 0; it < o.gauss_newton_iterations; ++it) {
    model.positionsAt(fit->x, 0.0, g.step, frames, &p);
    for (int i = 0; i < m; ++i) r.segment<3>(3 * i) = obs[kept[i]].p_WBall_m - p[g.frame[i]];
    for (int j = 0; j < 6; ++j) {
      // Central differences: 1 um / 1 um/s keeps truncation and round-off both below 1e-9.
      const double h = 1e-6;
      Vector6d xp = fit->x, xm = fit->x;
      xp[j] += h;
      xm[j] -= h;
      model.positionsAt(xp, 0.0, g.step, frames, &pp);
      model.positionsAt(xm, 0.0, g.step, frames, &pm);
      for (int i = 0; i < m; ++i) {
        J.block<3, 1>(3 * i, j) = (pp[g.frame[i]] - pm[g.frame[i]]) / (2 * h);
      }
    }
    JtJ = J.transpose() * J;
    const Eigen::LDLT<Matrix6d> ldlt(JtJ);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) break;
    const Vector6d delta = ldlt.solve(J.transpose() * r);
    fit->x += delta;
    fit->cov = var * ldlt.solve(Matrix6d::Identity());
    if (delta.norm() < 1e-12) break;
  }
  fit->cov = 0.5 * (fit->cov + fit->cov.transpose());
}

// RMS distance of the kept observations from the flight of state x at t_ref.
double residualRms(const NoSpinFlightModel& model, std::span<const BallObservation> obs,
                   const std::vector<int>& kept, const FrameGrid& g, double t_ref,
                   const Vector6d& x) {
  const bool on_grid = g.step > 0.0;
  std::vector<Eigen::Vector3d> p;
  if (on_grid) model.positionsAt(x, 0.0, g.step, g.frame.back() + 1, &p);
  double sum = 0;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const Eigen::Vector3d pred =
        on_grid ? p[g.frame[i]] : model.propagate(x, obs[kept[i]].t_s - t_ref).head<3>();
    sum += (pred - obs[kept[i]].p_WBall_m).squaredNorm();
  }
  return std::sqrt(sum / kept.size());
}

}  // namespace

BallStateFit fitBallState(const NoSpinFlightModel& model, std::span<const BallObservation> obs,
                          const StateFitOptions& o) {
  const char* where = "fitBallState";
  TTLAB_CHECK(o.poly_degree >= 1 && o.poly_degree <= 5, where, "poly_degree = ", o.poly_degree,
              ", expected 1..5");
  TTLAB_CHECK(o.noise_std_m > 0, where, "noise_std_m = ", o.noise_std_m, ", expected > 0");
  const int min_points = o.poly_degree + 2;
  TTLAB_CHECK(o.fit_points >= min_points, where, "fit_points = ", o.fit_points,
              ", expected >= poly_degree + 2 = ", min_points);
  const std::vector<int> window = fitWindow(model, obs, o, min_points);
  const double t_ref = obs[window.front()].t_s;
  const PolynomialFit poly = fitPolynomial(obs, window, t_ref, o, min_points);

  BallStateFit fit;
  fit.t_s = t_ref;
  fit.used = poly.used;
  fit.dropped = poly.dropped;
  fit.x << poly.coeffs.row(0).transpose(), poly.coeffs.row(1).transpose();
  fit.cov.setZero();
  const double var = o.noise_std_m * o.noise_std_m;
  for (int a = 0; a < 3; ++a) {
    fit.cov(a, a) = var * poly.normal_inv(0, 0);
    fit.cov(a, a + 3) = fit.cov(a + 3, a) = var * poly.normal_inv(0, 1);
    fit.cov(a + 3, a + 3) = var * poly.normal_inv(1, 1);
  }
  std::vector<int> kept;
  for (std::size_t i = 0; i < window.size(); ++i) {
    if (poly.keep[i]) kept.push_back(window[i]);
  }
  // Gauss-Newton on the flight model needs the kept observations on one frame grid; otherwise
  // the polynomial state stands.
  const FrameGrid grid = frameGrid(obs, kept, t_ref);
  if (o.refine_with_physics && grid.step > 0.0) refineWithPhysics(model, obs, kept, grid, o, &fit);
  fit.rms_residual_m = residualRms(model, obs, kept, grid, t_ref, fit.x);
  return fit;
}

BallForecast propagateStateForecast(const NoSpinFlightModel& model, double t_state_s,
                                    const Vector6d& x, const Matrix6d& cov,
                                    const ForecastGrid& grid, int num_samples,
                                    std::mt19937_64& rng) {
  const char* where = "propagateStateForecast";
  TTLAB_CHECK(grid.num_steps >= 0 && grid.dt_s > 0, where, "grid needs num_steps >= 0 and dt > 0");
  TTLAB_CHECK(grid.t0_s >= t_state_s - 1e-9, where, "grid starts at ", grid.t0_s,
              " s, before the state's time ", t_state_s, " s");
  TTLAB_CHECK(num_samples >= 0, where, "num_samples = ", num_samples, ", expected >= 0");
  const double offset = std::max(0.0, grid.t0_s - t_state_s);
  const int n = grid.num_steps;
  BallForecast f;
  f.t_s.resize(n);
  for (int k = 0; k < n; ++k) f.t_s[k] = grid.time(k);
  model.positionsAt(x, offset, grid.dt_s, n, &f.mean_WBall_m);
  f.cov_WBall_m2.assign(n, Eigen::Matrix3d::Zero());
  const Matrix6d L = choleskyFactor(cov);
  std::vector<Eigen::Vector3d> plus, minus;
  for (int i = 0; i < 6; ++i) {
    model.positionsAt(x + L.col(i), offset, grid.dt_s, n, &plus);
    model.positionsAt(x - L.col(i), offset, grid.dt_s, n, &minus);
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d d = 0.5 * (plus[k] - minus[k]);
      f.cov_WBall_m2[k].noalias() += d * d.transpose();
    }
  }
  std::normal_distribution<double> normal(0.0, 1.0);
  f.samples_WBall_m.resize(num_samples);
  for (int s = 0; s < num_samples; ++s) {
    Vector6d e;
    for (int i = 0; i < 6; ++i) e[i] = normal(rng);
    model.positionsAt(x + L * e, offset, grid.dt_s, n, &f.samples_WBall_m[s]);
  }
  return f;
}

PhysicsForecaster::PhysicsForecaster(PhysicsForecasterConfig config) : config_(std::move(config)) {
  config_.model.ball.validate("PhysicsForecaster");
}

BallForecast PhysicsForecaster::forecast(std::span<const BallObservation> observations,
                                         const ForecastGrid& grid, int num_samples,
                                         std::mt19937_64& rng) const {
  const BallStateFit fit = fitBallState(config_.model, observations, config_.fit);
  return propagateStateForecast(config_.model, fit.t_s, fit.x, fit.cov, grid, num_samples, rng);
}

}  // namespace ttlab
