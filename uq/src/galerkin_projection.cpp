#include "gpcddp/uq/galerkin_projection.hpp"

#include <stdexcept>

namespace gpcddp::uq {

GalerkinProjector::GalerkinProjector(const PolynomialBasis& basis, const QuadratureGrid& rule)
    : nodes_(rule.nodes()), weights_(rule.weights()) {
  if (rule.dimension() != basis.dimension())
    throw std::invalid_argument("GalerkinProjector: rule and basis differ in dimension");
  const int q = rule.size(), k1 = basis.size();
  phi_.resize(q, k1);
  Eigen::VectorXd phiRow(k1);
  for (int i = 0; i < q; ++i) {
    basis.evaluate(nodes_.col(i), phiRow);
    phi_.row(i) = phiRow.transpose();
  }
  projector_ = weights_.asDiagonal() * phi_ * basis.norms().cwiseInverse().asDiagonal();
}

Eigen::MatrixXd GalerkinProjector::project(const Eigen::Ref<const Eigen::MatrixXd>& values) const {
  if (values.cols() != nodeCount())
    throw std::invalid_argument("GalerkinProjector::project: need one column per node");
  return values * projector_;
}

Eigen::MatrixXd project(const VectorFunction& f, int outputSize, const PolynomialBasis& basis,
                        const QuadratureGrid& rule) {
  const GalerkinProjector projector(basis, rule);
  Eigen::MatrixXd values(outputSize, rule.size());
  for (int q = 0; q < rule.size(); ++q) f(rule.nodes().col(q), values.col(q));
  return projector.project(values);
}

Eigen::VectorXd evaluateExpansion(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                                  const PolynomialBasis& basis,
                                  const Eigen::Ref<const Eigen::VectorXd>& xi) {
  if (coefficients.cols() != basis.size())
    throw std::invalid_argument("evaluateExpansion: coefficient columns != basis size");
  return coefficients * basis.evaluate(xi);
}

}  // namespace gpcddp::uq
