#pragma once
// x_{k+1} = A x_k + B u_k + c: linear-quadratic test problems and linearized models.

#include "gpcddp/ddp/dynamics_model.hpp"

namespace gpcddp::ddp {

class LinearDynamics final : public DynamicsModel {
 public:
  LinearDynamics(MatrixXd a, MatrixXd b, VectorXd c);
  LinearDynamics(MatrixXd a, MatrixXd b);

  int stateSize() const override { return static_cast<int>(a_.rows()); }
  int controlSize() const override { return static_cast<int>(b_.cols()); }
  void calc(DynamicsData& data, const ConstVectorRef& x, const ConstVectorRef& u) const override;
  void calcDiff(DynamicsData& data, const ConstVectorRef& x,
                const ConstVectorRef& u) const override;
  bool hasHessianProduct() const override { return true; }
  /// Zero: the dynamics are linear.
  void calcHessianProduct(DynamicsData& data, const ConstVectorRef& x, const ConstVectorRef& u,
                          const ConstVectorRef& w, MatrixRef Hxx, MatrixRef Hux,
                          MatrixRef Huu) const override;

 private:
  MatrixXd a_, b_;
  VectorXd c_;
};

}  // namespace gpcddp::ddp
