#include "gpcddp/gpc/gpc_planner.hpp"

namespace gpcddp::gpc {

GpcPlanner::GpcPlanner(GpcProblem problem, const ddp::SolverOptions& options)
    : problem_(std::move(problem)), solver_(problem_.problem(), options) {}

}  // namespace gpcddp::gpc
