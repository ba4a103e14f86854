// Probabilistic Movement Primitive (thesis section 2.2, eqs. 2.1-2.2): a Gaussian over weights
// w ~ N(mu_w, Sigma_w) and observations y_t = Phi_t w + eps, eps ~ N(0, Sigma_y), where Phi_t
// (D x KD) is block-diagonal with the K basis values phi(z_t) for each of the D DoFs and w is
// DoF-major (w = [w_1; ...; w_D], w_d in R^K).
//
// Phase z in [0, 1]; time derivatives use the movement duration T in seconds: the n-th time
// derivative of Phi is (1/T)^n d^n Phi/dz^n. Passing duration_s = 1 gives phase derivatives.
// Units of y are the user's (radians for joints, metres for ball positions).
//
// Operators (section 2.3): marginals of y, y' and y'' at a phase, sampling, the log-likelihood
// of a (partial, possibly incomplete) trajectory, and joint-space conditioning on an exact value
// or on a Gaussian target (eqs. 2.9-2.10) using the learned Sigma_y. Conditioning follows the
// Model/Workspace split: the prior is const, all scratch lives in ConditionWorkspace, and once
// the workspace and the output have the prior's sizes the call allocates nothing.
// Invariants: Sigma_w (KD x KD) symmetric positive semi-definite, Sigma_y (D x D) symmetric
// positive definite.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <random>
#include <vector>

#include "core/promp/basis_functions.h"

namespace ttlab {

struct Gaussian {
  Eigen::VectorXd mean;
  Eigen::MatrixXd cov;
};

class ConditionWorkspace;

class ProMP {
 public:
  // Line 3 of Algorithm 1: mu_w = 0, Sigma_w = I, Sigma_y = I.
  ProMP(const BasisFunctions& basis, int dofs);
  // Throws std::invalid_argument on size mismatches, non-finite entries, asymmetric or
  // non-positive-definite Sigma_y.
  ProMP(const BasisFunctions& basis, int dofs, Eigen::VectorXd mu_w, Eigen::MatrixXd sigma_w,
        Eigen::MatrixXd sigma_y);

  const BasisFunctions& basis() const { return basis_; }
  int dofs() const { return dofs_; }
  int basisSize() const { return basis_.size(); }          // K
  int weightDim() const { return basis_.size() * dofs_; }  // KD
  const Eigen::VectorXd& meanWeights() const { return mu_w_; }   // mu_w (KD)
  const Eigen::MatrixXd& weightCov() const { return sigma_w_; }  // Sigma_w (KD x KD)
  const Eigen::MatrixXd& noiseCov() const { return sigma_y_; }   // Sigma_y (D x D)
  void setParameters(Eigen::VectorXd mu_w, Eigen::MatrixXd sigma_w, Eigen::MatrixXd sigma_y);

  // phi: basis values (dim K) of the `derivative` at phase z, time-scaled by (1/duration_s)^n.
  void basisVector(double z, Derivative derivative, double duration_s,
                   Eigen::Ref<Eigen::VectorXd> phi) const;
  // Phi_t (D x KD) for that basis vector.
  Eigen::MatrixXd basisMatrix(double z, Derivative derivative = Derivative::kPosition,
                              double duration_s = 1.0) const;

  // Distribution of Phi_t w (noise-free) at phase z, or of y_t = Phi_t w + eps with
  // with_noise. mean (D), cov (D x D); the Ref version allocates nothing.
  void marginal(double z, Derivative derivative, double duration_s, bool with_noise,
                Eigen::Ref<Eigen::VectorXd> mean, Eigen::Ref<Eigen::MatrixXd> cov) const;
  Gaussian marginal(double z, Derivative derivative = Derivative::kPosition,
                    double duration_s = 1.0, bool with_noise = false) const;

  // w ~ N(mu_w, Sigma_w) (dim KD).
  Eigen::VectorXd sampleWeights(std::mt19937_64& rng) const;
  // One trajectory at phases z (T): rows are y(z_t)^T (T x D), with observation noise if
  // with_noise.
  Eigen::MatrixXd sampleTrajectory(const Eigen::Ref<const Eigen::VectorXd>& z,
                                   std::mt19937_64& rng, bool with_noise = true) const;

  // log p(Y | mu_w, Sigma_w, Sigma_y) of a trajectory observed at phases z (T) with values y
  // (T x D); NaN entries are missing, rows may be partial or all-missing. w is integrated out
  // exactly at cost linear in T.
  double logLikelihood(const Eigen::Ref<const Eigen::VectorXd>& z,
                       const Eigen::Ref<const Eigen::MatrixXd>& y) const;

  // Joint-space conditioning of w on the `derivative` of y at phase z (eqs. 2.9-2.10 with
  // Sigma_q = 0 for an exact value y_target; Sigma_q the target's covariance otherwise). Writes
  // the conditioned model into `out`, which may be *this's copy or *this itself.
  // y_target: D entries; target_cov: D x D symmetric PSD.
  void conditionJoint(double z, Derivative derivative, double duration_s,
                      const Eigen::Ref<const Eigen::VectorXd>& y_target, ConditionWorkspace& ws,
                      ProMP& out) const;
  void conditionJoint(double z, Derivative derivative, double duration_s,
                      const Eigen::Ref<const Eigen::VectorXd>& target_mean,
                      const Eigen::Ref<const Eigen::MatrixXd>& target_cov,
                      ConditionWorkspace& ws, ProMP& out) const;
  // Allocating conveniences.
  ProMP conditionedJoint(double z, Derivative derivative, double duration_s,
                         const Eigen::Ref<const Eigen::VectorXd>& y_target) const;
  ProMP conditionedJoint(double z, Derivative derivative, double duration_s,
                         const Eigen::Ref<const Eigen::VectorXd>& target_mean,
                         const Eigen::Ref<const Eigen::MatrixXd>& target_cov) const;

 private:
  void conditionImpl(double z, Derivative derivative, double duration_s,
                     const Eigen::Ref<const Eigen::VectorXd>& target_mean,
                     const Eigen::Ref<const Eigen::MatrixXd>* target_cov, ConditionWorkspace& ws,
                     ProMP& out) const;
  void check(const char* where) const;

  BasisFunctions basis_;
  int dofs_;
  Eigen::VectorXd mu_w_;
  Eigen::MatrixXd sigma_w_;
  Eigen::MatrixXd sigma_y_;
};

// Scratch for ProMP::conditionJoint. Sized on first use (or by the constructor); reusing it for
// a ProMP of the same sizes allocates nothing.
class ConditionWorkspace {
 public:
  ConditionWorkspace() = default;
  ConditionWorkspace(int dofs, int basis_size) { resize(dofs, basis_size); }
  void resize(int dofs, int basis_size);
  bool fits(int dofs, int basis_size) const {
    return dofs == dofs_ && basis_size == basis_size_;
  }

 private:
  friend class ProMP;
  int dofs_ = 0;
  int basis_size_ = 0;
  Eigen::VectorXd phi;          // K
  Eigen::MatrixXd b;            // KD x D: Sigma_w Phi^T, then Sigma_w Phi^T L^-T
  Eigen::MatrixXd e;            // KD x D: gain times target factor
  Eigen::MatrixXd s;            // D x D innovation covariance
  Eigen::MatrixXd target;       // D x D: target covariance factor
  Eigen::VectorXd innovation;   // D
  Eigen::LLT<Eigen::MatrixXd> s_llt;
  Eigen::LLT<Eigen::MatrixXd> target_llt;
  Eigen::LDLT<Eigen::MatrixXd> target_ldlt;  // singular target covariances
};

}  // namespace ttlab
