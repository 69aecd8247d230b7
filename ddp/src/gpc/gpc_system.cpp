#include "gpcddp/ddp/gpc/gpc_system.hpp"

#include <set>
#include <stdexcept>
#include <string>

#include "gpcddp/uq/moments.hpp"

namespace gpcddp::ddp {
namespace {

std::vector<uq::PolynomialFamily> germFamilies(const std::vector<uq::RandomVariable>& parameters,
                                               const std::vector<UncertainInitialState>& initial) {
  std::vector<uq::PolynomialFamily> families;
  for (const auto& p : parameters) families.push_back(p.family());
  for (const auto& s : initial) families.push_back(s.variable.family());
  return families;
}

std::vector<int> pointsFor(const GpcSettings& settings, int dimension) {
  if (settings.quadraturePoints.empty())
    return std::vector<int>(dimension, GpcSettings::kDefaultQuadraturePoints);
  if (static_cast<int>(settings.quadraturePoints.size()) != dimension)
    throw std::invalid_argument("GpcSystem: quadrature points given for " +
                                std::to_string(settings.quadraturePoints.size()) +
                                " dimensions, the system has " + std::to_string(dimension));
  return settings.quadraturePoints;
}

// The projection's rule; points: the Gauss points per dimension (of the largest 1-D rule).
uq::QuadratureGrid makeQuadrature(const std::vector<uq::PolynomialFamily>& families,
                                  const GpcSettings& settings, std::vector<int>& points) {
  if (settings.quadrature == QuadratureKind::Smolyak) {
    if (settings.sparseLevel < 0)
      throw std::invalid_argument("GpcSystem: sparse level must be >= 0 (0: degree + 1)");
    const uq::SparseQuadrature grid(
        families, settings.sparseLevel > 0 ? settings.sparseLevel : settings.degree + 1,
        settings.sparseSequence);
    points.clear();
    for (int k = 0; k < grid.dimension(); ++k) points.push_back(grid.largestRulePoints(k));
    return grid;
  }
  points = pointsFor(settings, static_cast<int>(families.size()));
  return uq::TensorQuadrature(families, points);
}

const std::shared_ptr<const ParametricModel>& checked(
    const std::shared_ptr<const ParametricModel>& m,
    const std::vector<uq::RandomVariable>& params) {
  if (!m) throw std::invalid_argument("GpcSystem: null model");
  if (static_cast<int>(params.size()) != m->parameterSize())
    throw std::invalid_argument("GpcSystem: " + std::to_string(params.size()) +
                                " random variables for a model with " +
                                std::to_string(m->parameterSize()) + " parameters");
  return m;
}

}  // namespace

GpcSystem::GpcSystem(std::shared_ptr<const ParametricModel> model,
                     std::vector<uq::RandomVariable> parameters,
                     std::vector<UncertainInitialState> initialStates, GpcSettings settings)
    : model_(checked(model, parameters)),
      parameters_(std::move(parameters)),
      initialStates_(std::move(initialStates)),
      settings_(std::move(settings)),
      basis_(germFamilies(parameters_, initialStates_), settings_.degree),
      quadrature_(makeQuadrature(germFamilies(parameters_, initialStates_), settings_, points_)),
      projector_(basis_, quadrature_) {
  std::set<int> seen;
  for (const auto& s : initialStates_) {
    if (s.stateIndex < 0 || s.stateIndex >= model_->stateSize() ||
        !seen.insert(s.stateIndex).second)
      throw std::invalid_argument("GpcSystem: uncertain initial state index " +
                                  std::to_string(s.stateIndex) + " is out of range or repeated");
  }
  parameterNodes_.resize(model_->parameterSize(), quadrature_.size());
  for (int q = 0; q < quadrature_.size(); ++q)
    parameterNodes_.col(q) = parametersAt(quadrature_.nodes().col(q));
}

Eigen::VectorXd GpcSystem::parametersAt(const Eigen::Ref<const Eigen::VectorXd>& germ) const {
  Eigen::VectorXd zeta(model_->parameterSize());
  for (int i = 0; i < zeta.size(); ++i) zeta[i] = parameters_[i].toPhysical(germ[i]);
  return zeta;
}

Eigen::VectorXd GpcSystem::meanParameters() const {
  Eigen::VectorXd zeta(model_->parameterSize());
  for (int i = 0; i < zeta.size(); ++i) zeta[i] = parameters_[i].mean();
  return zeta;
}

Eigen::VectorXd GpcSystem::deterministicCoefficients(
    const Eigen::Ref<const Eigen::VectorXd>& x) const {
  if (x.size() != stateSize()) throw std::invalid_argument("GpcSystem: state has the wrong size");
  Eigen::VectorXd X = Eigen::VectorXd::Zero(expandedSize());
  for (int i = 0; i < stateSize(); ++i) X[index(i, 0)] = x[i];
  return X;
}

Eigen::VectorXd GpcSystem::initialCoefficients(const Eigen::Ref<const Eigen::VectorXd>& x0) const {
  Eigen::VectorXd X = deterministicCoefficients(x0);
  const int dp = static_cast<int>(parameters_.size());
  for (std::size_t l = 0; l < initialStates_.size(); ++l) {
    const auto& s = initialStates_[l];
    // The degree-1 basis term in germ dimension dp + l.
    int term = -1;
    for (int j = 0; j < terms(); ++j) {
      int total = 0;
      for (int k = 0; k < germDimension(); ++k) total += basis_.multiIndices()(j, k);
      if (total == 1 && basis_.multiIndices()(j, dp + static_cast<int>(l)) == 1) term = j;
    }
    X[index(s.stateIndex, 0)] += s.variable.coefficient0();  // x0_i + zeta^0
    if (term >= 0) X[index(s.stateIndex, term)] = s.variable.coefficient1();
  }
  return X;
}

Eigen::VectorXd GpcSystem::mean(const Eigen::Ref<const Eigen::VectorXd>& X) const {
  return coefficients(X).col(0);
}

uq::SobolIndices GpcSystem::sobolIndices(const Eigen::Ref<const Eigen::VectorXd>& X) const {
  return uq::sobolIndices(coefficients(X), basis_);
}

std::vector<std::string> GpcSystem::germNames() const {
  std::vector<std::string> names = model_->parameterNames();
  const std::vector<std::string> states = model_->stateNames();
  for (const UncertainInitialState& s : initialStates_)
    names.push_back("x0:" + states[static_cast<std::size_t>(s.stateIndex)]);
  return names;
}

Eigen::MatrixXd GpcSystem::covariance(const Eigen::Ref<const Eigen::VectorXd>& X) const {
  return uq::expansionCovariance(coefficients(X), basis_.norms());
}

Eigen::MatrixXd GpcSystem::covariance(const Eigen::Ref<const Eigen::VectorXd>& X,
                                      const std::vector<int>& states) const {
  const auto c = coefficients(X);
  Eigen::MatrixXd sub(states.size(), terms());
  for (std::size_t a = 0; a < states.size(); ++a) sub.row(a) = c.row(states[a]);
  return uq::expansionCovariance(sub, basis_.norms());
}

void GpcSystem::requireExpandedSize(int stateSize, const char* who) const {
  if (stateSize != expandedSize())
    throw std::invalid_argument(std::string(who) + ": built for an expanded state of size " +
                                std::to_string(expandedSize()) + ", the problem's state has size " +
                                std::to_string(stateSize));
}

Eigen::VectorXd GpcSystem::stateAt(const Eigen::Ref<const Eigen::VectorXd>& X,
                                   const Eigen::Ref<const Eigen::VectorXd>& germ) const {
  return coefficients(X) * basis_.evaluate(germ);
}

}  // namespace gpcddp::ddp
