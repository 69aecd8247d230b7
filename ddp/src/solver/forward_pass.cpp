// Rollouts, the merit of a trajectory and the line search of the constrained DDP solver.
#include <cmath>

#include "gpcddp/ddp/phr_penalty.hpp"
#include "solver_workspace.hpp"

namespace gpcddp::ddp {

bool ConstrainedDdpSolver::rollout(const ConstVectorRef& x0, double alpha, bool closedLoop) {
  Workspace& w = *ws_;
  const OptimalControlProblem& p = problem_;
  w.Xtrial.col(0) = x0;
  for (int k = 0; k < w.horizon; ++k) {
    if (closedLoop) {
      // u = u_nominal + alpha k + K (x - x_nominal), clamped into the box.
      w.u = w.U.col(k);
      w.u.noalias() += alpha * w.feedforward.col(k);
      w.deviation = w.Xtrial.col(k) - w.X.col(k);  // evaluated here: Eigen would allocate it
      w.tmpM.noalias() = w.gains[k] * w.deviation;
      w.u += w.tmpM;
      w.Utrial.col(k) = w.u.cwiseMax(p.controlLower).cwiseMin(p.controlUpper);
    }
    p.dynamics->calc(*w.dynamics[k], w.Xtrial.col(k), w.Utrial.col(k));
    w.Xtrial.col(k + 1) = w.dynamics[k]->xNext;
    if (!w.Xtrial.col(k + 1).allFinite()) return false;
  }
  return true;
}

ConstrainedDdpSolver::Merit ConstrainedDdpSolver::evaluateMerit(bool trial) {
  Workspace& w = *ws_;
  const OptimalControlProblem& p = problem_;
  const MatrixXd& Xm = trial ? w.Xtrial : w.X;
  const MatrixXd& Um = trial ? w.Utrial : w.U;
  MatrixXd& Gm = trial ? w.Gtrial : w.G;
  const int N = w.horizon;
  Merit v;
  for (int k = 0; k <= N; ++k) {
    // The knot's data: calc writes its value only, the nominal's derivatives stay.
    CostData& cost = *w.derivatives[k];
    if (k < N)
      p.cost->calc(cost, k, Xm.col(k), Um.col(k));
    else
      p.cost->calcTerminal(cost, Xm.col(N));
    v.cost += cost.value;
    for (std::size_t c = 0; c < w.constraints.size(); ++c) {
      const int ci = static_cast<int>(c);
      const Constraint& con = *w.constraints[c];
      auto block = Gm.col(k).segment(w.offsets[c], con.count());
      if (!w.activeAt(ci, k)) {
        block.setZero();
        continue;
      }
      ConstraintData& data = *w.constraintData[k][c];
      con.calc(data, k, Xm.col(k), w.controlFor(ci, k, Um));
      block = data.g;
      for (int i = w.offsets[c]; i < w.offsets[c] + con.count(); ++i)
        v.penalty += PhrPenalty::value(w.lambda(i, k), w.mu(i, k), Gm(i, k));
    }
  }
  return v;
}

double ConstrainedDdpSolver::maxViolation(bool trial) const {
  const Workspace& w = *ws_;
  const MatrixXd& Gm = trial ? w.Gtrial : w.G;
  double v = 0.0;
  for (std::size_t c = 0; c < w.constraints.size(); ++c)
    for (int k = 0; k <= w.horizon; ++k) {
      if (!w.activeAt(static_cast<int>(c), k)) continue;
      for (int i = w.offsets[c]; i < w.offsets[c] + w.constraints[c]->count(); ++i)
        v = std::max(v, Gm(i, k));
    }
  return v;
}

void ConstrainedDdpSolver::acceptTrial(Refresh refresh) {
  Workspace& w = *ws_;
  w.X.swap(w.Xtrial);
  w.U.swap(w.Utrial);
  w.G.swap(w.Gtrial);
  // Constants that depend on the trajectory (e.g. the chance constraints' s(p)) are refreshed
  // here and then held fixed through the derivatives and the next line search.
  if (refresh == Refresh::Initial)
    for (const auto& c : w.constraints) c->onNominalTrajectory(w.X, w.U);
  else if (refresh == Refresh::Step)
    for (const auto& c : w.constraints) c->onNominalStep(w.X, w.U);
}

double ConstrainedDdpSolver::lineSearch(const ConstVectorRef& x0, Merit& trialMerit) {
  using Clock = std::chrono::steady_clock;
  Workspace& w = *ws_;
  const SolverOptions& o = options_;
  SolverResult& r = result_;
  const double current = w.merit.total();
  const bool holdFeasibility = o.keepFeasibility && maxViolation(false) <= o.constraintTolerance;
  double alpha = 1.0;
  for (int s = 0; s < o.lineSearchSteps; ++s, alpha *= o.lineSearchDecrease) {
    const auto t0 = Clock::now();
    ++r.timing.rollouts;
    const bool finite = rollout(x0, alpha, true);
    if (finite) trialMerit = evaluateMerit(true);
    r.timing.forwardPass += std::chrono::duration<double>(Clock::now() - t0).count();
    if (!finite || !std::isfinite(trialMerit.total())) continue;
    if (holdFeasibility && maxViolation(true) > o.constraintTolerance) continue;
    // Armijo against the quadratic model's prediction; where the model predicts no decrease
    // (rounding level), any actual decrease is taken.
    const double expected = -(alpha * w.expected1 + alpha * alpha * w.expected2);
    const double actual = current - trialMerit.total();
    if (expected > 0.0 ? actual > o.acceptanceRatio * expected : actual > 0.0) return alpha;
  }
  return 0.0;
}

}  // namespace gpcddp::ddp
