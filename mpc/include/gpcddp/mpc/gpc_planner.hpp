#pragma once
// gPC CDDP over a horizon (the paper's Section III-B): the gPC-expanded dynamics, the expected
// cost and the chance constraints assembled into a constrained DDP problem, with the warm-start
// plumbing the receding-horizon loop needs.

#include <memory>

#include "gpcddp/ddp/constrained_ddp_solver.hpp"
#include "gpcddp/ddp/gpc/chance_constraint.hpp"
#include "gpcddp/mpc/experiment_spec.hpp"

namespace gpcddp::mpc {

/// The gPC system of an experiment; measurement noise (if any) adds one Normal initial-state germ
/// per noisy state so that a reset can carry the measurement covariance.
std::shared_ptr<ddp::GpcSystem> makeGpcSystem(const ExperimentSpec& spec,
                                              bool withMeasurementNoise);

/// The s(p) source named by the spec (one per planner: it carries the germ samples).
std::shared_ptr<ddp::ConfidenceScaling> makeScaling(const ExperimentSpec& spec,
                                                    const ddp::GpcSystem& system,
                                                    std::uint64_t seed);

class GpcPlanner {
 public:
  GpcPlanner(const ExperimentSpec& spec, std::shared_ptr<const ddp::GpcSystem> system, int horizon,
             const ddp::SolverOptions& options, std::uint64_t seed);

  /// Solves from expanded state X0 with the initial controls (m x horizon).
  const ddp::SolverResult& solve(const VectorXd& X0, const MatrixXd& controls);
  /// Warm start of the multipliers for the next solve.
  void warmStart(const MatrixXd& multipliers, const MatrixXd& penalties);

  const ddp::GpcSystem& system() const { return *system_; }
  const ddp::GpcChanceConstraints& constraints() const { return *constraints_; }
  ddp::ConstrainedDdpSolver& solver() { return solver_; }
  const ddp::SolverResult& result() const { return solver_.result(); }
  int horizon() const { return horizon_; }

 private:
  static ddp::OptimalControlProblem makeProblem(
      const ExperimentSpec& spec, const std::shared_ptr<const ddp::GpcSystem>& system, int horizon,
      const std::shared_ptr<ddp::GpcChanceConstraints>& constraints);
  std::shared_ptr<const ddp::GpcSystem> system_;
  int horizon_;
  std::shared_ptr<ddp::GpcChanceConstraints> constraints_;
  ddp::ConstrainedDdpSolver solver_;
};

/// Shifts a warm start by one knot: column k+1 -> k, the last column repeated.
MatrixXd shiftColumns(const MatrixXd& m);

}  // namespace gpcddp::mpc
