#include "core/promp/promp_task_space.h"

#include <cmath>

#include "core/check.h"

namespace ttlab {
namespace {

void prepare(const ProMP& promp, const ForwardKinematics& fk, TaskSpaceWorkspace& ws,
             const char* where) {
  TTLAB_CHECK(fk.dofs() == promp.dofs(), where, "kinematics has ", fk.dofs(),
              " joints, the ProMP ", promp.dofs(), " DoFs");
  if (!ws.fits(promp.dofs(), promp.basisSize())) ws.resize(promp.dofs(), promp.basisSize());
}

}  // namespace

void TaskSpaceWorkspace::resize(int dofs, int basis_size) {
  joint.resize(dofs, basis_size);
  for (Eigen::VectorXd* v : {&prior_mean, &y, &u, &u_trial, &step, &grad, &mu_q}) v->resize(dofs);
  for (Eigen::MatrixXd* m : {&prior_cov, &prior_sqrt, &hessian, &sigma_q}) m->resize(dofs, dofs);
  jac.resize(3, dofs);
  jac_white.resize(3, dofs);
  // As in ConditionWorkspace::resize: sized storage and a defined `info` for copies.
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(dofs, dofs);
  prior_llt.compute(identity);
  hessian_llt.compute(identity);
}

TaskSpaceGaussian taskSpaceDistribution(const ProMP& promp, const ForwardKinematics& fk, double z,
                                        bool with_noise, TaskSpaceWorkspace& ws) {
  prepare(promp, fk, ws, "taskSpaceDistribution");
  promp.marginal(z, Derivative::kPosition, 1.0, with_noise, ws.prior_mean, ws.prior_cov);
  TaskSpaceGaussian out;
  fk.positionJacobian(ws.prior_mean, out.mean, ws.jac);
  ws.jac_white.noalias() = ws.jac * ws.prior_cov;
  out.cov.noalias() = ws.jac_white * ws.jac.transpose();
  return out;
}

TaskSpaceGaussian taskSpaceDistribution(const ProMP& promp, const ForwardKinematics& fk, double z,
                                        bool with_noise) {
  TaskSpaceWorkspace ws(promp.dofs(), promp.basisSize());
  return taskSpaceDistribution(promp, fk, z, with_noise, ws);
}

LaplaceInfo conditionTaskSpace(const ProMP& prior, const ForwardKinematics& fk, double z,
                               const Eigen::Vector3d& mu_x, const Eigen::Matrix3d& sigma_x,
                               TaskSpaceWorkspace& ws, ProMP& out,
                               const LaplaceOptions& options) {
  const char* where = "conditionTaskSpace";
  prepare(prior, fk, ws, where);
  TTLAB_CHECK(mu_x.allFinite() && sigma_x.allFinite(), where, "target has non-finite entries");
  const Eigen::LLT<Eigen::Matrix3d> target_llt(sigma_x);
  TTLAB_CHECK(target_llt.info() == Eigen::Success, where,
              "Sigma_x is not positive definite");
  // Joint-space marginal P = L L^T of y_t; the search runs in u with y = mean + L u.
  prior.marginal(z, Derivative::kPosition, 1.0, /*with_noise=*/true, ws.prior_mean, ws.prior_cov);
  ws.prior_llt.compute(ws.prior_cov);
  TTLAB_CHECK(ws.prior_llt.info() == Eigen::Success, where,
              "joint-space marginal covariance is not positive definite");
  ws.prior_sqrt = ws.prior_llt.matrixL();

  // log density at u: -(|u|^2 + |r|^2) / 2 with r = Lx^-1 (f(y) - mu_x); fills r and the
  // whitened Jacobian dr/du = Lx^-1 J L.
  Eigen::Vector3d p_W, r;
  auto evaluate = [&](const Eigen::VectorXd& u) {
    ws.y = ws.prior_mean;
    ws.y.noalias() += ws.prior_sqrt * u;
    fk.positionJacobian(ws.y, p_W, ws.jac);
    r = target_llt.matrixL().solve(p_W - mu_x);
    ws.jac_white.noalias() = ws.jac * ws.prior_sqrt;
    target_llt.matrixL().solveInPlace(ws.jac_white);
    return -0.5 * (u.squaredNorm() + r.squaredNorm());
  };
  auto factorHessian = [&] {
    ws.hessian.setIdentity();
    ws.hessian.noalias() += ws.jac_white.transpose() * ws.jac_white;
    ws.hessian_llt.compute(ws.hessian);
  };

  LaplaceInfo info;
  ws.u.setZero();
  double value = evaluate(ws.u);
  factorHessian();
  for (int it = 0; it < options.max_iterations; ++it) {
    // Gauss-Newton step: (I + Jw^T Jw) step = grad, grad = -(u + Jw^T r).
    ws.step = -ws.u;
    ws.step.noalias() -= ws.jac_white.transpose() * r;
    ws.hessian_llt.solveInPlace(ws.step);
    const double step_norm = ws.step.norm();
    if (step_norm < options.step_tolerance) {
      info.converged = true;
      break;
    }
    // Backtracking keeps the ascent monotone where the kinematics are strongly non-linear.
    double alpha = 1.0;
    double trial = 0.0;
    for (;;) {
      ws.u_trial = ws.u + alpha * ws.step;
      trial = evaluate(ws.u_trial);
      if (trial >= value || alpha < 1e-6) break;
      alpha *= 0.5;
    }
    ws.u = ws.u_trial;
    value = trial;
    factorHessian();
    info.iterations = it + 1;
    if (alpha * step_norm < options.step_tolerance) {
      info.converged = true;
      break;
    }
  }
  // ws.y, ws.jac_white and the Hessian factor are those of the final u.
  ws.mu_q = ws.y;
  ws.hessian = ws.prior_sqrt;
  ws.hessian_llt.matrixU().solveInPlace<Eigen::OnTheRight>(ws.hessian);  // L Lh^-T
  ws.sigma_q.noalias() = ws.hessian * ws.hessian.transpose();
  info.log_density = value;
  prior.conditionJoint(z, Derivative::kPosition, 1.0, ws.mu_q, ws.sigma_q, ws.joint, out);
  return info;
}

double taskSpaceLogPosterior(const ProMP& prior, const ForwardKinematics& fk, double z,
                             const Eigen::Vector3d& mu_x, const Eigen::Matrix3d& sigma_x,
                             const Eigen::Ref<const Eigen::VectorXd>& y, Eigen::VectorXd* gradient) {
  const char* where = "taskSpaceLogPosterior";
  TTLAB_CHECK(fk.dofs() == prior.dofs() && y.size() == prior.dofs(), where, "y has ", y.size(),
              " entries, kinematics ", fk.dofs(), " joints, expected ", prior.dofs());
  const Gaussian marginal = prior.marginal(z, Derivative::kPosition, 1.0, true);
  const Eigen::LLT<Eigen::MatrixXd> prior_llt(marginal.cov);
  const Eigen::LLT<Eigen::Matrix3d> target_llt(sigma_x);
  TTLAB_CHECK(prior_llt.info() == Eigen::Success && target_llt.info() == Eigen::Success, where,
              "covariances are not positive definite");
  Eigen::Vector3d p_W;
  Eigen::Matrix3Xd jac(3, prior.dofs());
  fk.positionJacobian(y, p_W, jac);
  const Eigen::VectorXd dy = y - marginal.mean;
  const Eigen::Vector3d dx = p_W - mu_x;
  const Eigen::VectorXd prior_term = prior_llt.solve(dy);
  const Eigen::Vector3d target_term = target_llt.solve(dx);
  if (gradient != nullptr) *gradient = -prior_term - jac.transpose() * target_term;
  return -0.5 * (dy.dot(prior_term) + dx.dot(target_term));
}

}  // namespace ttlab
