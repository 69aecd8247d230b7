#pragma once
// Running cost l(x_k, u_k), k = 0..N-1, and terminal cost phi(x_N), with gradients and Hessians.

#include "gpcddp/ddp/dynamics_model.hpp"

namespace gpcddp::ddp {

/// Gradient and Hessian blocks of a scalar function of (x, u). lux is m x n (d^2 l / du dx).
struct CostDerivatives {
  CostDerivatives(int n, int m)
      : lx(VectorXd::Zero(n)),
        lu(VectorXd::Zero(m)),
        lxx(MatrixXd::Zero(n, n)),
        luu(MatrixXd::Zero(m, m)),
        lux(MatrixXd::Zero(m, n)) {}
  VectorXd lx, lu;
  MatrixXd lxx, luu, lux;
};

class Cost {
 public:
  virtual ~Cost() = default;

  /// Throws std::invalid_argument, naming the mismatch, unless the cost fits a problem with these
  /// sizes (state n, control m, horizon N); called by OptimalControlProblem::validate.
  virtual void checkSizes(int stateSize, int controlSize, int horizon) const {
    (void)stateSize;
    (void)controlSize;
    (void)horizon;
  }
  /// l(x, u) at knot k (0 <= k < N).
  virtual double running(int k, const ConstVectorRef& x, const ConstVectorRef& u) const = 0;
  /// Overwrites every block of d with the derivatives of l at knot k. Must not allocate.
  virtual void runningDerivatives(int k, const ConstVectorRef& x, const ConstVectorRef& u,
                                  CostDerivatives& d) const = 0;
  virtual double terminal(const ConstVectorRef& x) const = 0;
  /// Overwrites d.lx and d.lxx (the control blocks are left zero). Must not allocate.
  virtual void terminalDerivatives(const ConstVectorRef& x, CostDerivatives& d) const = 0;
};

}  // namespace gpcddp::ddp
