#pragma once
// The paper's tracking cost (Section II-B):
//   l(x_k, u_k) = 1/2 (x_k - xd_k)^T A (x_k - xd_k) + 1/2 (u_k - u_r)^T R (u_k - u_r),
//   phi(x_N)    = 1/2 (x_N - xd_N)^T A_f (x_N - xd_N),
// A >= 0, A_f >= 0, R > 0 symmetric. The desired trajectory is one column per knot (N+1 columns)
// or a single column used at every knot. The control reference u_r is 0 (the paper's form) unless
// set: e.g. a quadrotor's hover thrust, so that resting at the goal costs nothing.

#include "gpcddp/ddp/cost.hpp"

namespace gpcddp::ddp {

class QuadraticTrackingCost final : public Cost {
 public:
  /// Throws std::invalid_argument on inconsistent sizes or non-symmetric weights.
  QuadraticTrackingCost(MatrixXd a, MatrixXd aFinal, MatrixXd r, MatrixXd desired);

  void calc(CostData& data, int k, const ConstVectorRef& x, const ConstVectorRef& u) const override;
  void calcDiff(CostData& data, int k, const ConstVectorRef& x,
                const ConstVectorRef& u) const override;
  void calcTerminal(CostData& data, const ConstVectorRef& x) const override;
  void calcDiffTerminal(CostData& data, const ConstVectorRef& x) const override;
  /// l(x, u) at knot k and phi(x), without a data object (checks and tests).
  double running(int k, const ConstVectorRef& x, const ConstVectorRef& u) const;
  double terminal(const ConstVectorRef& x) const;

  /// Replaces the desired trajectory (same number of rows; 1 or N+1 columns).
  void setDesired(MatrixXd desired);
  /// Overwrites column k of the desired trajectory in place (no allocation).
  void setDesiredColumn(int k, const ConstVectorRef& x);
  const MatrixXd& desired() const { return desired_; }
  /// A and A_f n x n, R m x m, the desired trajectory one column or at least N + 1.
  void checkSizes(int stateSize, int controlSize, int horizon) const override;
  /// Sets u_r (size m; throws std::invalid_argument otherwise, or on a non-finite entry).
  void setControlReference(VectorXd reference);
  const VectorXd& controlReference() const { return uRef_; }
  const MatrixXd& stateWeight() const { return a_; }
  const MatrixXd& terminalWeight() const { return aFinal_; }
  const MatrixXd& controlWeight() const { return r_; }

 private:
  /// Column of the desired trajectory used at knot k (k = N for the terminal cost).
  Eigen::Index desiredColumn(int k) const { return desired_.cols() == 1 ? 0 : k; }
  /// Weights with no non-zero entry off the diagonal (e.g. the gPC expected cost of a diagonal
  /// A) are applied as their diagonals: the same values, without the n x n products.
  struct Weight {
    explicit Weight(const MatrixXd& m);
    bool diagonal;
    VectorXd entries;  ///< the diagonal, if diagonal
  };
  template <typename Delta>
  static double quadraticForm(const MatrixXd& m, const Weight& w, const Delta& dx);
  template <typename Delta>
  static void gradient(const MatrixXd& m, const Weight& w, const Delta& dx, VectorRef out);

  MatrixXd a_, aFinal_, r_, desired_;
  VectorXd uRef_;
  Weight aWeight_, aFinalWeight_, rWeight_;
};

}  // namespace gpcddp::ddp
