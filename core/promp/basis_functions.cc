#include "core/promp/basis_functions.h"

#include <cmath>

#include "core/check.h"

namespace ttlab {

BasisFunctions::BasisFunctions(const BasisConfig& config) : config_(config) {
  TTLAB_CHECK(config.num_rbf >= 0, "BasisFunctions", "num_rbf is ", config.num_rbf,
              ", expected >= 0");
  TTLAB_CHECK(config.poly_degree >= -1, "BasisFunctions", "poly_degree is ", config.poly_degree,
              ", expected >= -1 (-1: no polynomial terms)");
  TTLAB_CHECK(config.num_rbf == 0 || (std::isfinite(config.rbf_width) && config.rbf_width > 0),
              "BasisFunctions", "rbf_width is ", config.rbf_width, ", expected > 0");
  TTLAB_CHECK(size() > 0, "BasisFunctions", "no basis functions (num_rbf 0 and poly_degree -1)");
}

double BasisFunctions::centre(int k) const {
  TTLAB_CHECK(k >= 0 && k < config_.num_rbf, "BasisFunctions::centre", "k is ", k,
              ", expected in [0, ", config_.num_rbf, ")");
  // A single RBF has no spacing; it sits in the middle of the movement.
  if (config_.num_rbf == 1) return 0.5;
  return static_cast<double>(k) / (config_.num_rbf - 1);
}

void BasisFunctions::evaluate(double z, Derivative derivative,
                              Eigen::Ref<Eigen::VectorXd> phi) const {
  TTLAB_CHECK(phi.size() == size(), "BasisFunctions::evaluate", "phi has ", phi.size(),
              " entries, expected ", size());
  TTLAB_CHECK(std::isfinite(z), "BasisFunctions::evaluate", "z is ", z, ", expected finite");
  const int order = static_cast<int>(derivative);
  const double inv_w2 = config_.num_rbf > 0 ? 1.0 / (config_.rbf_width * config_.rbf_width) : 0.0;
  for (int k = 0; k < config_.num_rbf; ++k) {
    const double u = z - centre(k);
    const double g = std::exp(-0.5 * u * u * inv_w2);
    // d/dz g = -u/w^2 g;  d2/dz2 g = (u^2/w^4 - 1/w^2) g.
    switch (order) {
      case 0: phi[k] = g; break;
      case 1: phi[k] = -u * inv_w2 * g; break;
      default: phi[k] = (u * u * inv_w2 * inv_w2 - inv_w2) * g; break;
    }
  }
  for (int j = 0; j <= config_.poly_degree; ++j) {
    double value = 0.0;
    if (j >= order) {
      // d^n/dz^n z^j = j!/(j-n)! z^(j-n).
      double coefficient = 1.0;
      for (int i = 0; i < order; ++i) coefficient *= (j - i);
      value = coefficient * std::pow(z, j - order);
    }
    phi[config_.num_rbf + j] = value;
  }
}

Eigen::VectorXd BasisFunctions::evaluate(double z, Derivative derivative) const {
  Eigen::VectorXd phi(size());
  evaluate(z, derivative, phi);
  return phi;
}

}  // namespace ttlab
