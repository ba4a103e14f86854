// Basis functions of the ProMP phase z in [0, 1] (thesis section 2.2), with derivatives in z.
//
// Public contract (also stored in model files, so it must not change): the K = K_rbf + p + 1
// functions are, in this order,
//   phi_k(z) = exp(-(z - c_k)^2 / (2 w^2)),  c_k = k / (K_rbf - 1),  k = 0 .. K_rbf - 1,
//   phi_{K_rbf + j}(z) = z^j,                j = 0 .. p,
// unnormalised. With K_rbf = 1 the single centre is c_0 = 0.5 (k / (K_rbf - 1) is undefined);
// p = -1 means no polynomial terms. The thesis default is K_rbf = 3, p = 1 (K = 5).
// Derivatives are with respect to the phase z; a time derivative divides by the duration T
// (dz/dt = 1 / T), which ProMP does. Evaluation allocates nothing.
#pragma once

#include <Eigen/Core>

namespace ttlab {

// Which derivative of the trajectory an operator uses: position y, velocity y', acceleration y''.
enum class Derivative { kPosition = 0, kVelocity = 1, kAcceleration = 2 };

struct BasisConfig {
  int num_rbf = 3;         // K_rbf >= 0
  double rbf_width = 0.25; // w > 0, in phase units (ignored when num_rbf == 0)
  int poly_degree = 1;     // p >= -1
};

class BasisFunctions {
 public:
  // Throws std::invalid_argument for num_rbf < 0, rbf_width <= 0 (with RBFs), poly_degree < -1,
  // or no functions at all.
  explicit BasisFunctions(const BasisConfig& config = {});

  const BasisConfig& config() const { return config_; }
  int size() const { return config_.num_rbf + config_.poly_degree + 1; }  // K
  double centre(int k) const;  // c_k of RBF k (0 <= k < num_rbf)

  // phi: the `derivative`-th derivative in z of all K functions at phase z (dim size()).
  // z outside [0, 1] is evaluated as the same formulas (extrapolation), not clamped.
  void evaluate(double z, Derivative derivative, Eigen::Ref<Eigen::VectorXd> phi) const;
  Eigen::VectorXd evaluate(double z, Derivative derivative = Derivative::kPosition) const;

 private:
  BasisConfig config_;
};

}  // namespace ttlab
