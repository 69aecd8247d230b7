#include "gpcddp/ddp/solver_result.hpp"

namespace gpcddp::ddp {

std::string toString(SolverStatus status) {
  switch (status) {
    case SolverStatus::Converged:
      return "converged";
    case SolverStatus::MaxIterations:
      return "max_iterations";
    case SolverStatus::Stalled:
      return "stalled";
    case SolverStatus::Infeasible:
      return "infeasible";
    case SolverStatus::NumericalFailure:
      return "numerical_failure";
  }
  return "unknown";
}

}  // namespace gpcddp::ddp
