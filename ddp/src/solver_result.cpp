#include "gpcddp/ddp/solver_result.hpp"

namespace gpcddp::ddp {

std::string toString(SolverStatus status) {
  switch (status) {
    case SolverStatus::Converged:
      return "converged";
    case SolverStatus::MaxIterations:
      return "max_iterations";
    case SolverStatus::NoDescent:
      return "no_descent";
    case SolverStatus::Infeasible:
      return "infeasible";
    case SolverStatus::NumericalError:
      return "numerical_error";
  }
  return "unknown";
}

}  // namespace gpcddp::ddp
