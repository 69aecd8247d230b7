#pragma once
// Measurement noise as germs of a receding horizon's gPC system. A cycle resets the expanded
// state to the measured one; with noise the true state given the measurement is
// measured + sigma_i xi_i (xi_i standard normal), and a system that carries these germs after
// the parameters' gets that spread from the same reset (GpcSystem::initialCoefficients: the
// measurement in the mean terms, sigma_i in the first-order term of xi_i).

#include <vector>

#include <Eigen/Core>

#include "gpcddp/ddp/uncertain_initial_state.hpp"

namespace gpcddp::gpc {

/// One Normal(0, sigma_i) initial-state germ per state with sigma_i > 0, in state order
/// (noiseStd: n standard deviations in the states' units, or empty: none). Pass them as the
/// initial states of the cycle's ddp::GpcSystem (with their quadrature points after the
/// parameters').
std::vector<ddp::UncertainInitialState> measurementNoiseStates(const Eigen::VectorXd& noiseStd);

}  // namespace gpcddp::gpc
