#include "gpcddp/ddp/linear_dynamics.hpp"

#include <stdexcept>

namespace gpcddp::ddp {

LinearDynamics::LinearDynamics(MatrixXd a, MatrixXd b, VectorXd c)
    : a_(std::move(a)), b_(std::move(b)), c_(std::move(c)) {
  if (a_.rows() != a_.cols() || b_.rows() != a_.rows() || c_.size() != a_.rows())
    throw std::invalid_argument("LinearDynamics: A must be n x n, B n x m, c of size n");
}

LinearDynamics::LinearDynamics(MatrixXd a, MatrixXd b)
    : LinearDynamics(a, b, VectorXd::Zero(a.rows())) {}

void LinearDynamics::calc(DynamicsData& data, const ConstVectorRef& x,
                          const ConstVectorRef& u) const {
  data.xNext = c_;
  data.xNext.noalias() += a_ * x;
  data.xNext.noalias() += b_ * u;
}

void LinearDynamics::calcDiff(DynamicsData& data, const ConstVectorRef& x,
                              const ConstVectorRef& u) const {
  calc(data, x, u);
  data.fx = a_;
  data.fu = b_;
}

void LinearDynamics::calcHessianProduct(DynamicsData&, const ConstVectorRef&, const ConstVectorRef&,
                                        const ConstVectorRef&, MatrixRef Hxx, MatrixRef Hux,
                                        MatrixRef Huu) const {
  Hxx.setZero();
  Hux.setZero();
  Huu.setZero();
}

}  // namespace gpcddp::ddp
