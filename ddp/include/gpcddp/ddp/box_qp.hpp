#pragma once
// Box-constrained quadratic program of control-limited DDP (Tassa, Mansard & Todorov 2014):
//   min_du  1/2 du^T H du + q^T du   s.t.  lower <= du <= upper,
// by projected Newton: the Newton step on the free variables (those not clamped at a bound with
// the gradient pushing outwards), a projected Armijo line search, until the free set is stable.
// The factorization of the free block is returned so that the feedback gain can be formed on
// the free subspace only.
//
// To keep every size fixed (no allocation), the free block is factorized as the full m x m
// matrix with the clamped rows and columns replaced by the identity.

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace gpcddp::ddp {

struct BoxQpResult {
  enum class Status { Converged, HessianNotPositiveDefinite, MaxIterations, AllClamped };
  Status status = Status::Converged;
  int iterations = 0;
};

class BoxQpSolver {
 public:
  explicit BoxQpSolver(int size);

  /// x: warm start on entry (clamped into the box), solution on exit. Does not allocate.
  BoxQpResult solve(const Eigen::Ref<const Eigen::MatrixXd>& h,
                    const Eigen::Ref<const Eigen::VectorXd>& q,
                    const Eigen::Ref<const Eigen::VectorXd>& lower,
                    const Eigen::Ref<const Eigen::VectorXd>& upper, Eigen::Ref<Eigen::VectorXd> x);

  /// free()[i] is 1 where variable i was free at the solution, 0 where clamped.
  const Eigen::VectorXd& freeMask() const { return free_; }
  /// Solves H_ff y_f = rhs_f, y_c = 0 with the last factorization (in place). Does not allocate.
  void solveFree(Eigen::Ref<Eigen::MatrixXd> rhs) const;

  int maxIterations = 100;
  double gradientTolerance = 1e-10;
  double minStep = 1e-22;
  double armijo = 0.1;

 private:
  double objective(const Eigen::Ref<const Eigen::MatrixXd>& h,
                   const Eigen::Ref<const Eigen::VectorXd>& q,
                   const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// Cholesky factorization of reduced_ and the inverses of its pivots.
  void factorize();
  int n_;
  Eigen::VectorXd free_, gradient_, direction_, candidate_;
  Eigen::MatrixXd reduced_;
  Eigen::VectorXd pivotInverse_;  // 1 / L_ii of the factorization, for solveFree
  Eigen::Matrix4d inverse4_;      // the reduced Hessian's inverse when n = 4, for solveFree
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace gpcddp::ddp
