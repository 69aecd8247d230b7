#pragma once
// Everything that defines one of the paper's experiments (model, uncertainty, task, obstacles,
// cost, solver budget): built from a scenario file, consumed by the experiment's planners and
// controllers (gpc_planner.hpp, mpc_controllers.hpp). The library (mpc/) never sees it.

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "gpcddp/ddp/gpc/chance_constraint.hpp"
#include "gpcddp/ddp/gpc/gpc_system.hpp"
#include "gpcddp/ddp/parametric_model.hpp"
#include "gpcddp/ddp/solver_options.hpp"
#include "gpcddp/ddp/state_bound_constraint.hpp"
#include "gpcddp/gpc/gpc_mpc_controller.hpp"
#include "gpcddp/montecarlo/monte_carlo_scaling.hpp"
#include "gpcddp/mpc/guide_path.hpp"
#include "gpcddp/mpc/receding_horizon_controller.hpp"

namespace gpcddp::apps {

using Eigen::MatrixXd;
using Eigen::VectorXd;

enum class ScalingSource { Gaussian, MonteCarlo };

/// Scrambled Sobol', M = 16384 in 16 randomizations, reuse within 1e-3, serial.
inline montecarlo::MonteCarloScalingOptions defaultScalingOptions() {
  montecarlo::MonteCarloScalingOptions o;
  o.samples = 16384;
  o.sampling = montecarlo::GermSampling::ScrambledSobol;
  o.randomizations = 16;
  o.reuseTolerance = 1e-3;
  o.parallel = false;
  return o;
}

/// A receding-horizon solve's options: the solver's defaults, with the trajectory constants
/// (s(p)) refreshed once per solve, as the paper evaluates s(p) once per time step.
using gpc::recedingHorizonSolverOptions;

struct ExperimentSpec {
  std::string modelName;  ///< "wheeled_robot" or "quadrotor"
  std::shared_ptr<const ddp::ParametricModel> model;
  std::vector<uq::RandomVariable> parameters;  ///< true-parameter distributions
  /// Uncertain initial states (offsets added to x0): germs of the open-loop plan's gPC system
  /// after the parameters', drawn per realization; a receding-horizon cycle measures the state
  /// instead (its spread is measurement noise only).
  std::vector<ddp::UncertainInitialState> initialStates;
  /// x0 plus the offsets' means: where the realizations start on average.
  VectorXd meanInitialState() const {
    VectorXd x = x0;
    for (const auto& s : initialStates) x[s.stateIndex] += s.variable.mean();
    return x;
  }
  /// The parameters' means (the deterministic MPC's nominal model).
  VectorXd meanParameters() const {
    VectorXd mean(static_cast<Eigen::Index>(parameters.size()));
    for (std::size_t i = 0; i < parameters.size(); ++i)
      mean[static_cast<Eigen::Index>(i)] = parameters[i].mean();
    return mean;
  }
  double dt = 0.02;
  int horizon = 60;            ///< N
  int predictionHorizon = 10;  ///< H
  int degree = 2;              ///< r
  /// Per germ dimension (parameters, then initialStates): the tensor rule's Gauss points, or the
  /// sparse grid's largest 1-D rule (its level L for Gauss rules), which the parameter-domain
  /// check and estimates use.
  std::vector<int> quadraturePoints;
  ddp::QuadratureKind quadratureRule = ddp::QuadratureKind::Tensor;
  int sparseLevel = 0;  ///< the Smolyak level L (quadratureRule Smolyak)
  /// The sparse grid's 1-D rules (nested Genz-Keister / Gauss-Patterson by default).
  uq::SparseSequence sparseSequence = uq::SparseSequence::Nested;
  double probability = 0.95;  ///< p
  VectorXd x0, goal;
  std::vector<int> positions;  ///< state indices of the position
  /// The position coordinates of a state x (its entries at `positions`).
  VectorXd positionOf(const VectorXd& x) const {
    VectorXd z(static_cast<Eigen::Index>(positions.size()));
    for (Eigen::Index a = 0; a < z.size(); ++a) z[a] = x[positions[static_cast<std::size_t>(a)]];
    return z;
  }
  std::vector<ddp::BallObstacle> obstacles;
  /// Bounds on single states (e.g. the quadrotor's roll and pitch), as chance constraints with
  /// probability p on the gPC state (GpcStateBoundConstraints) and plain bounds for the
  /// deterministic MPC; empty: none.
  std::vector<ddp::StateBound> stateBounds;
  MatrixXd stateWeight, terminalWeight, controlWeight;  ///< A, A_f, R (deterministic units)
  VectorXd controlReference;  ///< u_r of the control cost (R weighs u - u_r); empty: 0
  VectorXd controlLower, controlUpper;
  VectorXd initialControl;  ///< warm start of every solve from scratch
  /// The control a receding-horizon cycle falls back to, held over the horizon, when neither its
  /// solve's plan nor the previous plan is feasible for the new prediction (mpc/plan_selection):
  /// the robot's standstill (0), the quadrotor's hover forces.
  VectorXd safeControl;
  ddp::SolverOptions openLoopSolver;                              ///< gPC CDDP over N
  ddp::SolverOptions mpcSolver = recedingHorizonSolverOptions();  ///< each receding-horizon solve
  int mpcFirstMaxIterations = 200;  ///< the first (cold-started) MPC solve
  /// Solve the first cycle from x0 once, before the loop starts (as a controller is switched on
  /// with a plan), with mpcFirstMaxIterations; every realization's first online solve is then
  /// warm-started from it and runs on the mpcSolver budget like the others.
  bool mpcPlanBeforeStart = true;
  /// Warm-start the AL multipliers and penalties of each MPC solve from the previous cycle,
  /// shifted by one knot (the controls always are).
  bool mpcWarmStartMultipliers = true;
  /// With mpcWarmStartMultipliers: carry the penalties too (else they restart at penaltyInit).
  bool mpcWarmStartPenalties = false;
  /// The gPC MPC's back-off, in the constraints' units (m for obstacles, rad or the state's
  /// unit for state bounds): its problems grow the radii and narrow the state bounds by
  /// mpcMargin(), their solves converge within those to mpcSolver's constraint tolerance, and a
  /// cycle applies a plan whose predicted violation of the grown constraints is at most
  /// mpcMargin(): one that keeps the true chance constraints. A solve stopped by its budget a
  /// little short of its tolerance then still gives a plan to apply. The deterministic MPC, the
  /// paper's baseline, keeps the plain radii (grown by its solver's tolerance only).
  double mpcConstraintMargin = 1e-2;
  /// The margin in force: mpcConstraintMargin, at least the MPC solver's constraint tolerance;
  /// without backOff just that tolerance (no back-off: the plain constraints, accepted within
  /// the solver's tolerance).
  double mpcMargin() const {
    return backOff ? std::max(mpcConstraintMargin, mpcSolver.constraintTolerance)
                   : mpcSolver.constraintTolerance;
  }
  /// Grow the radii and narrow the state bounds by the margin or tolerance in force (the back-off
  /// above and the planners' tolerance); false plans on the plain constraints, as the paper does.
  bool backOff = true;
  /// The gPC MPC's solves return their last iterate within mpcMargin() when the budget ends
  /// outside it (ddp::SolverOptions::anytimeTolerance); false returns the last iterate.
  bool mpcAnytime = true;
  /// Receding-horizon plan selection and fallback (mpc/plan_selection.hpp); false applies every
  /// solve's plan (the paper's receding horizon).
  bool mpcSelectPlans = true;
  /// With plan selection, a cycle whose warm-started solve ends outside the tolerance solves
  /// again cold from the safe control (mpc::RecedingHorizonOptions::restartInfeasible).
  bool mpcRestart = true;
  /// The deterministic MPC (the paper's baseline) applies every solve's plan unless this is set:
  /// with selection its solves that end a millimetre infeasible are replaced by the standstill,
  /// and it stands in front of the obstacles instead of colliding as the paper's does.
  bool baselineSelectPlans = false;
  /// The chance constraints' measure of the clearance and their bound of lambda_max
  /// (ddp::GpcChanceConstraints: the distance form and the Schatten 8-norm by default; the
  /// paper's squared form and lambda_max itself, order 0).
  ddp::ObstacleForm obstacleForm = ddp::ObstacleForm::Distance;
  int lambdaBoundOrder = ddp::GpcChanceConstraints::kDefaultBoundOrder;
  /// "gpcddp" (this toolkit's method) or "paper" (every addition to the paper's method off,
  /// docs/algorithms.md).
  std::string methodVariant = "gpcddp";
  /// The receding-horizon cycle's settings above, for mpc::RecedingHorizonController.
  mpc::RecedingHorizonOptions recedingHorizonOptions() const {
    mpc::RecedingHorizonOptions o;
    o.firstMaxIterations = mpcFirstMaxIterations;
    o.warmStartMultipliers = mpcWarmStartMultipliers;
    o.warmStartPenalties = mpcWarmStartPenalties;
    o.selectPlans = mpcSelectPlans;
    o.restartInfeasible = mpcRestart;
    return o;
  }
  /// s(p): chi2inv(p, dim) (the default when a scenario names none), or Monte Carlo as in the
  /// paper (both scenarios).
  ScalingSource scaling = ScalingSource::Gaussian;
  /// The fraction of the way s(p) moves towards the new plan's at each accepted step of a solve
  /// that refreshes it every step (GpcChanceConstraints::setScalingRelaxation): 1 jumps, which
  /// with a Monte Carlo s(p) cycled or stalled on some layouts and seeds (docs/algorithms.md).
  double scalingRelaxation = 0.3;
  /// The Monte Carlo s(p): samples, germ sampling, randomizations, reuse between refreshes.
  /// Each planner's estimator runs serially (realizations are what runs in parallel).
  montecarlo::MonteCarloScalingOptions scalingOptions = defaultScalingOptions();
  /// Samples M of the open-loop plan's Monte Carlo s(p) (solves that refresh more than once);
  /// 0: scalingOptions.samples. The plan is solved once and its s(p) is the one reported, so it
  /// can afford the smaller error; the receding horizon's step needs the speed.
  long openLoopScalingSamples = 0;
  /// The open-loop plan's M: openLoopScalingSamples, or scalingOptions.samples for 0.
  long openLoopSamples() const {
    return openLoopScalingSamples > 0 ? openLoopScalingSamples : scalingOptions.samples;
  }
  VectorXd measurementNoiseStd;  ///< per state; empty or zeros: exact state
  /// The receding-horizon cost-to-go: track a guide path (mpc/guide_path.hpp) instead of the
  /// goal. Computed once from the scenario (makeGuidePath); null: track the goal. guidePath is
  /// the gPC MPC's, deterministicGuidePath the deterministic MPC's (the same path or null: the
  /// paper's deterministic baseline tracks the goal, and a guide planned with the gPC MPC's
  /// clearance would lend it a margin for an uncertainty it does not model).
  std::shared_ptr<const mpc::GuidePath> guidePath, deterministicGuidePath;
  mpc::GuidePathSettings guideSettings;
  /// The guide path (one path, whichever methods follow it), or null.
  const std::shared_ptr<const mpc::GuidePath>& anyGuidePath() const {
    return guidePath ? guidePath : deterministicGuidePath;
  }
  /// The receding-horizon methods that follow the guide: "gpc_mpc_cddp", "mpc_cddp" or both.
  std::vector<std::string> guidedMethods() const {
    std::vector<std::string> methods;
    if (guidePath) methods.emplace_back("gpc_mpc_cddp");
    if (deterministicGuidePath) methods.emplace_back("mpc_cddp");
    return methods;
  }
  double goalTolerance = 0.1;  ///< final position error counted as reached [m]
};

}  // namespace gpcddp::apps
