// The constrained DDP solver's set-up and its two loops: the outer augmented-Lagrangian loop
// (solve) and the inner DDP loop on one subproblem (solveSubproblem), with their tests.
#include "gpcddp/ddp/constrained_ddp_solver.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "solver_workspace.hpp"

namespace gpcddp::ddp {

ConstrainedDdpSolver::Workspace::Workspace(const OptimalControlProblem& p)
    : n(p.stateSize()),
      m(p.controlSize()),
      horizon(p.horizon),
      rows(p.constraintRows()),
      constraints(p.constraints),
      qp(m) {
  int offset = 0;
  for (const auto& c : constraints) {
    offsets.push_back(offset);
    offset += c->count();
  }
  X = Xtrial = anytimeX = MatrixXd::Zero(n, horizon + 1);
  U = Utrial = anytimeU = MatrixXd::Zero(m, horizon);
  G = Gtrial = previousG = MatrixXd::Zero(rows, horizon + 1);
  lambda = MatrixXd::Zero(rows, horizon + 1);
  mu = MatrixXd::Constant(rows, horizon + 1, 1.0);
  for (int k = 0; k < horizon; ++k) dynamics.push_back(p.dynamics->createData());
  for (int k = 0; k <= horizon; ++k) {
    derivatives.push_back(p.cost->createData(n, m));
    constraintData.emplace_back();
    for (const auto& c : constraints) constraintData.back().push_back(c->createData(n, m));
    constraintDerivativesCurrent.emplace_back(constraints.size(), 0);
  }
  gains.assign(horizon, MatrixXd::Zero(m, n));
  feedforward = savedFeedforward = MatrixXd::Zero(m, horizon);
  Vx = Qx = VectorXd::Zero(n);
  Qu = VectorXd::Zero(m);
  Vxx = Qxx = VxxFx = VxxFxT = KtCoupling = MatrixXd::Zero(n, n);
  Quu = QuuReg = MatrixXd::Zero(m, m);
  Qux = coupling = MatrixXd::Zero(m, n);
  VxxFu = MatrixXd::Zero(n, m);
  lowerDu = upperDu = du = VectorXd::Zero(m);
  Hxx = MatrixXd::Zero(n, n);
  Hux = MatrixXd::Zero(m, n);
  Huu = MatrixXd::Zero(m, m);
  costate = costateNext = VectorXd::Zero(n);
  gradientU = VectorXd::Zero(m);
  u = tmpM = zeroControl = VectorXd::Zero(m);
  deviation = VectorXd::Zero(n);
}

ConstrainedDdpSolver::ConstrainedDdpSolver(OptimalControlProblem problem, SolverOptions options)
    : problem_(std::move(problem)), options_(options) {
  problem_.validate();
  ws_ = std::make_unique<Workspace>(problem_);
  const int n = ws_->n, m = ws_->m, N = ws_->horizon, rows = ws_->rows;
  result_.states = MatrixXd::Zero(n, N + 1);
  result_.controls = MatrixXd::Zero(m, N);
  result_.gains.assign(N, MatrixXd::Zero(m, n));
  result_.feedforward = MatrixXd::Zero(m, N);
  result_.multipliers = MatrixXd::Zero(rows, N + 1);
  result_.penalties = MatrixXd::Zero(rows, N + 1);
  result_.costHistory.reserve(options_.maxIterations + 2);
}

ConstrainedDdpSolver::~ConstrainedDdpSolver() = default;

void ConstrainedDdpSolver::warmStartMultipliers(const ConstMatrixRef& multipliers,
                                                const ConstMatrixRef& penalties) {
  if (multipliers.rows() != ws_->rows || multipliers.cols() != ws_->horizon + 1 ||
      penalties.rows() != ws_->rows || penalties.cols() != ws_->horizon + 1)
    throw std::invalid_argument("warmStartMultipliers: expected rows x (N+1) matrices");
  if (!multipliers.allFinite() || !penalties.allFinite())
    throw std::invalid_argument("warmStartMultipliers: multipliers and penalties must be finite");
  ws_->lambda = multipliers.cwiseMax(0.0);
  ws_->mu = penalties.cwiseMax(std::numeric_limits<double>::min()).cwiseMin(options_.penaltyMax);
  ws_->warmMultipliers = true;
}

void ConstrainedDdpSolver::increaseRegularization() {
  Workspace& w = *ws_;
  const SolverOptions& o = options_;
  w.regularizationStep =
      std::max(o.regularizationFactor, w.regularizationStep * o.regularizationFactor);
  w.regularization = std::max(o.regularizationMin, w.regularization * w.regularizationStep);
}

void ConstrainedDdpSolver::decreaseRegularization() {
  Workspace& w = *ws_;
  const SolverOptions& o = options_;
  w.regularizationStep =
      std::min(1.0 / o.regularizationFactor, w.regularizationStep / o.regularizationFactor);
  w.regularization *= w.regularizationStep;
  if (w.regularization < o.regularizationMin) w.regularization = 0.0;
}

double ConstrainedDdpSolver::violationOf(const ConstVectorRef& x0, const ConstMatrixRef& controls) {
  Workspace& w = *ws_;
  const int N = w.horizon;
  if (x0.size() != w.n || controls.rows() != w.m || controls.cols() != N)
    throw std::invalid_argument("violationOf: x0 must have n entries and the controls m x N");
  w.Utrial = controls.cwiseMax(problem_.controlLower.replicate(1, N))
                 .cwiseMin(problem_.controlUpper.replicate(1, N));
  if (!w.Utrial.allFinite() || !rollout(x0, 0.0, false))
    return std::numeric_limits<double>::infinity();
  for (const auto& c : w.constraints) c->onNominalTrajectory(w.Xtrial, w.Utrial);
  evaluateMerit(true);
  return maxViolation(true);
}

const MatrixXd& ConstrainedDdpSolver::candidateStates() const {
  return ws_->Xtrial;
}

void ConstrainedDdpSolver::rememberAnytime() {
  Workspace& w = *ws_;
  if (options_.anytimeTolerance <= 0.0 || maxViolation(false) > options_.anytimeTolerance) return;
  w.anytimeX = w.X;
  w.anytimeU = w.U;
  w.hasAnytime = true;
}

const SolverResult& ConstrainedDdpSolver::finish(SolverStatus status) {
  Workspace& w = *ws_;
  // The anytime rule: a budget spent outside the tolerance returns the last nominal within it.
  if (status == SolverStatus::MaxIterations && w.hasAnytime &&
      maxViolation(false) > options_.anytimeTolerance) {
    w.X = w.anytimeX;
    w.U = w.anytimeU;
    w.merit = evaluateMerit(false);
    if (linearize(true)) result_.stationarity = stationarity();
  }
  SolverResult& r = result_;
  r.status = status;
  r.states = w.X;
  r.controls = w.U;
  for (int k = 0; k < w.horizon; ++k) r.gains[k] = w.gains[k];
  r.feedforward = w.feedforward;
  r.multipliers = w.lambda;
  r.penalties = w.mu;
  r.cost = w.merit.cost;
  r.merit = w.merit.total();
  r.relativeStationarity = r.stationarity / (1.0 + std::abs(r.cost));
  r.maxViolation = maxViolation(false);
  r.wallTime = std::chrono::duration<double>(std::chrono::steady_clock::now() - w.start).count();
  return r;
}

bool ConstrainedDdpSolver::backwardPassWithFallback() {
  // Far from a solution (large multipliers, large violations) the exact expansion can be very
  // indefinite: the Gauss–Newton one at the same regularization is then a better step than the
  // exact one at a much larger regularization.
  if (ws_->secondOrder && backwardPass(true)) return true;
  return backwardPass(false);
}

bool ConstrainedDdpSolver::regularizedBackwardPass() {
  Workspace& w = *ws_;
  bool ok = backwardPassWithFallback();
  while (!ok && w.regularization < options_.regularizationMax) {
    increaseRegularization();
    ok = backwardPassWithFallback();
  }
  return ok;
}

ConstrainedDdpSolver::Confirmation ConstrainedDdpSolver::firstIterateStationary(double tolerance) {
  Workspace& w = *ws_;
  // The Newton step on the tangent cone of the box: where the box's own step is cut short by
  // the bounds (a goal out of reach), its predicted decrease would be as small as the gradient
  // relative to the huge cost; the cone's is the decrease the model sees if the controls could
  // move, zero at a first-order point (the projected gradient zero) as the box's is.
  const double regularization = w.regularization, step = w.regularizationStep;
  w.savedFeedforward = w.feedforward;
  w.tangentCone = true;
  const bool ok = regularizedBackwardPass();
  w.tangentCone = false;
  const double predictedDecrease = -(w.expected1 + w.expected2);
  // The iteration's own backward pass starts from where this one did.
  w.regularization = regularization;
  w.regularizationStep = step;
  w.feedforward = w.savedFeedforward;
  if (!ok) return Confirmation::NoBackwardPass;
  return predictedDecrease <= tolerance * w.merit.scale() ? Confirmation::Stationary
                                                          : Confirmation::NotStationary;
}

ConstrainedDdpSolver::InnerOutcome ConstrainedDdpSolver::solveSubproblem(const ConstVectorRef& x0,
                                                                         int outer,
                                                                         double tolerance) {
  Workspace& w = *ws_;
  const SolverOptions& o = options_;
  SolverResult& r = result_;
  int stalledSteps = 0;
  for (int inner = 0;; ++inner) {
    // A nominal the solve started from is confirmed by the model.
    if (r.stationarity <= tolerance * w.merit.scale()) {
      if (w.stepAccepted) return InnerOutcome::Stationary;
      const Confirmation c = firstIterateStationary(tolerance);
      if (c == Confirmation::Stationary) return InnerOutcome::Stationary;
      if (c == Confirmation::NoBackwardPass) return InnerOutcome::Stalled;
    }
    if (r.iterations >= o.maxIterations) return InnerOutcome::Budget;
    if (o.maxWallTime > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - w.start).count() >=
            o.maxWallTime)
      return InnerOutcome::Budget;
    if (inner >= o.maxInnerIterations) return InnerOutcome::InnerBudget;
    // Backward pass, raising the regularization until Q_uu is positive definite.
    if (!regularizedBackwardPass()) return InnerOutcome::Stalled;
    ++r.iterations;
    Merit trial;
    const double alpha = lineSearch(x0, trial);
    IterationInfo info;
    info.iteration = r.iterations;
    info.outerIteration = outer;
    info.regularization = w.regularization;
    info.expectedReduction = -(alpha * w.expected1 + alpha * alpha * w.expected2);
    if (alpha > 0.0) {
      const double reduction = w.merit.total() - trial.total();
      acceptTrial(o.refreshConstants == SolverOptions::ConstantsRefresh::EveryStep ? Refresh::Step
                                                                                   : Refresh::None);
      w.merit = evaluateMerit(false);  // the constraints' constants may have changed
      if (!std::isfinite(w.merit.total()) || !linearize(true))
        return InnerOutcome::NumericalFailure;
      w.stepAccepted = true;
      rememberAnytime();
      r.stationarity = stationarity();
      decreaseRegularization();
      r.costHistory.push_back(w.merit.cost);
      stalledSteps = reduction <= o.stallReduction * w.merit.scale() ? stalledSteps + 1 : 0;
      info.stepSize = alpha;
    } else {
      increaseRegularization();
    }
    info.cost = w.merit.cost;
    info.merit = w.merit.total();
    info.maxViolation = maxViolation(false);
    info.stationarity = r.stationarity;
    if (callback_) callback_(info);
    if (stalledSteps >= o.stallIterations || w.regularization >= o.regularizationMax)
      return InnerOutcome::Stalled;
  }
}

