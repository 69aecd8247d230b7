#include "gpcddp/uq/polynomial_basis.hpp"

#include <array>
#include <stdexcept>
#include <string>

namespace gpcddp::uq {
namespace {

MultiIndexSet checkedIndexSet(const std::vector<PolynomialFamily>& families, int degree) {
  if (families.empty()) throw std::invalid_argument("PolynomialBasis: no families (dimension 0)");
  if (degree < 0)
    throw std::invalid_argument("PolynomialBasis: degree " + std::to_string(degree) +
                                " is out of range: must be >= 0");
  if (static_cast<long>(families.size()) * (degree + 1) > PolynomialBasis::kMaxTableSize)
    throw std::invalid_argument("PolynomialBasis: dimension * (degree + 1) exceeds " +
                                std::to_string(PolynomialBasis::kMaxTableSize));
  return MultiIndexSet::totalDegree(static_cast<int>(families.size()), degree);
}

}  // namespace

PolynomialBasis::PolynomialBasis(std::vector<PolynomialFamily> families, int degree)
    : families_(std::move(families)), indices_(checkedIndexSet(families_, degree)) {
  norms_.resize(indices_.size());
  for (int j = 0; j < indices_.size(); ++j) {
    double gamma = 1.0;
    for (int k = 0; k < dimension(); ++k) gamma *= families_[k].norm(indices_(j, k));
    norms_[j] = gamma;
  }
}

void PolynomialBasis::evaluate(const Eigen::Ref<const Eigen::VectorXd>& xi,
                               Eigen::Ref<Eigen::VectorXd> phi) const {
  const int d = dimension(), r1 = degree() + 1;
  if (xi.size() != d || phi.size() != size())
    throw std::invalid_argument("PolynomialBasis::evaluate: wrong vector size");
  std::array<double, kMaxTableSize> table;  // table[k * r1 + n] = phi^(k)_n(xi_k)
  for (int k = 0; k < d; ++k) families_[k].evaluate(xi[k], table.data() + k * r1, r1);
  for (int j = 0; j < size(); ++j) {
    double value = 1.0;
    for (int k = 0; k < d; ++k) value *= table[k * r1 + indices_(j, k)];
    phi[j] = value;
  }
}

Eigen::VectorXd PolynomialBasis::evaluate(const Eigen::Ref<const Eigen::VectorXd>& xi) const {
  Eigen::VectorXd phi(size());
  evaluate(xi, phi);
  return phi;
}

}  // namespace gpcddp::uq
