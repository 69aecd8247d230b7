#include "gpcddp/gpc/measurement_noise.hpp"

namespace gpcddp::gpc {

std::vector<ddp::UncertainInitialState> measurementNoiseStates(const Eigen::VectorXd& noiseStd) {
  std::vector<ddp::UncertainInitialState> states;
  for (Eigen::Index i = 0; i < noiseStd.size(); ++i)
    if (noiseStd[i] > 0.0)
      states.push_back({static_cast<int>(i), uq::RandomVariable::normal(0.0, noiseStd[i])});
  return states;
}

}  // namespace gpcddp::gpc
