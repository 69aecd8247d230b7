#pragma once
// Chance constraints P[z_k outside obstacle] >= p for circular (2-D) or spherical (3-D)
// obstacles, made deterministic with the confidence region of the gPC state (paper, Sec. IV-A):
//   G = r_c + rho - ||zbar - z_c|| <= 0,   rho = sqrt(s(p) l(Sigma) + eps^2)
// (or the paper's squared form (r_c + rho)^2 - ||zbar - z_c||^2, see ObstacleForm),
// zbar, Sigma the mean and covariance of the position z from the coefficients X, and l(Sigma) the
// paper's lambda_max(Sigma) or, by default, a smooth upper bound of it: the Schatten p-norm
//   l_p(Sigma) = (sum_i lambda_i^p)^(1/p),  lambda_max <= l_p <= dim^(1/p) lambda_max
// (p = 8: at most 9 % (2-D) / 15 % (3-D) above lambda_max, i.e. 4.4 % / 7.1 % in radius, and only
// where Sigma is nearly isotropic; exact where one direction dominates). lambda_max is not
// differentiable where its eigenvalue is repeated, which the robot's position covariance passes
// through (along-track and cross-track spread crossing); its floored Hessian there does not
// belong to any function and stalled the solver's line searches, where l_p is twice
// continuously differentiable and its derivatives are exact. One row per obstacle; a pure state
// constraint (knots 1..N).
//
// Derivatives with respect to X are analytic, through the spectral-function calculus
// (Lewis 1996): d l = sum_i g_i v_i^T dSigma v_i, and the Hessian from the second derivatives of
// l in the eigenvalues and its divided differences (for lambda_max these are Nelson's (1976)
// eigenvector terms 2 (v^T dSigma u_k)^2 / (lambda_max - lambda_k)). Degenerate cases:
//  * Sigma = 0 (right after an MPC reset) and sqrt at 0: eps > 0 (default 1e-4, in the position's
//    units) keeps rho smooth with bounded derivatives; it only ever enlarges the region, by at
//    most eps, so the constraint stays conservative.
//  * lambda_max with a repeated largest eigenvalue: the gradient uses the solver's eigenvector
//    (a valid subgradient) and each gap lambda_max - lambda_k is floored at
//    gapFloor * max(lambda_max, eps^2 / s), which bounds the Hessian.
// s(p) per knot is a constant during each derivative evaluation and line search: it is refreshed
// from the ConfidenceScaling source each time the solver accepts a new nominal trajectory. The
// derivatives leave out ds/dX, so refreshing at every step is a fixed-point iteration on s; with
// a Monte Carlo s(p) it cycled or stalled on some layouts and seeds. A relaxation beta < 1 moves
// s at each accepted step (onNominalStep) only the fraction beta of the way to the new
// trajectory's value; the fixed points are the same (s = s(p) of the plan), reached without the
// jumps. A solve's initial nominal and a candidate's check (onNominalTrajectory) take the fresh
// values.

#include <memory>
#include <vector>

#include "gpcddp/ddp/constraint.hpp"
#include "gpcddp/ddp/gpc/confidence_scaling.hpp"
#include "gpcddp/ddp/gpc/gpc_system.hpp"

namespace gpcddp::ddp {

/// How an obstacle row measures the clearance: the paper's squared form
/// (r_c + rho)^2 - ||zbar - z_c||^2, or the distance form r_c + rho - ||zbar - z_c|| (the same
/// zero set; in metres, linear in rho and in the distance, so that large spreads and deep
/// violations do not dominate the penalty with their fourth powers; the default).
enum class ObstacleForm { Squared, Distance };

struct BallObstacle {
  Eigen::VectorXd center;  ///< 2 or 3 coordinates
  double radius = 0.0;
};

/// The obstacles with every radius grown by margin [m] (e.g. a solver's constraint tolerance,
/// so that an accepted violation does not reach inside the true obstacle).
inline std::vector<BallObstacle> inflatedObstacles(std::vector<BallObstacle> obstacles,
                                                   double margin) {
  for (auto& o : obstacles) o.radius += margin;
  return obstacles;
}

class GpcChanceConstraints final : public Constraint {
 public:
  static constexpr int kMaxDimension = 3;
  /// Order p of the Schatten-norm bound of lambda_max used by default; 0 selects lambda_max.
  static constexpr int kDefaultBoundOrder = 8, kMaxBoundOrder = 32;
  /// Added to ||zbar - z_c||^2 in the distance form (m^2): differentiable at the centre.
  static constexpr double kDistanceSmoothing = 1e-12;

