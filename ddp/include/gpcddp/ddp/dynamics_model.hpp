#pragma once
// Discrete-time dynamics x_{k+1} = f(x_k, u_k) with Jacobians, split into a model (constant
// description, shared, const) and per-knot data (workspace created once by the model), after
// Crocoddyl's model/data pattern: the solver owns one data object per knot, so evaluations at
// different knots never share scratch memory and can run in parallel.

#include <Eigen/Core>
#include <memory>

#include "gpcddp/ddp/jacobian_blocks.hpp"

namespace gpcddp::ddp {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using ConstVectorRef = Eigen::Ref<const Eigen::VectorXd>;
using ConstMatrixRef = Eigen::Ref<const Eigen::MatrixXd>;
using VectorRef = Eigen::Ref<Eigen::VectorXd>;
using MatrixRef = Eigen::Ref<Eigen::MatrixXd>;

/// Results of one knot's evaluation. Derived models may extend it with their own scratch.
struct DynamicsData {
  DynamicsData(int stateSize, int controlSize)
      : xNext(VectorXd::Zero(stateSize)),
        fx(MatrixXd::Zero(stateSize, stateSize)),
        fu(MatrixXd::Zero(stateSize, controlSize)) {}
  virtual ~DynamicsData() = default;

  VectorXd xNext;  ///< f(x, u)
  MatrixXd fx;     ///< df/dx, n x n
  MatrixXd fu;     ///< df/du, n x m
  /// Zero / c I / dense blocks of fx at this evaluation, if the model knows them (else unknown).
  JacobianBlocks fxBlocks;
};

class DynamicsModel {
 public:
  virtual ~DynamicsModel() = default;

  virtual int stateSize() const = 0;
  virtual int controlSize() const = 0;

  /// Allocates a workspace for one knot (the only allocation a model may make).
  virtual std::unique_ptr<DynamicsData> createData() const {
    return std::make_unique<DynamicsData>(stateSize(), controlSize());
  }

  /// data.xNext = f(x, u); fx, fu and fxBlocks stay untouched (the solver keeps the nominal's
  /// Jacobians in the same data across its line-search rollouts). Must not allocate.
  virtual void calc(DynamicsData& data, const ConstVectorRef& x, const ConstVectorRef& u) const = 0;
  /// data.xNext, data.fx, data.fu at (x, u). Must not allocate.
  virtual void calcDiff(DynamicsData& data, const ConstVectorRef& x,
                        const ConstVectorRef& u) const = 0;

  /// Whether calcHessianProduct() is available. The solver then expands the dynamics to second
  /// order (full DDP: the terms V_x . f_xx, f_ux, f_uu in Q); otherwise it uses the
  /// Gauss–Newton expansion (iLQR).
  virtual bool hasHessianProduct() const { return false; }
  /// The second derivatives of f contracted with a weight vector w (size n):
  ///   Hxx = sum_i w_i d2f_i/dx2 (n x n), Hux = sum_i w_i d2f_i/du dx (m x n),
  ///   Huu = sum_i w_i d2f_i/du2 (m x m),
  /// at (x, u); every entry of the three is written. May use its own scratch in data, but must
  /// not change xNext, fx, fu or fxBlocks. Must not allocate. The default throws
  /// std::logic_error (hasHessianProduct() is false).
  virtual void calcHessianProduct(DynamicsData& data, const ConstVectorRef& x,
                                  const ConstVectorRef& u, const ConstVectorRef& w, MatrixRef Hxx,
                                  MatrixRef Hux, MatrixRef Huu) const;
};

}  // namespace gpcddp::ddp
