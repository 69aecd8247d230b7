#pragma once
// The gPC description of a parametric model under uncertainty (paper, Section II-A.2).
//
// Germs xi = (xi^p, xi^0): one per uncertain parameter (every model parameter is a random
// variable, in the model's parameter order; a deterministic one is Normal(mean, 0)), then one per
// uncertain initial state. Basis: total degree r over the families of those germs.
//
// Expanded state layout (the paper's): X = (x_10, ..., x_1K, x_20, ..., x_nK), i.e. coefficient
// j of state i sits at index i (K+1) + j; viewed as an n x (K+1) row-major matrix C, row i holds
// the expansion of state i. Mean of x_i: C(i, 0); covariance: sum_{j>=1} C(i,j) C(g,j) gamma_j.

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "gpcddp/ddp/parametric_model.hpp"
#include "gpcddp/ddp/uncertain_initial_state.hpp"
#include "gpcddp/uq/galerkin_projection.hpp"
#include "gpcddp/uq/polynomial_basis.hpp"
#include "gpcddp/uq/random_variable.hpp"
#include "gpcddp/uq/sobol_indices.hpp"
#include "gpcddp/uq/sparse_quadrature.hpp"
#include "gpcddp/uq/tensor_quadrature.hpp"

namespace gpcddp::ddp {

/// The quadrature of the Galerkin projection: the tensor-product Gauss rule (the paper's), or a
/// Smolyak sparse grid (uq/sparse_quadrature.hpp), far fewer nodes for many germs.
enum class QuadratureKind { Tensor, Smolyak };

struct GpcSettings {
  int degree = 2;  ///< total degree r
  /// Gauss points per germ dimension of the tensor rule (empty: defaultQuadraturePoints in
  /// every dimension).
  std::vector<int> quadraturePoints;
  QuadratureKind quadrature = QuadratureKind::Tensor;
  /// The sparse grid's level L (exact to total degree 2L - 1); 0: degree + 1, the least that
  /// projects a degree-r expansion exactly for polynomial dynamics.
  int sparseLevel = 0;
  uq::SparseSequence sparseSequence = uq::SparseSequence::Nested;
  /// Default chosen by the convergence study in the README (robot position std at knot 60).
  static constexpr int kDefaultQuadraturePoints = 5;
};

class GpcSystem {
 public:
  using CoefficientMap =
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
  using ConstCoefficientMap =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

  /// A standard deviation at most this times the mean's magnitude is rounding, not uncertainty:
  /// the Galerkin projection of a constant (e.g. a state that does not move) leaves higher
  /// coefficients of order 1e-17 times it. s(p), the coverage check and the truncation indicator
  /// treat such a spread as none.
  static constexpr double kRoundingSpread = 1e-12;
  /// Whether a variance (largest over the coordinates considered) is rounding by that rule, for
  /// means of at most meanMagnitude in absolute value (a zero variance always is).
  static bool isRoundingSpread(double variance, double meanMagnitude) {
    return std::sqrt(std::max(variance, 0.0)) <= kRoundingSpread * meanMagnitude;
  }

  /// Throws std::invalid_argument on a parameter count that differs from the model's, an initial
  /// state index out of range or repeated, degree < 0, or quadrature points < 1.
  GpcSystem(std::shared_ptr<const ParametricModel> model,
            std::vector<uq::RandomVariable> parameters,
            std::vector<UncertainInitialState> initialStates, GpcSettings settings);

  const ParametricModel& model() const { return *model_; }
  std::shared_ptr<const ParametricModel> modelPointer() const { return model_; }
  const std::vector<uq::RandomVariable>& parameters() const { return parameters_; }
  const std::vector<UncertainInitialState>& initialStates() const { return initialStates_; }
  const uq::PolynomialBasis& basis() const { return basis_; }
  /// The projection's nodes and weights (tensor or sparse, per the settings).
  const uq::QuadratureGrid& quadrature() const { return quadrature_; }
  /// Gauss points per germ dimension of the tensor rule, or of the sparse grid's largest 1-D
  /// rule in that dimension (its nodes reach farthest).
  const std::vector<int>& pointsPerDimension() const { return points_; }
  const uq::GalerkinProjector& projector() const { return projector_; }
  const GpcSettings& settings() const { return settings_; }

  int stateSize() const { return model_->stateSize(); }
  int controlSize() const { return model_->controlSize(); }
  int terms() const { return basis_.size(); }  ///< K + 1
  int expandedSize() const { return stateSize() * terms(); }
  /// Throws std::invalid_argument, naming `who`, unless stateSize is expandedSize() (a component
  /// built on this system in a problem of another state).
  void requireExpandedSize(int stateSize, const char* who) const;
  int germDimension() const { return basis_.dimension(); }
  int index(int state, int term) const { return state * terms() + term; }

  /// Physical parameters at every quadrature node: p x Q.
  const Eigen::MatrixXd& parametersAtNodes() const { return parameterNodes_; }
  /// Physical parameters for a germ (d entries; the first d_p are used).
  Eigen::VectorXd parametersAt(const Eigen::Ref<const Eigen::VectorXd>& germ) const;
  /// Mean parameters (the nominal model).
  Eigen::VectorXd meanParameters() const;

  /// X_0 of x(0) = x0 + zeta^0: x0 in the mean terms plus, for each uncertain initial state, the
  /// two-term expansion of its random variable (so Normal(0, sigma) models a measurement error).
  Eigen::VectorXd initialCoefficients(const Eigen::Ref<const Eigen::VectorXd>& x0) const;
  /// X with the given state as mean and every higher coefficient zero (an MPC reset).
  Eigen::VectorXd deterministicCoefficients(const Eigen::Ref<const Eigen::VectorXd>& x) const;

  ConstCoefficientMap coefficients(const Eigen::Ref<const Eigen::VectorXd>& X) const {
    return ConstCoefficientMap(X.data(), stateSize(), terms());
  }
  Eigen::VectorXd mean(const Eigen::Ref<const Eigen::VectorXd>& X) const;
  Eigen::MatrixXd covariance(const Eigen::Ref<const Eigen::VectorXd>& X) const;
  /// Covariance of the selected states only.
  Eigen::MatrixXd covariance(const Eigen::Ref<const Eigen::VectorXd>& X,
                             const std::vector<int>& states) const;
  /// Sobol' indices of every state in every germ dimension at X (uq/sobol_indices.hpp): first
  /// and total, n x d each, the germs in germNames()' order; 0 for a state without spread.
  uq::SobolIndices sobolIndices(const Eigen::Ref<const Eigen::VectorXd>& X) const;
  /// The germ dimensions' names: the model's parameter names, then "x0:<state name>" for each
  /// uncertain initial state (an MPC's measurement noise among them).
  std::vector<std::string> germNames() const;
  /// The state realization x(xi) = C Phi(xi).
  Eigen::VectorXd stateAt(const Eigen::Ref<const Eigen::VectorXd>& X,
                          const Eigen::Ref<const Eigen::VectorXd>& germ) const;

 private:
  std::shared_ptr<const ParametricModel> model_;
  std::vector<uq::RandomVariable> parameters_;
  std::vector<UncertainInitialState> initialStates_;
  GpcSettings settings_;
  uq::PolynomialBasis basis_;
  std::vector<int> points_;
  uq::QuadratureGrid quadrature_;
  uq::GalerkinProjector projector_;
  Eigen::MatrixXd parameterNodes_;
};

}  // namespace gpcddp::ddp
