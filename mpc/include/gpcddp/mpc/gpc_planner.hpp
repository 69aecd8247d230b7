#pragma once
// gPC CDDP over a horizon (the paper's Section III-B): the gPC-expanded dynamics, the expected
// cost and the chance constraints assembled into a constrained DDP problem, with the warm-start
// plumbing the receding-horizon loop needs.

#include <memory>

#include "gpcddp/ddp/constrained_ddp_solver.hpp"
#include "gpcddp/ddp/gpc/chance_constraint.hpp"
#include "gpcddp/ddp/quadratic_tracking_cost.hpp"
#include "gpcddp/mpc/experiment_spec.hpp"

namespace gpcddp::mpc {

/// The gPC system of an experiment; measurement noise (if any) adds one Normal initial-state germ
/// per noisy state so that a reset can carry the measurement covariance.
std::shared_ptr<ddp::GpcSystem> makeGpcSystem(const ExperimentSpec& spec,
                                              bool withMeasurementNoise);

/// The s(p) source named by the spec (one per planner: it carries its reuse history); a Monte
/// Carlo one reuses neighbour knots only for solves that refresh once (receding horizon).
/// germs (optional): an estimator made by this function for the same spec, system, options and
/// seed, whose germ table the new one shares instead of drawing its own (the same numbers).
std::shared_ptr<ddp::ConfidenceScaling> makeScaling(const ExperimentSpec& spec,
                                                    const ddp::GpcSystem& system,
                                                    const ddp::SolverOptions& options,
                                                    std::uint64_t seed,
                                                    const ddp::ConfidenceScaling* germs = nullptr);

class GpcPlanner {
 public:
  /// germs: as for makeScaling.
  GpcPlanner(const ExperimentSpec& spec, std::shared_ptr<const ddp::GpcSystem> system, int horizon,
             const ddp::SolverOptions& options, std::uint64_t seed,
             const ddp::ConfidenceScaling* germs = nullptr);

  /// Solves from expanded state X0 with the initial controls (m x horizon).
  const ddp::SolverResult& solve(const VectorXd& X0, const MatrixXd& controls);
  /// Warm start of the multipliers for the next solve.
  void warmStart(const MatrixXd& multipliers, const MatrixXd& penalties);
  /// Sets the desired state of every knot (deterministic, n entries: the mean terms of the
  /// expected cost's target), in place of spec.goal.
  void setTarget(const VectorXd& x);

  const ddp::GpcSystem& system() const { return *system_; }
  const ddp::GpcChanceConstraints& constraints() const { return *constraints_; }
  /// The s(p) source of the chance constraints (null without obstacles).
  const std::shared_ptr<ddp::ConfidenceScaling>& scaling() const { return scaling_; }
  ddp::ConstrainedDdpSolver& solver() { return solver_; }
  const ddp::SolverResult& result() const { return solver_.result(); }
  int horizon() const { return horizon_; }

 private:
  static ddp::OptimalControlProblem makeProblem(
      const ExperimentSpec& spec, const std::shared_ptr<const ddp::GpcSystem>& system, int horizon,
      const std::shared_ptr<ddp::GpcChanceConstraints>& constraints,
      const std::shared_ptr<ddp::QuadraticTrackingCost>& cost, double tolerance);
  std::shared_ptr<const ddp::GpcSystem> system_;
  int horizon_;
  std::shared_ptr<ddp::QuadraticTrackingCost> cost_;
  VectorXd expandedTarget_;
  std::shared_ptr<ddp::ConfidenceScaling> scaling_;
  std::shared_ptr<ddp::GpcChanceConstraints> constraints_;
  ddp::ConstrainedDdpSolver solver_;
};

/// Shifts a warm start by one knot: column k+1 -> k, the last column repeated.
MatrixXd shiftColumns(const MatrixXd& m);

/// The guide path of a spec (its start, goal, obstacles and guideSettings), or null when none
/// exists with that clearance on the grid.
std::shared_ptr<const GuidePath> makeGuidePath(const ExperimentSpec& spec);

/// The target of a receding-horizon cycle from state x along `guide` (one of the spec's):
/// advances `progress` (arc length, never decreasing) to the projection of x's position and
/// returns spec.goal with its positions replaced by the farthest guide point that x's position
/// sees with half the guide's clearance (GuidePath::visibleAhead): the goal itself wherever the
/// straight line to it is free, so that the guide changes nothing there.
VectorXd guideTarget(const ExperimentSpec& spec, const GuidePath& guide, const VectorXd& state,
                     double& progress);

}  // namespace gpcddp::mpc
