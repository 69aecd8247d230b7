#pragma once
// The constrained DDP solver's state between its steps, sized once in the constructor: the
// nominal and trial trajectories, their constraint values, the multipliers and penalties, the
// per-knot derivatives, and the backward pass's scratch. Private to the solver's sources.

#include <chrono>
#include <memory>
#include <vector>

#include "gpcddp/ddp/box_qp.hpp"
#include "gpcddp/ddp/constrained_ddp_solver.hpp"

namespace gpcddp::ddp {

struct ConstrainedDdpSolver::Workspace {
  explicit Workspace(const OptimalControlProblem& p);

  /// Whether constraint c is imposed at knot k (control constraints at 0..N-1, pure state
  /// constraints at 1..N: x_0 is given).
  bool activeAt(int c, int k) const {
    return constraints[c]->dependsOnControl() ? k < horizon : k >= 1;
  }
  /// The control argument of constraint c at knot k of trajectory U (zero for state constraints
  /// and at the terminal knot).
  ConstVectorRef controlFor(int c, int k, const MatrixXd& Um) const {
    return constraints[c]->dependsOnControl() && k < horizon ? ConstVectorRef(Um.col(k))
                                                             : ConstVectorRef(zeroControl);
  }

  int n, m, horizon, rows;
  std::vector<std::shared_ptr<Constraint>> constraints;
  std::vector<int> offsets;  // first row of each constraint

  // Trajectories: nominal (X, U, G) and the line search's trial (Xtrial, Utrial, Gtrial).
  MatrixXd X, U, G, Xtrial, Utrial, Gtrial;
  // Augmented Lagrangian: multipliers and penalties per row and knot; G at the last update.
  MatrixXd lambda, mu, previousG;
  bool warmMultipliers = false;
  // The last nominal within SolverOptions::anytimeTolerance (the anytime rule).
  MatrixXd anytimeX, anytimeU;
  bool hasAnytime = false;
  Merit merit;  // of the nominal with the current multipliers and penalties
  // Whether the solve has accepted a step yet: its initial nominal's first-order test is
  // confirmed by the backward pass's predicted decrease (firstIterateStationary).
  bool stepAccepted = false;
  // The backward pass's QP on the tangent cone of the control box (firstIterateStationary), and
  // what it leaves as the next QP's warm start and regularization.
  bool tangentCone = false;
  MatrixXd savedFeedforward;

  // Derivatives along the nominal.
  std::vector<std::unique_ptr<DynamicsData>> dynamics;  // knots 0..N-1
  // The cost's data per knot, 0..N: its derivatives are augmented with the constraints' PHR
  // penalty in place (linearize), its value is the last calc's.
  std::vector<std::unique_ptr<CostData>> derivatives;
  std::vector<std::vector<std::unique_ptr<ConstraintData>>> constraintData;  // [knot][constraint]
  std::vector<std::vector<char>> constraintDerivativesCurrent;  // calcDiff evaluated along it

  // Backward pass: gains, feedforward, expected reduction, regularization.
  std::vector<MatrixXd> gains;
  MatrixXd feedforward;
  double expected1 = 0.0, expected2 = 0.0;  // sum k^T Q_u, sum k^T Q_uu k / 2
  double regularization = 0.0, regularizationStep = 1.0;
  VectorXd Vx, Qx, Qu;
  MatrixXd Vxx, Qxx, Quu, QuuReg, Qux, VxxFx, VxxFxT, VxxFu, coupling, KtCoupling;
  VectorXd lowerDu, upperDu, du;
  bool secondOrder = false;  // the dynamics' second-order terms enter Q
  MatrixXd Hxx, Hux, Huu;    // their Hessian product with V_x
  BoxQpSolver qp;

  // Adjoint recursion of the stationarity test.
  VectorXd costate, costateNext, gradientU;

  // Rollouts.
  VectorXd u, deviation, tmpM, zeroControl;

  std::chrono::steady_clock::time_point start;
};

}  // namespace gpcddp::ddp
