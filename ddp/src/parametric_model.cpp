#include "gpcddp/ddp/parametric_model.hpp"

#include <stdexcept>

namespace gpcddp::ddp {

struct FixedParameterDynamics::Data final : DynamicsData {
  Data(int n, int m, int p) : DynamicsData(n, m), fzeta(MatrixXd::Zero(n, p)) {}
  MatrixXd fzeta;  // computed by the model alongside fx, fu; unused here
};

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
  return std::make_unique<Data>(stateSize(), controlSize(), model_->parameterSize());
}

void FixedParameterDynamics::calc(DynamicsData& data, const ConstVectorRef& x,
                                  const ConstVectorRef& u) const {
  model_->step(x, u, parameters_, data.xNext);
}

void FixedParameterDynamics::calcDiff(DynamicsData& data, const ConstVectorRef& x,
                                      const ConstVectorRef& u) const {
  auto& d = static_cast<Data&>(data);
  model_->stepWithJacobians(x, u, parameters_, d.xNext, d.fx, d.fu, d.fzeta);
}

}  // namespace gpcddp::ddp
