#include "gpcddp/ddp/parametric_model.hpp"

#include <stdexcept>

namespace gpcddp::ddp {

void ParametricModel::calcWithDiff(const ConstVectorRef& x, const ConstVectorRef& u,
                                   const ConstVectorRef& zeta, VectorRef xNext, MatrixRef fx,
                                   MatrixRef fu) const {
  Eigen::Map<MatrixXd> notWanted(nullptr, 0, 0);  // df/dzeta is optional
  calc(x, u, zeta, xNext);
  calcDiff(x, u, zeta, fx, fu, notWanted);
}

void ParametricModel::calcDiff(const ConstVectorRef&, const ConstVectorRef&, const ConstVectorRef&,
                               MatrixRef, MatrixRef, MatrixRef) const {
  throw std::logic_error(
      "ParametricModel: this model has no analytic Jacobians (wrap it in NumDiffModel)");
}

void ParametricModel::calcHessianProduct(const ConstVectorRef&, const ConstVectorRef&,
                                         const ConstVectorRef&, const ConstVectorRef&, MatrixRef,
                                         MatrixRef, MatrixRef) const {
  throw std::logic_error("ParametricModel: this model has no second derivatives");
}

FixedParameterDynamics::FixedParameterDynamics(std::shared_ptr<const ParametricModel> model,
                                               VectorXd parameters)
    : model_(std::move(model)), parameters_(std::move(parameters)) {
  if (!model_) throw std::invalid_argument("FixedParameterDynamics: null model");
  if (parameters_.size() != model_->parameterSize())
    throw std::invalid_argument("FixedParameterDynamics: parameter vector has size " +
                                std::to_string(parameters_.size()) + ", model expects " +
                                std::to_string(model_->parameterSize()));
}

std::unique_ptr<DynamicsData> FixedParameterDynamics::createData() const {
  return std::make_unique<DynamicsData>(stateSize(), controlSize());
}

void FixedParameterDynamics::calc(DynamicsData& data, const ConstVectorRef& x,
                                  const ConstVectorRef& u) const {
  model_->calc(x, u, parameters_, data.xNext);
}

void FixedParameterDynamics::calcDiff(DynamicsData& data, const ConstVectorRef& x,
                                      const ConstVectorRef& u) const {
  model_->calcWithDiff(x, u, parameters_, data.xNext, data.fx, data.fu);
}

}  // namespace gpcddp::ddp

namespace gpcddp::ddp {

void FixedParameterDynamics::calcHessianProduct(DynamicsData&, const ConstVectorRef& x,
                                                const ConstVectorRef& u, const ConstVectorRef& w,
                                                MatrixRef Hxx, MatrixRef Hux, MatrixRef Huu) const {
  model_->calcHessianProduct(x, u, parameters_, w, Hxx, Hux, Huu);
}

std::vector<std::string> ParametricModel::controlNames() const {
  std::vector<std::string> names;
  for (int i = 0; i < controlSize(); ++i) {
    std::string name = std::to_string(i);
    name.insert(name.begin(), 'u');  // GCC 12 warns falsely on "u" + std::string
    names.push_back(name);
  }
  return names;
}

std::vector<std::string> ParametricModel::stateUnits() const {
  return std::vector<std::string>(static_cast<std::size_t>(stateSize()));
}

std::vector<std::string> ParametricModel::controlUnits() const {
  return std::vector<std::string>(static_cast<std::size_t>(controlSize()));
}

std::vector<std::string> ParametricModel::parameterUnits() const {
  return std::vector<std::string>(static_cast<std::size_t>(parameterSize()));
}

}  // namespace gpcddp::ddp
