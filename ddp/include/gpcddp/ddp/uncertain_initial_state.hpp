#pragma once
// An uncertain initial state: x_i(0) = x0_i + zeta, zeta a random variable (e.g. Normal(0,
// sigma) for a pose known to sigma, or a measurement error). The gPC system gives it a germ
// dimension after the parameters' (gpc/gpc_system.hpp); Monte Carlo draws zeta per realization
// (montecarlo/sample_validation.hpp).

#include "gpcddp/uq/random_variable.hpp"

namespace gpcddp::ddp {

struct UncertainInitialState {
  int stateIndex;               ///< which state (0-based)
  uq::RandomVariable variable;  ///< zeta, in the state's units, added to x0
};

}  // namespace gpcddp::ddp
