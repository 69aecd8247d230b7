#pragma once
// A ParametricModel that forwards everything to another one except calcWithDiff(): the
// base class's default combined call (step + calcDiff) is then what runs.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "gpcddp/ddp/parametric_model.hpp"

namespace gpcddp::testing {

class DefaultCombinedCallModel final : public ddp::ParametricModel {
 public:
  explicit DefaultCombinedCallModel(std::shared_ptr<const ddp::ParametricModel> inner)
      : inner_(std::move(inner)) {}
  int stateSize() const override { return inner_->stateSize(); }
  int controlSize() const override { return inner_->controlSize(); }
  int parameterSize() const override { return inner_->parameterSize(); }
  std::vector<std::string> parameterNames() const override { return inner_->parameterNames(); }
  std::vector<std::string> stateNames() const override { return inner_->stateNames(); }
  void calc(const ddp::ConstVectorRef& x, const ddp::ConstVectorRef& u,
            const ddp::ConstVectorRef& zeta, ddp::VectorRef xNext) const override {
    inner_->calc(x, u, zeta, xNext);
  }
  void calcDiff(const ddp::ConstVectorRef& x, const ddp::ConstVectorRef& u,
                const ddp::ConstVectorRef& zeta, ddp::MatrixRef fx, ddp::MatrixRef fu,
                ddp::MatrixRef fzeta) const override {
    inner_->calcDiff(x, u, zeta, fx, fu, fzeta);
  }

 private:
  std::shared_ptr<const ddp::ParametricModel> inner_;
};

}  // namespace gpcddp::testing
