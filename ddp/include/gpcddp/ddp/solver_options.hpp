#pragma once
// Settings of the constrained DDP solver. Defaults suit the paper's problems.
//
// Termination is by measured first-order tests (see SolverResult):
//   stationarity  ||P grad_U L||_inf <= stationarityTolerance * (1 + |J|), L the augmented-
//                 Lagrangian merit, J the cost (the objective without the penalty, whose
//                 constant terms -lambda^2 / (2 mu) say nothing about the gradient's size), P the
//                 projection onto the control box's tangent cone;
//   feasibility   max_k,i max(g_ki, 0) <= constraintTolerance.

namespace gpcddp::ddp {

struct SolverOptions {
  // --- budgets ---------------------------------------------------------------------------
  int maxIterations = 500;      ///< DDP iterations (backward pass + line search), all outer
  int maxOuterIterations = 30;  ///< augmented-Lagrangian (multiplier) updates + 1
  /// DDP iterations per subproblem: a subproblem that has not reached its stationarity by then
  /// hands over to the multiplier and penalty update (an ill-conditioned subproblem is better
  /// changed than solved).
  int maxInnerIterations = 100;
  /// Wall-clock budget of one solve [s], checked before each DDP iteration; 0: none. A solve
  /// that runs out ends as MaxIterations on its current iterate (with keepFeasibility a feasible
  /// one once it was feasible): a hard real-time budget. Its results then depend on the machine's
  /// speed, so runs with it are not reproducible bit for bit; the experiments leave it at 0.
  double maxWallTime = 0.0;
  /// The anytime rule, for solves on a small budget (a receding horizon): with a positive value,
  /// a solve that spends its budget (iterations or wall time) on an iterate whose violation is
  /// above this returns instead the last nominal it accepted within it, if any (status still
  /// MaxIterations; its gains are those of the last backward pass). 0: off.
  double anytimeTolerance = 0.0;
  // --- first-order tolerances of a Converged result --------------------------------------
  double stationarityTolerance = 1e-6;  ///< relative to 1 + |cost|, see above
  double constraintTolerance = 1e-4;    ///< largest violation max(g, 0) accepted
  // --- inner loop: control-limited DDP -------------------------------------------------
  /// Expand the dynamics to second order (full DDP) where the model provides its Hessian
  /// product (DynamicsModel::hasHessianProduct); else, and when false, Gauss–Newton (iLQR).
  bool secondOrderDynamics = true;
  /// Stationarity (relative, as above) that ends the first inner loop; it shrinks by
  /// innerToleranceDecrease per outer iteration down to stationarityTolerance.
  double innerToleranceInit = 1e-4;
  double innerToleranceDecrease = 0.1;
  // Regularization rho I added to Q_uu (Tassa, Erez & Todorov 2012 schedule: multiplied by a
  // growing factor on failure, shrunk on success and set to 0 below regularizationMin, so that
  // the steps become exact Gauss–Newton steps near the solution).
  double regularizationInit = 0.0;
  double regularizationMin = 1e-8;
  double regularizationMax = 1e10;
  double regularizationFactor = 1.6;
  // Backtracking (Armijo) line search on the merit, against the expected reduction.
  int lineSearchSteps = 12;
  double lineSearchDecrease = 0.5;
  double acceptanceRatio = 1e-4;  ///< accept if actual/expected reduction > this
  /// Once the nominal trajectory is feasible (violation <= constraintTolerance), accept only
  /// steps that keep it so: every later iterate is then a feasible plan, whatever the budget
  /// (for receding-horizon solves warm-started from a feasible plan).
  bool keepFeasibility = false;
  /// When the constraints' trajectory constants (Constraint::onNominalTrajectory, e.g. the
  /// chance constraints' s(p)) are refreshed on the nominal: at every accepted step; after each
  /// augmented-Lagrangian subproblem (constant within it, so that it can converge; the outer
  /// loop then converges to a plan consistent with its own constants); or once per solve, on its
  /// initial nominal (the paper evaluates s(p) once per time step of the receding horizon).
  /// Always also on the initial nominal.
  enum class ConstantsRefresh { EveryStep, EverySubproblem, OncePerSolve };
  ConstantsRefresh refreshConstants = ConstantsRefresh::EveryStep;
  /// Accepted steps whose merit reduction stays below this fraction of 1 + |cost| for
  /// stallIterations iterations in a row end the inner loop as stalled (rounding floor).
  double stallReduction = 1e-13;
  int stallIterations = 3;
  // --- outer loop: augmented Lagrangian, PHR penalty (Birgin & Martinez) ------------------
  double penaltyInit = 10.0;
  double penaltyScale = 10.0;
  double penaltyMax = 1e9;
  double violationDecrease = 0.25;    ///< raise a row's penalty unless its g <= this * previous
  bool useConstraintHessians = true;  ///< include lambda * g_xx terms (else Gauss–Newton only)
  // Evaluate derivatives along the trajectory with oneTBB (the same numbers for any thread
  // count: every knot is evaluated by one thread into its own data).
  bool parallelDerivatives = false;
};

}  // namespace gpcddp::ddp
