#include "gpcddp/uq/polynomial_chaos.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "gpcddp/uq/galerkin_projection.hpp"
#include "gpcddp/uq/moments.hpp"
#include "gpcddp/uq/sobol_indices.hpp"
#include "gpcddp/uq/tensor_quadrature.hpp"

namespace gpcddp::uq {
namespace {

const std::vector<RandomVariable>& checkedInputs(const std::vector<RandomVariable>& inputs) {
  if (inputs.empty()) throw std::invalid_argument("PolynomialChaos: inputs must not be empty");
  return inputs;
}

int checkedOrder(int order) {
  if (order < 0)
    throw std::invalid_argument("PolynomialChaos: order must be >= 0, is " + std::to_string(order));
  return order;
}

void checkPoints(const Eigen::Ref<const Eigen::MatrixXd>& points, int dimension, const char* what) {
  if (points.cols() != dimension)
    throw std::invalid_argument(std::string("PolynomialChaos: ") + what + " must have " +
                                std::to_string(dimension) + " columns (one per input), has " +
                                std::to_string(points.cols()));
  if (!points.allFinite())
    throw std::invalid_argument(std::string("PolynomialChaos: ") + what +
                                " has a non-finite entry");
}

// The model's values at the rule's nodes (Q x q), checked.
Eigen::MatrixXd valuesAtNodes(const BatchFunction& f, const Eigen::MatrixXd& physical) {
  Eigen::MatrixXd values = f(physical);
  if (values.rows() != physical.rows() || values.cols() < 1)
    throw std::invalid_argument("PolynomialChaos::project: the model returned " +
                                std::to_string(values.rows()) + " x " +
                                std::to_string(values.cols()) + " values for " +
                                std::to_string(physical.rows()) +
                                " points (expected one row per point, at least one column)");
  for (Eigen::Index q = 0; q < values.rows(); ++q)
    if (!values.row(q).allFinite())
      throw std::invalid_argument("PolynomialChaos::project: the model returned a non-finite "
                                  "value at node " + std::to_string(q));
  return values;
}

}  // namespace

std::vector<PolynomialFamily> germFamilies(const std::vector<RandomVariable>& inputs) {
  std::vector<PolynomialFamily> families;
  families.reserve(inputs.size());
  for (const RandomVariable& v : inputs) families.push_back(v.family());
  return families;
}

Eigen::MatrixXd physicalNodes(const QuadratureGrid& rule, const std::vector<RandomVariable>& inputs) {
  if (rule.dimension() != static_cast<int>(inputs.size()))
    throw std::invalid_argument("physicalNodes: the rule has dimension " +
                                std::to_string(rule.dimension()) + ", the inputs " +
                                std::to_string(inputs.size()));
  Eigen::MatrixXd physical(rule.size(), rule.dimension());
  for (int q = 0; q < rule.size(); ++q)
    for (int k = 0; k < rule.dimension(); ++k)
      physical(q, k) = inputs[static_cast<std::size_t>(k)].toPhysical(rule.nodes()(k, q));
  return physical;
}

PolynomialChaos::PolynomialChaos(std::vector<RandomVariable> inputs, int order,
                                 Eigen::MatrixXd coefficients)
    : inputs_((checkedInputs(inputs), std::move(inputs))),
      basis_(germFamilies(inputs_), checkedOrder(order)),
      coefficients_(std::move(coefficients)) {
  if (coefficients_.cols() != basis_.size() || coefficients_.rows() < 1)
    throw std::invalid_argument("PolynomialChaos: coefficients must be outputs x " +
                                std::to_string(basis_.size()) + ", are " +
                                std::to_string(coefficients_.rows()) + " x " +
                                std::to_string(coefficients_.cols()));
}

PolynomialChaos PolynomialChaos::project(const BatchFunction& f, std::vector<RandomVariable> inputs,
                                         int order, const QuadratureGrid& rule) {
  checkedInputs(inputs);
  const PolynomialBasis basis(germFamilies(inputs), checkedOrder(order));
  if (rule.dimension() != basis.dimension())
    throw std::invalid_argument("PolynomialChaos::project: the rule has dimension " +
                                std::to_string(rule.dimension()) + ", the inputs " +
                                std::to_string(basis.dimension()));
  // The projection tabulates the basis on the rule twice (Q x (K + 1) doubles each).
  const double entries = static_cast<double>(rule.size()) * basis.size();
  if (entries > kMaxTableEntries)
    throw std::invalid_argument(
        "PolynomialChaos::project: " + std::to_string(rule.size()) + " nodes x " +
        std::to_string(basis.size()) + " basis terms need " +
        std::to_string(static_cast<long long>(entries * 16 / 1e6)) +
        " MB (at most " + std::to_string(static_cast<long long>(kMaxTableEntries * 16 / 1e6)) +
        " MB): lower the order or use a sparse rule");
  for (int j = 0; j < basis.size(); ++j)
    if (!std::isfinite(basis.norms()[j]))
      throw std::invalid_argument("PolynomialChaos::project: order " + std::to_string(order) +
                                  " is beyond what double represents for these inputs' "
                                  "polynomials (a norm overflows); lower the order");
  const Eigen::MatrixXd values = valuesAtNodes(f, physicalNodes(rule, inputs));
  const GalerkinProjector projector(basis, rule);
  Eigen::MatrixXd coefficients = projector.project(values.transpose());
  if (!coefficients.allFinite())
    throw std::invalid_argument("PolynomialChaos::project: the projection is not finite (the "
                                "rule's nodes or the basis overflow at order " +
                                std::to_string(order) + "); lower the order");
  return PolynomialChaos(std::move(inputs), order, std::move(coefficients));
}

PolynomialChaos PolynomialChaos::project(const BatchFunction& f, std::vector<RandomVariable> inputs,
                                         int order) {
  const TensorQuadrature rule(germFamilies(checkedInputs(inputs)), checkedOrder(order) + 1);
  return project(f, std::move(inputs), order, rule);
}

Eigen::VectorXd PolynomialChaos::mean() const { return expansionMean(coefficients_); }

Eigen::VectorXd PolynomialChaos::variance() const {
  return expansionVariance(coefficients_, basis_.norms());
}

Eigen::MatrixXd PolynomialChaos::covariance() const {
  return expansionCovariance(coefficients_, basis_.norms());
}

Eigen::MatrixXd PolynomialChaos::sobolFirst() const {
  return sobolIndices(coefficients_, basis_).first;
}

Eigen::MatrixXd PolynomialChaos::sobolTotal() const {
  return sobolIndices(coefficients_, basis_).total;
}

Eigen::MatrixXd PolynomialChaos::toGerm(const Eigen::Ref<const Eigen::MatrixXd>& points) const {
  checkPoints(points, basis_.dimension(), "points");
  Eigen::MatrixXd germs(points.rows(), points.cols());
  for (Eigen::Index k = 0; k < points.cols(); ++k) {
    const RandomVariable& v = inputs_[static_cast<std::size_t>(k)];
    germs.col(k) = v.scale() > 0.0
                       ? Eigen::VectorXd((points.col(k).array() - v.offset()) / v.scale())
                       : Eigen::VectorXd::Zero(points.rows());
  }
  return germs;
}

Eigen::MatrixXd PolynomialChaos::toPhysical(const Eigen::Ref<const Eigen::MatrixXd>& germs) const {
  checkPoints(germs, basis_.dimension(), "germs");
  Eigen::MatrixXd points(germs.rows(), germs.cols());
  for (Eigen::Index k = 0; k < germs.cols(); ++k) {
    const RandomVariable& v = inputs_[static_cast<std::size_t>(k)];
    points.col(k) = (v.offset() + v.scale() * germs.col(k).array()).matrix();
  }
  return points;
}

Eigen::MatrixXd PolynomialChaos::evaluate(const Eigen::Ref<const Eigen::MatrixXd>& points) const {
  const Eigen::MatrixXd germs = toGerm(points);
  Eigen::MatrixXd phi(basis_.size(), germs.rows());
  Eigen::VectorXd column(basis_.size());
  for (Eigen::Index i = 0; i < germs.rows(); ++i) {
    basis_.evaluate(germs.row(i).transpose(), column);
    phi.col(i) = column;
  }
  return (coefficients_ * phi).transpose();
}

}  // namespace gpcddp::uq
