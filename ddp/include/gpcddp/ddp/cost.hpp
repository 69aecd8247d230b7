#pragma once
// Running cost l(x_k, u_k), k = 0..N-1, and terminal cost phi(x_N), with gradients and Hessians.

#include <memory>

#include "gpcddp/ddp/dynamics_model.hpp"

namespace gpcddp::ddp {

/// One knot's evaluation of a cost: its value, gradient and Hessian blocks (lux is m x n,
/// d^2 l / du dx). Created by the cost (Cost::createData), one per knot, owned by the solver; a
/// cost that needs scratch memory derives from it and allocates the scratch here, once.
struct CostData {
  CostData(int n, int m)
      : lx(VectorXd::Zero(n)),
        lu(VectorXd::Zero(m)),
        lxx(MatrixXd::Zero(n, n)),
        luu(MatrixXd::Zero(m, m)),
        lux(MatrixXd::Zero(m, n)) {}
  virtual ~CostData() = default;
  double value = 0.0;  ///< l(x, u) or phi(x) (calc)
  VectorXd lx, lu;     ///< gradient blocks (calcDiff, as the Hessian blocks)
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
  /// The workspace of one knot for state size n and control size m (the only allocation a cost
  /// may make). The default: a CostData.
  virtual std::unique_ptr<CostData> createData(int stateSize, int controlSize) const {
    return std::make_unique<CostData>(stateSize, controlSize);
  }
  /// data.value = l(x, u) at knot k (0 <= k < N); the derivative blocks stay untouched (the
  /// solver keeps the nominal's in the same data across its line search). Must not allocate.
  virtual void calc(CostData& data, int k, const ConstVectorRef& x,
                    const ConstVectorRef& u) const = 0;
  /// Overwrites every derivative block of data with those of l at knot k (not data.value),
  /// without relying on a previous calc() at the same point. Must not allocate.
  virtual void calcDiff(CostData& data, int k, const ConstVectorRef& x,
                        const ConstVectorRef& u) const = 0;
  /// data.value = phi(x), the terminal cost.
  virtual void calcTerminal(CostData& data, const ConstVectorRef& x) const = 0;
  /// Overwrites data.lx and data.lxx with phi's derivatives and sets the control blocks to zero.
  virtual void calcDiffTerminal(CostData& data, const ConstVectorRef& x) const = 0;
};

/// l(x, u) at knot k, or phi(x) for k = horizon (u ignored), through a data object of its own.
/// Allocates: for checks, tests and tools, not inside solver iterations.
double costValue(const Cost& cost, int k, int horizon, const ConstVectorRef& x,
                 const ConstVectorRef& u);

}  // namespace gpcddp::ddp
