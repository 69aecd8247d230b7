#pragma once
// A DynamicsModel that forwards every call to another one: tests derive from it to observe or
// alter a single call (count the Jacobian evaluations, hide the Jacobian block structure, ...).
#include <memory>
#include <utility>

#include "gpcddp/ddp/dynamics_model.hpp"

namespace gpcddp::testing {

class ForwardingDynamics : public ddp::DynamicsModel {
 public:
  explicit ForwardingDynamics(std::shared_ptr<const ddp::DynamicsModel> inner)
      : inner_(std::move(inner)) {}
  int stateSize() const override { return inner_->stateSize(); }
  int controlSize() const override { return inner_->controlSize(); }
  std::unique_ptr<ddp::DynamicsData> createData() const override { return inner_->createData(); }
  void calc(ddp::DynamicsData& d, const ddp::ConstVectorRef& x,
            const ddp::ConstVectorRef& u) const override {
    inner_->calc(d, x, u);
  }
  void calcDiff(ddp::DynamicsData& d, const ddp::ConstVectorRef& x,
                const ddp::ConstVectorRef& u) const override {
    inner_->calcDiff(d, x, u);
  }
  bool hasHessianProduct() const override { return inner_->hasHessianProduct(); }
  void calcHessianProduct(ddp::DynamicsData& d, const ddp::ConstVectorRef& x,
                          const ddp::ConstVectorRef& u, const ddp::ConstVectorRef& w,
                          ddp::MatrixRef Hxx, ddp::MatrixRef Hux,
                          ddp::MatrixRef Huu) const override {
    inner_->calcHessianProduct(d, x, u, w, Hxx, Hux, Huu);
  }

 private:
  std::shared_ptr<const ddp::DynamicsModel> inner_;
};

}  // namespace gpcddp::testing
