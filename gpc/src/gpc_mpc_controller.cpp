#include "gpcddp/gpc/gpc_mpc_controller.hpp"

#include "gpcddp/ddp/constrained_ddp_solver.hpp"

namespace gpcddp::gpc {

ddp::SolverOptions recedingHorizonSolverOptions() {
  ddp::SolverOptions o;
  o.refreshConstants = ddp::SolverOptions::ConstantsRefresh::OncePerSolve;
  return o;
}

ddp::SolverResult planBeforeStart(GpcProblem& problem, const VectorXd& x0, const MatrixXd& controls,
                                  ddp::SolverOptions solver, int maxIterations) {
  solver.maxIterations = maxIterations;
  solver.refreshConstants = ddp::SolverOptions::ConstantsRefresh::EveryStep;
  ddp::ConstrainedDdpSolver ddp(problem.problem(), solver);
  return ddp.solve(problem.system().initialCoefficients(x0), controls);
}

namespace {
// The gPC reset: mean := measurement, higher coefficients := 0, or the initial-state germs'
// terms (measurement noise).
mpc::ResetPolicy gpcReset(std::shared_ptr<const ddp::GpcSystem> system) {
  return [system = std::move(system)](const VectorXd& measured, VectorXd& X0) {
    X0 = system->initialCoefficients(measured);
  };
}
}  // namespace

GpcMpcController::GpcMpcController(GpcProblem problem, const ddp::SolverOptions& solver,
                                   const MatrixXd& initialControls, const MatrixXd& safeControls,
                                   const mpc::RecedingHorizonOptions& cycle,
                                   const ddp::SolverResult* initialPlan)
    : problem_(std::move(problem)),
      loop_(problem_.problem(), solver, gpcReset(problem_.systemPointer()), initialControls,
            safeControls, cycle, initialPlan) {}

}  // namespace gpcddp::gpc
