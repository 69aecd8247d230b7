#include "gpcddp/uq/sobol_indices.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace gpcddp::uq {

SobolIndices sobolIndices(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                          const PolynomialBasis& basis) {
  if (coefficients.cols() != basis.size())
    throw std::invalid_argument("sobolIndices: " + std::to_string(coefficients.cols()) +
                                " coefficient columns for a basis of " +
                                std::to_string(basis.size()) + " terms");
  if (!coefficients.allFinite())
    throw std::invalid_argument("sobolIndices: a coefficient is not finite");
  const MultiIndexSet& set = basis.multiIndices();
  const int outputs = static_cast<int>(coefficients.rows()), d = basis.dimension();
  SobolIndices s{Eigen::MatrixXd::Zero(outputs, d), Eigen::MatrixXd::Zero(outputs, d)};
  Eigen::VectorXd variance = Eigen::VectorXd::Zero(outputs);
  for (int j = 1; j < basis.size(); ++j) {
    int active = 0, only = -1;
    for (int k = 0; k < d; ++k)
      if (set(j, k) != 0) {
        ++active;
        only = k;
      }
    for (int i = 0; i < outputs; ++i) {
      const double part = coefficients(i, j) * coefficients(i, j) * basis.norms()[j];
      variance[i] += part;
      if (active == 1) s.first(i, only) += part;
      for (int k = 0; k < d; ++k)
        if (set(j, k) != 0) s.total(i, k) += part;
    }
  }
  for (int i = 0; i < outputs; ++i) {
    const double floor = kSobolRoundingSpread * std::abs(coefficients(i, 0));
    if (variance[i] > 0.0 && std::sqrt(variance[i]) > floor) {
      s.first.row(i) /= variance[i];
      s.total.row(i) /= variance[i];
    } else {
      s.first.row(i).setZero();
      s.total.row(i).setZero();
    }
  }
  return s;
}

}  // namespace gpcddp::uq
