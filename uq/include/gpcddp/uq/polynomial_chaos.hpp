#pragma once
// A polynomial chaos surrogate of a function of independent random inputs, in physical units:
//   y(zeta) ~ sum_j c_j Phi_j(xi),  zeta_k = inputs[k].toPhysical(xi_k),
// over the total-degree basis of order r in the inputs' germ families (random_variable.hpp),
// built by Galerkin projection on a quadrature rule of the germs (tensor Gauss or sparse):
//   c_j = sum_q w_q y(zeta(xi_q)) Phi_j(xi_q) / gamma_j.
// The model is called once, on every node of the rule at once, in physical units (M x d in,
// M x outputs out): the caller never maps germs itself. The statistics are read off the
// coefficients (moments.hpp, sobol_indices.hpp): exact for the surrogate, approximations of the
// function's as the surrogate approximates it.

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "gpcddp/uq/polynomial_basis.hpp"
#include "gpcddp/uq/quadrature_grid.hpp"
#include "gpcddp/uq/random_variable.hpp"

namespace gpcddp::uq {

/// A model evaluated at M physical points (M x d, one point a row): returns M x outputs.
using BatchFunction = std::function<Eigen::MatrixXd(const Eigen::MatrixXd& points)>;

class PolynomialChaos {
 public:
  /// The largest rule size x basis size a projection tabulates (1e8 entries: 1.6 GB for its
  /// two tables); beyond, project() refuses, pointing to a sparse rule.
  static constexpr double kMaxTableEntries = 1e8;
  /// Projects f on the total-degree basis of `order` in the inputs' families, with the rule
  /// (over the same germs, in their order). Throws std::invalid_argument for no inputs, an
  /// order < 0, a rule of another dimension, a rule and basis larger than kMaxTableEntries, an
  /// order whose polynomials overflow (e.g. Hermite norms n! beyond 170), or f returning a
  /// matrix that is not M x q with q >= 1 or has a non-finite entry (the message names the node).
  /// The rule is not checked to be the inputs' own (only its dimension): a rule over other
  /// germs, or one too small for the order (a Gauss rule exact below degree 2 * order), gives
  /// wrong coefficients.
  static PolynomialChaos project(const BatchFunction& f, std::vector<RandomVariable> inputs,
                                 int order, const QuadratureGrid& rule);
  /// The same on the tensor Gauss rule of order + 1 points per input (exact for a polynomial
  /// f of degree <= order in each input).
  static PolynomialChaos project(const BatchFunction& f, std::vector<RandomVariable> inputs,
                                 int order);

  /// A chaos from its coefficients (outputs x basis size) in the inputs' basis of `order`.
  PolynomialChaos(std::vector<RandomVariable> inputs, int order, Eigen::MatrixXd coefficients);

  const std::vector<RandomVariable>& inputs() const { return inputs_; }
  const PolynomialBasis& basis() const { return basis_; }
  int order() const { return basis_.degree(); }
  int outputs() const { return static_cast<int>(coefficients_.rows()); }
  /// outputs x (K + 1), in the basis' graded order (PolynomialBasis::multiIndices()).
  const Eigen::MatrixXd& coefficients() const { return coefficients_; }

  Eigen::VectorXd mean() const;            ///< per output
  Eigen::VectorXd variance() const;        ///< per output
  Eigen::MatrixXd covariance() const;      ///< outputs x outputs
  Eigen::MatrixXd sobolFirst() const;      ///< outputs x d: first-order Sobol' indices
  Eigen::MatrixXd sobolTotal() const;      ///< outputs x d: total Sobol' indices

  /// The surrogate at M physical points (M x d): M x outputs (a polynomial: outside the
  /// inputs' supports it extrapolates). Throws std::invalid_argument for points of another
  /// dimension or a non-finite coordinate.
  Eigen::MatrixXd evaluate(const Eigen::Ref<const Eigen::MatrixXd>& points) const;
  /// The germs of physical points (M x d): xi_k = (zeta_k - offset_k) / scale_k, the inverse
  /// of toPhysical (an input of zero spread maps every value to germ 0).
  Eigen::MatrixXd toGerm(const Eigen::Ref<const Eigen::MatrixXd>& points) const;
  /// The physical points of germs (M x d).
  Eigen::MatrixXd toPhysical(const Eigen::Ref<const Eigen::MatrixXd>& germs) const;

 private:
  std::vector<RandomVariable> inputs_;
  PolynomialBasis basis_;
  Eigen::MatrixXd coefficients_;
};

/// The inputs' germ families, in order.
std::vector<PolynomialFamily> germFamilies(const std::vector<RandomVariable>& inputs);

/// A rule's nodes in physical units, one a row (Q x d): zeta_k = inputs[k].toPhysical(xi_k).
/// Throws std::invalid_argument when the rule's dimension is not the number of inputs.
Eigen::MatrixXd physicalNodes(const QuadratureGrid& rule, const std::vector<RandomVariable>& inputs);

}  // namespace gpcddp::uq
