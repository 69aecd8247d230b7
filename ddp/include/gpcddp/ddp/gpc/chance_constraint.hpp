#pragma once
// Chance constraints P[z_k outside obstacle] >= p for circular (2-D) or spherical (3-D)
// obstacles, made deterministic with the confidence region of the gPC state (paper, Sec. IV-A):
//   G = (r_c + rho)^2 - ||zbar - z_c||^2 <= 0,   rho = sqrt(s(p) lambda_max(Sigma) + eps^2),
// zbar, Sigma the mean and covariance of the position z from the coefficients X. One row per
// obstacle; a pure state constraint (knots 1..N).
//
// Derivatives with respect to X are analytic: d lambda_max = v^T dSigma v and the second-order
// term 2 sum_k (v^T dSigma u_k)^2 / (lambda_max - lambda_k) from the eigenvector derivative
// (Nelson 1976). Degenerate cases:
//  * Sigma = 0 (right after an MPC reset) and sqrt at 0: eps > 0 (default 1e-4, in the position's
//    units) keeps rho smooth with bounded derivatives; it only ever enlarges the region, by at
//    most eps, so the constraint stays conservative.
//  * repeated largest eigenvalue: lambda_max is not differentiable there; the gradient uses the
//    solver's eigenvector (a valid subgradient) and each gap lambda_max - lambda_k is floored at
//    gapFloor * max(lambda_max, eps^2 / s), which bounds the Hessian.
// s(p) per knot is a constant during each derivative evaluation and line search: it is refreshed
// from the ConfidenceScaling source each time the solver accepts a new nominal trajectory.

#include <memory>
#include <vector>

#include "gpcddp/ddp/constraint.hpp"
#include "gpcddp/ddp/gpc/confidence_scaling.hpp"
#include "gpcddp/ddp/gpc/gpc_system.hpp"

namespace gpcddp::ddp {

struct BallObstacle {
  Eigen::VectorXd center;  ///< 2 or 3 coordinates
  double radius = 0.0;
};

class GpcChanceConstraints final : public Constraint {
 public:
  static constexpr int kMaxDimension = 3;

  /// positions: state indices of z (2 or 3); horizon: N (s(p) has N+1 entries).
  GpcChanceConstraints(std::shared_ptr<const GpcSystem> system, std::vector<int> positions,
                       std::vector<BallObstacle> obstacles, double probability,
                       std::shared_ptr<ConfidenceScaling> scaling, int horizon,
                       double epsilon = 1e-4);

  int count() const override { return static_cast<int>(obstacles_.size()); }
  bool dependsOnControl() const override { return false; }
  void evaluate(int k, const ConstVectorRef& X, const ConstVectorRef& u,
                VectorRef g) const override;
  void derivatives(int k, const ConstVectorRef& X, const ConstVectorRef& u,
                   ConstraintDerivatives& d) const override;
  void onNominalTrajectory(const ConstMatrixRef& states, const ConstMatrixRef& controls) override;

  /// s(p) per knot from the last refresh.
  const Eigen::VectorXd& scalingPerKnot() const { return s_; }
  /// Sets s(p) for every knot (e.g. in tests), until the next refresh.
  void setScaling(const Eigen::VectorXd& s);
  /// The confidence radius rho at knot k for expanded state X.
  double confidenceRadius(int k, const ConstVectorRef& X) const;
  const std::vector<BallObstacle>& obstacles() const { return obstacles_; }
  const std::vector<int>& positions() const { return positions_; }
  double probability() const { return probability_; }
  /// Relative floor on the eigenvalue gaps in the Hessian (see the header comment).
  double gapFloor = 1e-2;

 private:
  std::shared_ptr<const GpcSystem> system_;
  std::vector<int> positions_;
  std::vector<BallObstacle> obstacles_;
  double probability_;
  std::shared_ptr<ConfidenceScaling> scaling_;
  double epsilon_;
  Eigen::VectorXd s_;
};

}  // namespace gpcddp::ddp
