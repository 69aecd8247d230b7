#pragma once
// A one-state model whose state never moves: it only carries a germ of a chosen family, so that
// a test can set the gPC coefficients of z directly (s(p) estimators against closed forms).
#include "scalar_model.hpp"

namespace gpcddp::testing {

class CarrierModel final : public ScalarModel {
 public:
  CarrierModel() : ScalarModel("p", "z") {}
  void calc(const ddp::ConstVectorRef& x, const ddp::ConstVectorRef&, const ddp::ConstVectorRef&,
            ddp::VectorRef next) const override {
    next = x;
  }
  void calcDiff(const ddp::ConstVectorRef&, const ddp::ConstVectorRef&, const ddp::ConstVectorRef&,
                ddp::MatrixRef fx, ddp::MatrixRef fu, ddp::MatrixRef fz) const override {
    fx.setIdentity();
    fu.setZero();
    fz.setZero();  // a no-op when df/dzeta is not wanted (empty)
  }
};

}  // namespace gpcddp::testing
