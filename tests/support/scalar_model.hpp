#pragma once
// Base of the tests' one-state, one-control, one-parameter models: derived models only give the
// step and its Jacobians.
#include <string>
#include <utility>
#include <vector>

#include "gpcddp/ddp/parametric_model.hpp"

namespace gpcddp::testing {

class ScalarModel : public ddp::ParametricModel {
 public:
  ScalarModel(std::string parameterName, std::string stateName)
      : parameter_(std::move(parameterName)), state_(std::move(stateName)) {}
  int stateSize() const override { return 1; }
  int controlSize() const override { return 1; }
  int parameterSize() const override { return 1; }
  std::vector<std::string> parameterNames() const override { return {parameter_}; }
  std::vector<std::string> stateNames() const override { return {state_}; }

 private:
  std::string parameter_, state_;
};

}  // namespace gpcddp::testing
