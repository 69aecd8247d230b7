#pragma once
// Inequality constraints g(x_k, u_k) <= 0 (any number of rows per knot) with gradients and
// Hessians, handled by the augmented-Lagrangian outer loop of the solver.
//
// Knots: a constraint that depends on the control is imposed at k = 0..N-1 on (x_k, u_k); a
// pure state constraint (dependsOnControl() == false) at k = 1..N on x_k (x_0 is given and
// cannot be changed by the optimizer); u is then a zero vector and gu, guu, gux must be zero.

#include <memory>
#include <vector>

#include "gpcddp/ddp/dynamics_model.hpp"

namespace gpcddp::ddp {

/// One knot's evaluation of a constraint: values and derivatives. Created by the constraint
/// (Constraint::createData), one per knot, owned by the solver; a constraint whose evaluation
/// needs scratch memory derives from it and allocates that scratch here, once, so knots evaluated
/// in parallel never share it (Crocoddyl's model/data split, as for the dynamics).
struct ConstraintData {
  ConstraintData(int count, int n, int m);
  virtual ~ConstraintData() = default;
  VectorXd g;                 ///< count values g(x, u) (calc)
  MatrixXd gx;                ///< count x n (calcDiff, as every block below)
  MatrixXd gu;                ///< count x m
  std::vector<MatrixXd> gxx;  ///< one n x n Hessian per row
  std::vector<MatrixXd> guu;  ///< one m x m Hessian per row
  std::vector<MatrixXd> gux;  ///< one m x n mixed Hessian per row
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

  /// The workspace of one knot for a problem with state size n and control size m (the only
  /// allocation a constraint may make). The default: a ConstraintData of count() rows.
  virtual std::unique_ptr<ConstraintData> createData(int stateSize, int controlSize) const {
    return std::make_unique<ConstraintData>(count(), stateSize, controlSize);
  }
  /// data.g = g(x, u) at knot k; the derivative blocks stay untouched (the solver keeps the
  /// nominal's derivatives in the same data across its line search). Must not allocate.
  virtual void calc(ConstraintData& data, int k, const ConstVectorRef& x,
                    const ConstVectorRef& u) const = 0;
  /// Overwrites every derivative block of data at knot k (not data.g), without relying on a
  /// previous calc() at the same point. Must not allocate. The solver evaluates it at most once
  /// per knot and nominal trajectory (its multiplier updates reuse the result), so it must
  /// depend only on (k, x, u) and the constants refreshed in onNominalTrajectory().
  virtual void calcDiff(ConstraintData& data, int k, const ConstVectorRef& x,
                        const ConstVectorRef& u) const = 0;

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

/// The constraint evaluated once at knot k (values and derivatives) in a data object of its own,
/// sized by x and u. Allocates: for checks, tests and tools, not inside solver iterations.
std::unique_ptr<ConstraintData> evaluateConstraint(const Constraint& constraint, int k,
                                                   const ConstVectorRef& x,
                                                   const ConstVectorRef& u);
/// The values g(x, u) of the constraint at knot k (allocates, as evaluateConstraint).
VectorXd constraintValues(const Constraint& constraint, int k, const ConstVectorRef& x,
                          const ConstVectorRef& u);

}  // namespace gpcddp::ddp
