#include "gpcddp/ddp/dynamics_model.hpp"

#include <stdexcept>

namespace gpcddp::ddp {

void DynamicsModel::calcHessianProduct(DynamicsData&, const ConstVectorRef&, const ConstVectorRef&,
                                       const ConstVectorRef&, MatrixRef, MatrixRef,
                                       MatrixRef) const {
  throw std::logic_error("DynamicsModel: this model has no second derivatives");
}

}  // namespace gpcddp::ddp
