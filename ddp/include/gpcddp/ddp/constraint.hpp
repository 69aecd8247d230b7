#pragma once
// Inequality constraints g(x_k, u_k) <= 0 (any number of rows per knot) with gradients and
// Hessians, handled by the augmented-Lagrangian outer loop of the solver.
//
// Knots: a constraint that depends on the control is imposed at k = 0..N-1 on (x_k, u_k); a
// pure state constraint (dependsOnControl() == false) at k = 1..N on x_k (x_0 is given and
// cannot be changed by the optimizer); u is then a zero vector and gu, guu, gux must be zero.

#include <vector>

#include "gpcddp/ddp/dynamics_model.hpp"

namespace gpcddp::ddp {

struct ConstraintDerivatives {
  ConstraintDerivatives(int count, int n, int m);
  MatrixXd gx;                ///< count x n
  MatrixXd gu;                ///< count x m
  std::vector<MatrixXd> gxx;  ///< one n x n Hessian per row
  std::vector<MatrixXd> guu;  ///< one m x m Hessian per row
  std::vector<MatrixXd> gux;  ///< one m x n mixed Hessian per row
  /// The constraint's own workspace for this knot (a constraint may grow it on its first use
  /// and reuse it after: one per knot, so knots evaluated in parallel never share it).
  std::vector<double> scratch;
};

class Constraint {
 public:
  virtual ~Constraint() = default;

  /// Number of rows of g.
  virtual int count() const = 0;
  virtual bool dependsOnControl() const { return true; }
  /// Throws std::invalid_argument, naming the mismatch, unless the constraint fits a problem with
  /// these sizes (state n, control m, horizon N). OptimalControlProblem::validate calls it, so a
  /// solver is never built over a constraint that would index past its data.
  virtual void checkSizes(int stateSize, int controlSize, int horizon) const {
    (void)stateSize;
    (void)controlSize;
    (void)horizon;
  }

  /// g(x, u) at knot k. Must not allocate.
  virtual void evaluate(int k, const ConstVectorRef& x, const ConstVectorRef& u,
                        VectorRef g) const = 0;
  /// Overwrites every block of d at knot k. Must not allocate. The solver evaluates it at most
  /// once per knot and nominal trajectory (its multiplier updates reuse the result), so it must
  /// depend only on (k, x, u) and the constants refreshed in onNominalTrajectory().
  virtual void derivatives(int k, const ConstVectorRef& x, const ConstVectorRef& u,
                           ConstraintDerivatives& d) const = 0;

  /// Called by the solver each time it accepts a new nominal trajectory (states N+1 columns,
  /// controls N columns), before the derivatives along it are evaluated: a constraint whose
  /// constants depend on the trajectory (e.g. the chance-constraint scaling s(p)) refreshes
  /// them here, and keeps them fixed during the derivatives and the line search that follow.
  virtual void onNominalTrajectory(const ConstMatrixRef& states, const ConstMatrixRef& controls) {
    (void)states;
    (void)controls;
  }
  /// Called instead of onNominalTrajectory for the accepted steps of one solve
  /// (SolverOptions::ConstantsRefresh::EveryStep), i.e. not for a solve's initial nominal nor
  /// for a candidate's check: a constraint may move its constants part of the way towards the
  /// new trajectory's (a relaxed fixed-point iteration, see GpcChanceConstraints). By default
  /// the same as onNominalTrajectory.
  virtual void onNominalStep(const ConstMatrixRef& states, const ConstMatrixRef& controls) {
    onNominalTrajectory(states, controls);
  }
};

}  // namespace gpcddp::ddp
