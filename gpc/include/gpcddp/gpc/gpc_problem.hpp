#pragma once
// The gPC CDDP problem of the paper (Section III-B) over a horizon, built from its parts: the
// gPC-expanded dynamics of a shared ddp::GpcSystem (ddp::GpcDynamics), the expected tracking
// cost (ddp::makeExpectedCost), chance constraints on ball obstacles (ddp::GpcChanceConstraints,
// with an s(p) source) and on single states (ddp::GpcStateBoundConstraints), and the control
// bounds. The settings are given in the deterministic model's units (its states and controls,
// SI); the builder expands them to the gPC state X (n(K+1) entries, coefficient j of state i at
// i (K+1) + j). A GpcProblem keeps handles on the parts a caller changes or reads between
// solves: the cost's target and the chance constraints' s(p).

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "gpcddp/ddp/gpc/chance_constraint.hpp"
#include "gpcddp/ddp/gpc/confidence_scaling.hpp"
#include "gpcddp/ddp/gpc/gpc_system.hpp"
#include "gpcddp/ddp/problem.hpp"
#include "gpcddp/ddp/quadratic_tracking_cost.hpp"
#include "gpcddp/ddp/state_bound_constraint.hpp"

namespace gpcddp::gpc {

using Eigen::MatrixXd;
using Eigen::VectorXd;

/// What a gPC CDDP problem is made of (n states, m controls of the system's model).
struct GpcProblemSettings {
  /// The expected cost E[l] = E[1/2 (x - x^d)^T A (x - x^d)] + 1/2 (u - u_r)^T R (u - u_r) at
  /// knots 0..N-1 and E[1/2 (x - x^d)^T A_f (x - x^d)] at N: A, A_f (n x n), R (m x m).
  MatrixXd stateWeight, terminalWeight, controlWeight;
  VectorXd controlReference;            ///< u_r (m); empty: 0
  VectorXd target;                      ///< x^d (n) at every knot; GpcProblem::setTarget changes it
  VectorXd controlLower, controlUpper;  ///< bounds on u (m each), infinities allowed
  /// State indices of the position z (1 to 3 of them), the obstacles' coordinates.
  std::vector<int> positions;
  /// P[z outside the ball] >= probability at knots 1..N for each (centres in z's coordinates,
  /// radii in its unit); empty: no obstacle constraints.
  std::vector<ddp::BallObstacle> obstacles;
  /// P[lower <= x_i <= upper] >= probability at knots 1..N for each; empty: none.
  std::vector<ddp::StateBound> stateBounds;
  double probability = 0.95;  ///< p, in (0, 1)
  /// The obstacles' s(p) source (the squared radius of the confidence region in the position's
  /// standardized coordinates): null gives ddp::GaussianScaling, chi2inv(p, dim). A source that
  /// keeps state between solves (montecarlo::MonteCarloScaling's reuse history) belongs to one
  /// problem only.
  std::shared_ptr<ddp::ConfidenceScaling> scaling;
  /// The back-off, in the constraints' units (the position's for the radii, each state's for
  /// its bounds, >= 0): the radii grow and the state bounds narrow by it, so that a plan
  /// accepted up to that violation keeps the plain constraints (0: the plain constraints).
  double margin = 0.0;
  /// GpcChanceConstraints::setScalingRelaxation: the fraction of the way s(p) moves towards the
  /// new plan's at each accepted step of a solve that refreshes it every step, in (0, 1].
  double scalingRelaxation = 1.0;
  /// The obstacles' measure of the clearance and their bound of lambda_max
  /// (GpcChanceConstraints::setForm, setBoundOrder; 0: lambda_max itself, the paper's).
  ddp::ObstacleForm obstacleForm = ddp::ObstacleForm::Distance;
  int boundOrder = ddp::GpcChanceConstraints::kDefaultBoundOrder;
};

/// The problem over a horizon with its handles. Movable, not copyable (a copy would share the
/// cost and constraints it claims to own).
class GpcProblem {
 public:
  /// horizon: N >= 1 knots. Throws std::invalid_argument (from the parts) on sizes that do not
  /// fit the system's model, an empty position list with obstacles, or p outside (0, 1).
  GpcProblem(std::shared_ptr<const ddp::GpcSystem> system, const GpcProblemSettings& settings,
             int horizon);
  GpcProblem(GpcProblem&&) noexcept = default;
  GpcProblem& operator=(GpcProblem&&) noexcept = default;
  GpcProblem(const GpcProblem&) = delete;
  GpcProblem& operator=(const GpcProblem&) = delete;

  /// Sets the desired state x^d of every knot (n entries, deterministic: the mean terms of the
  /// expected cost's target; the higher terms stay 0).
  void setTarget(const VectorXd& x);

  /// The problem for a solver or mpc::RecedingHorizonController (its parts are shared: a
  /// setTarget reaches every copy).
  const ddp::OptimalControlProblem& problem() const { return problem_; }
  const ddp::GpcSystem& system() const { return *system_; }
  const std::shared_ptr<const ddp::GpcSystem>& systemPointer() const { return system_; }
  const std::shared_ptr<ddp::QuadraticTrackingCost>& cost() const { return cost_; }
  /// The chance constraints on the obstacles (null without obstacles); scalingPerKnot() is the
  /// s(p) of the last refresh.
  const std::shared_ptr<ddp::GpcChanceConstraints>& constraints() const { return constraints_; }
  /// The obstacles' s(p) source (null without obstacles).
  const std::shared_ptr<ddp::ConfidenceScaling>& scaling() const { return scaling_; }
  int horizon() const { return problem_.horizon; }

 private:
  std::shared_ptr<const ddp::GpcSystem> system_;
  std::shared_ptr<ddp::QuadraticTrackingCost> cost_;
  VectorXd expandedTarget_;
  std::shared_ptr<ddp::ConfidenceScaling> scaling_;
  std::shared_ptr<ddp::GpcChanceConstraints> constraints_;
  ddp::OptimalControlProblem problem_;
};

}  // namespace gpcddp::gpc
