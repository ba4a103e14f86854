// Task-space operators of a joint-space ProMP (thesis sections 2.3.2-2.3.3).
//
// taskSpaceDistribution (eq. 2.11): linearising the forward kinematics f at the mean joint
// state y_bar = Phi_t mu_w gives x_t ~ N(f(y_bar), J Cov[y_t] J^T) with J = df/dy(y_bar) and
// Cov[y_t] = Phi_t Sigma_w Phi_t^T (+ Sigma_y with noise). (The thesis writes J Sigma_w J^T; the
// joint-space covariance at t is what has compatible dimensions.)
//
// conditionTaskSpace (Algorithm 3): the Laplace approximation of
//   p(y_t | theta_x, theta_w) ∝ N(y_t | Phi_t mu_w, Phi_t Sigma_w Phi_t^T + Sigma_y) N(mu_x | f(y_t), Sigma_x)
// (eq. 2.13 with the Dirac of p(x | y)), found by Gauss-Newton with backtracking on the analytic
// gradient, in coordinates whitened by the joint-space marginal. mu_q is the maximiser and
// Sigma_q the inverse of the Gauss-Newton Hessian P^-1 + J^T Sigma_x^-1 J there (the exact Hessian
// minus the residual-weighted curvature of f, which the kinematics interface does not provide
// and which vanishes when the target is reached). The ProMP is then conditioned on
// N(mu_q, Sigma_q) by eqs. 2.9-2.10. Task positions are in the kinematics' world frame W (m).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "core/kinematics/forward_kinematics.h"
#include "core/promp/promp.h"

namespace ttlab {

struct TaskSpaceGaussian {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  // m, world W
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();   // m^2
};

// Scratch for the task-space operators (like mjData: plain buffers, owned by the caller);
// reusing it for one ProMP size allocates nothing. After conditionTaskSpace, mu_q (D) and
// sigma_q (D x D) hold the Laplace Gaussian over y_t.
struct TaskSpaceWorkspace {
  TaskSpaceWorkspace() = default;
  TaskSpaceWorkspace(int dofs, int basis_size) { resize(dofs, basis_size); }
  void resize(int dofs, int basis_size);
  bool fits(int dofs, int basis_size) const { return joint.fits(dofs, basis_size); }

  ConditionWorkspace joint;
  Eigen::VectorXd prior_mean, y, u, u_trial, step, grad, mu_q;
  Eigen::MatrixXd prior_cov, prior_sqrt, hessian, sigma_q;
  Eigen::Matrix3Xd jac, jac_white;
  Eigen::LLT<Eigen::MatrixXd> prior_llt, hessian_llt;
};

TaskSpaceGaussian taskSpaceDistribution(const ProMP& promp, const ForwardKinematics& fk, double z,
                                        bool with_noise, TaskSpaceWorkspace& ws);
TaskSpaceGaussian taskSpaceDistribution(const ProMP& promp, const ForwardKinematics& fk, double z,
                                        bool with_noise = false);

struct LaplaceOptions {
  int max_iterations = 50;
  double step_tolerance = 1e-10;  // stop when the whitened Gauss-Newton step is this small
};

struct LaplaceInfo {
  int iterations = 0;
  bool converged = false;
  double log_density = 0.0;  // log p(mu_q | theta_x, theta_w) up to its normaliser
};

// Algorithm 3 at phase z for the target x_t ~ N(mu_x, Sigma_x) (m, m^2, world W). Writes the
// conditioned ProMP into `out` (may be `prior` itself). Throws if fk.dofs() != prior.dofs() or
// Sigma_x is not positive definite.
LaplaceInfo conditionTaskSpace(const ProMP& prior, const ForwardKinematics& fk, double z,
                               const Eigen::Vector3d& mu_x, const Eigen::Matrix3d& sigma_x,
                               TaskSpaceWorkspace& ws, ProMP& out,
                               const LaplaceOptions& options = {});

// log p(y | theta_x, theta_w) up to a constant, and its gradient in y (dim D) if requested: the
// objective Algorithm 3 maximises, exposed for tests and diagnostics.
double taskSpaceLogPosterior(const ProMP& prior, const ForwardKinematics& fk, double z,
                             const Eigen::Vector3d& mu_x, const Eigen::Matrix3d& sigma_x,
                             const Eigen::Ref<const Eigen::VectorXd>& y,
                             Eigen::VectorXd* gradient = nullptr);

}  // namespace ttlab