const SolverResult& ConstrainedDdpSolver::solve(const ConstVectorRef& x0,
                                                const ConstMatrixRef& initialControls) {
  Workspace& w = *ws_;
  const SolverOptions& o = options_;
  SolverResult& r = result_;
  const int N = w.horizon;
  if (x0.size() != w.n) throw std::invalid_argument("solve: x0 has the wrong size");
  if (initialControls.rows() != w.m || initialControls.cols() != N)
    throw std::invalid_argument("solve: initial controls must be m x N");
  w.start = std::chrono::steady_clock::now();
  r.costHistory.clear();
  r.iterations = r.outerIterations = 0;
  r.stationarity = std::numeric_limits<double>::infinity();
  r.timing = SolverTiming{};
  if (!w.warmMultipliers) {
    w.lambda.setZero();
    w.mu.setConstant(o.penaltyInit);
  }
  w.warmMultipliers = false;
  w.hasAnytime = false;
  w.stepAccepted = false;
  w.secondOrder = o.secondOrderDynamics && problem_.dynamics->hasHessianProduct();
  w.previousG.setZero();
  w.regularization = o.regularizationInit;
  w.regularizationStep = 1.0;
  w.feedforward.setZero();
  for (auto& K : w.gains) K.setZero();

  // The initial nominal trajectory: the initial controls, clamped, rolled out open loop.
  w.Utrial = initialControls.cwiseMax(problem_.controlLower.replicate(1, N))
                 .cwiseMin(problem_.controlUpper.replicate(1, N));
  const bool finiteStart = w.Utrial.allFinite() && rollout(x0, 0.0, false);
  // Refreshed at every step: the initial nominal is a step too (a constraint that relaxes its
  // constants moves them from where they are, e.g. from a Gaussian s(p) towards a Monte Carlo
  // one: a continuation); otherwise the solve starts from the initial nominal's own constants.
  acceptTrial(o.refreshConstants == SolverOptions::ConstantsRefresh::EveryStep ? Refresh::Step
                                                                               : Refresh::Initial);
  w.merit = Merit{NAN, 0.0};
  if (!finiteStart) return finish(SolverStatus::NumericalFailure);
  w.merit = evaluateMerit(false);
  if (!std::isfinite(w.merit.total()) || !linearize(true))
    return finish(SolverStatus::NumericalFailure);
  r.stationarity = stationarity();
  r.costHistory.push_back(w.merit.cost);
  w.hasAnytime = false;
  rememberAnytime();

  // Outer loop: each subproblem is solved to a stationarity that tightens with the outer
  // iterations (the multipliers are still wrong early on), down to the final tolerance.
  double tolerance = w.rows == 0 ? o.stationarityTolerance
                                 : std::max(o.stationarityTolerance, o.innerToleranceInit);
  double previousViolation = std::numeric_limits<double>::infinity();
  SolverStatus status = SolverStatus::MaxIterations;
  for (int outer = 0; outer < o.maxOuterIterations; ++outer) {
    r.outerIterations = outer + 1;
    const InnerOutcome outcome = solveSubproblem(x0, outer, tolerance);
    if (outcome == InnerOutcome::NumericalFailure) return finish(SolverStatus::NumericalFailure);
    // The violation under the constants the subproblem was solved with (the infeasibility test
    // compares like with like); the refresh below may move it.
    const double solvedViolation = maxViolation(false);
    if (o.refreshConstants == SolverOptions::ConstantsRefresh::EverySubproblem && w.rows > 0) {
      // The subproblem's nominal gets its own constants: merit, violation and derivatives anew.
      for (const auto& c : w.constraints) c->onNominalTrajectory(w.X, w.U);
      w.merit = evaluateMerit(false);
      if (!std::isfinite(w.merit.total()) || !linearize(true))
        return finish(SolverStatus::NumericalFailure);
      r.stationarity = stationarity();
    }
    const double violation = maxViolation(false);
    const bool feasible = violation <= o.constraintTolerance;
    // The solve's initial nominal, confirmed as in the inner loop (at the final tolerance).
    const bool stationary = feasible &&
                            r.stationarity <= o.stationarityTolerance * w.merit.scale() &&
                            (w.stepAccepted || firstIterateStationary(o.stationarityTolerance) ==
                                                   Confirmation::Stationary);
    if (feasible && stationary) {
      status = SolverStatus::Converged;
      break;
    }
    if (outcome == InnerOutcome::Budget) {
      status = SolverStatus::MaxIterations;
      break;
    }
    if (outcome == InnerOutcome::Stalled && feasible && tolerance <= o.stationarityTolerance) {
      status = SolverStatus::Stalled;
      break;
    }
    tolerance = std::max(o.stationarityTolerance, tolerance * o.innerToleranceDecrease);
    const bool canRaise = updateMultipliers(outer);
    if (!feasible && !canRaise && solvedViolation >= previousViolation) {
      status = SolverStatus::Infeasible;
      break;
    }
    previousViolation = violation;
    // The same nominal under the new multipliers and penalties: only the penalty terms change.
    w.merit = evaluateMerit(false);
    if (!std::isfinite(w.merit.total()) || !linearize(false))
      return finish(SolverStatus::NumericalFailure);
    r.stationarity = stationarity();
    w.regularization = o.regularizationInit;
    w.regularizationStep = 1.0;
  }
  return finish(status);
}

}  // namespace gpcddp::ddp