  /// positions: state indices of z (1 to 3). The horizon is the problem's: s(p) has one entry
  /// per knot of the trajectories it is refreshed on, chi2inv(p, dim) at every knot before the
  /// first refresh.
  GpcChanceConstraints(std::shared_ptr<const GpcSystem> system, std::vector<int> positions,
                       std::vector<BallObstacle> obstacles, double probability,
                       std::shared_ptr<ConfidenceScaling> scaling, double epsilon = 1e-4);

  int count() const override { return static_cast<int>(obstacles_.size()); }
  bool dependsOnControl() const override { return false; }
  /// A ConstraintData with the Hessian's scratch (calcDiff refuses data made otherwise).
  std::unique_ptr<ConstraintData> createData(int stateSize, int controlSize) const override;
  void calc(ConstraintData& data, int k, const ConstVectorRef& X,
            const ConstVectorRef& u) const override;
  void calcDiff(ConstraintData& data, int k, const ConstVectorRef& X,
                const ConstVectorRef& u) const override;
  /// The problem's state is the system's expanded one, n(K+1); s(p), if set, has N + 1 entries.
  void checkSizes(int stateSize, int controlSize, int horizon) const override;
  void onNominalTrajectory(const ConstMatrixRef& states, const ConstMatrixRef& controls) override;
  /// s += beta (s(p) of states - s): see the header comment.
  void onNominalStep(const ConstMatrixRef& states, const ConstMatrixRef& controls) override;
  /// beta in (0, 1]; 1 (default): every step takes the fresh s(p). Throws std::invalid_argument
  /// outside that range.
  void setScalingRelaxation(double beta);
  double scalingRelaxation() const { return relaxation_; }

  /// s(p) per knot from the last refresh or setScaling (empty before either).
  const Eigen::VectorXd& scalingPerKnot() const { return s_; }
  void setForm(ObstacleForm form);
  ObstacleForm form() const { return form_; }
  /// The bound of lambda_max in the radius: 0 for lambda_max itself, or p in 2..kMaxBoundOrder
  /// for the Schatten p-norm; throws std::invalid_argument otherwise.
  void setBoundOrder(int order);
  int boundOrder() const { return boundOrder_; }
  /// Sets s(p) for every knot (e.g. in tests), until the next refresh: N + 1 finite values >= 0.
  void setScaling(const Eigen::VectorXd& s);
  /// The confidence radius rho at knot k for expanded state X.
  double confidenceRadius(int k, const ConstVectorRef& X) const;
  const std::vector<BallObstacle>& obstacles() const { return obstacles_; }
  const std::vector<int>& positions() const { return positions_; }
  double probability() const { return probability_; }
  /// Relative floor on the eigenvalue gaps in the Hessian (see the header comment).
  double gapFloor = 1e-2;

 private:
  struct Data;
  std::shared_ptr<const GpcSystem> system_;
  std::vector<int> positions_;
  std::vector<BallObstacle> obstacles_;
  double probability_;
  std::shared_ptr<ConfidenceScaling> scaling_;
  double epsilon_;
  int boundOrder_ = kDefaultBoundOrder;
  ObstacleForm form_ = ObstacleForm::Distance;
  double relaxation_ = 1.0;
  /// s(p) at knot k: the refreshed value, or chi2inv(p, dim) before the first refresh. Throws
  /// std::out_of_range for a knot the last refresh did not cover (a problem of another horizon).
  double scaleAt(int k) const;
  /// Sizes s_ and fresh_ for these many knots (allocates only when the count changes).
  void resizeScaling(Eigen::Index knots);
  double defaultScale_;        // chi2inv(p, dim)
  Eigen::VectorXd s_, fresh_;  // fresh_: the relaxed step's new values (no allocation per step)
};

}  // namespace gpcddp::ddp
