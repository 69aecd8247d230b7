#pragma once
// Settings of the constrained DDP solver. Defaults suit the paper's problems.

namespace gpcddp::ddp {

struct SolverOptions {
  // Inner loop: control-limited DDP (iLQR / Gauss–Newton: no second derivatives of f).
  int maxIterations = 500;              ///< total DDP iterations over all outer iterations
  int maxInnerIterations = 100;         ///< per outer iteration
  double costTolerance = 1e-7;          ///< relative cost change that ends the last inner loop
  double innerToleranceInit = 1e-3;     ///< relative cost change that ends the first inner loop
  double innerToleranceDecrease = 0.1;  ///< factor on the inner tolerance per outer iteration
  double gradientTolerance = 1e-5;  ///< mean_k max_i |k_i| / (|u_i| + 1) that ends an inner loop
  // Regularization rho I added to Q_uu (Tassa, Erez & Todorov 2012 schedule: multiplied by a
  // growing factor on failure, shrunk on success and set to 0 below regularizationMin, so that
  // the steps become exact Newton steps near the solution).
  double regularizationInit = 0.0;
  double regularizationMin = 1e-8;
  double regularizationMax = 1e10;
  double regularizationFactor = 1.6;
  // Backtracking line search on the expected reduction.
  int lineSearchSteps = 12;
  double lineSearchDecrease = 0.5;
  double acceptanceRatio = 1e-4;  ///< accept if actual/expected reduction > this
  /// An accepted step below this raises the regularization instead of lowering it (0: off; it can
  /// help strongly nonlinear problems but can also stall progress, so it is off by default).
  double shortStep = 0.0;
  // Outer loop: augmented Lagrangian with the PHR penalty (Birgin & Martinez).
  int maxOuterIterations = 30;
  double constraintTolerance = 1e-4;  ///< max g allowed at convergence
  double penaltyInit = 10.0;
  double penaltyScale = 10.0;
  double penaltyMax = 1e9;
  double violationDecrease = 0.25;    ///< raise penalty unless violation <= this * previous
  bool useConstraintHessians = true;  ///< include lambda * g_xx terms (else Gauss–Newton only)
  // Evaluate derivatives along the trajectory with oneTBB (bitwise identical for any thread count).
  bool parallelDerivatives = false;
};

}  // namespace gpcddp::ddp
