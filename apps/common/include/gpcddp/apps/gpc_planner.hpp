#pragma once
// gPC CDDP for an experiment (the paper's Section III-B): the gPC system, the s(p) source and the
// library's gPC problem (gpcddp/gpc/gpc_problem.hpp) of an ExperimentSpec, the open-loop planner
// over it, and the guide-path target of a receding-horizon cycle.

#include <memory>

#include "gpcddp/apps/experiment_spec.hpp"
#include "gpcddp/ddp/gpc/chance_constraint.hpp"
#include "gpcddp/gpc/gpc_planner.hpp"
#include "gpcddp/gpc/gpc_problem.hpp"

namespace gpcddp::apps {

/// Which initial-state germs a gPC system carries besides the parameters'.
enum class GermSet {
  /// The spec's uncertain initial states: a plan made before the run, from x0.
  OpenLoop,
  /// One Normal germ per state with measurement noise (none without), so that a reset to the
  /// measured state carries the measurement covariance: a receding-horizon cycle.
  RecedingHorizon
};

/// The germs of a gPC system after the parameters' and every germ's tensor-rule points
/// (parameters first): what makeGpcSystem builds and the resource estimate sizes.
struct GermLayout {
  std::vector<ddp::UncertainInitialState> initialStates;
  std::vector<int> points;
};
GermLayout germLayout(const ExperimentSpec& spec, GermSet germs);

/// The gPC system of an experiment, with the germs of `germs` after the parameters'.
std::shared_ptr<ddp::GpcSystem> makeGpcSystem(const ExperimentSpec& spec, GermSet germs);

/// The s(p) source named by the spec (one per planner: it carries its reuse history); a Monte
/// Carlo one reuses neighbour knots only for solves that refresh once (receding horizon).
/// germs (optional): an estimator made by this function for the same spec, system, options and
/// seed, whose germ table the new one shares instead of drawing its own (the same numbers).
std::shared_ptr<ddp::ConfidenceScaling> makeScaling(const ExperimentSpec& spec,
                                                    const ddp::GpcSystem& system,
                                                    const ddp::SolverOptions& options,
                                                    std::uint64_t seed,
                                                    const ddp::ConfidenceScaling* germs = nullptr);

/// The library's problem settings of a spec (gpc::GpcProblemSettings): its cost, target
/// (spec.goal), bounds, obstacles, state bounds and p, the s(p) source makeScaling makes for
/// `options` (null without obstacles; germs as for makeScaling), and the back-off margin: with
/// spec.backOff the radii grow and the state bounds narrow by `margin`, or by the options'
/// constraint tolerance where that is larger (the receding horizon's ExperimentSpec::mpcMargin).
gpc::GpcProblemSettings gpcProblemSettings(const ExperimentSpec& spec, const ddp::GpcSystem& system,
                                           const ddp::SolverOptions& options, std::uint64_t seed,
                                           const ddp::ConfidenceScaling* germs = nullptr,
                                           double margin = 0.0);

/// The gPC CDDP problem of a spec over a horizon (gpcProblemSettings on `system`).
gpc::GpcProblem makeGpcProblem(const ExperimentSpec& spec,
                               std::shared_ptr<const ddp::GpcSystem> system, int horizon,
                               const ddp::SolverOptions& options, std::uint64_t seed,
                               const ddp::ConfidenceScaling* germs = nullptr, double margin = 0.0);

/// gPC CDDP over a horizon of a spec (the open-loop plan): the library's planner on
/// makeGpcProblem with `options`.
class GpcPlanner : public gpc::GpcPlanner {
 public:
  GpcPlanner(const ExperimentSpec& spec, std::shared_ptr<const ddp::GpcSystem> system, int horizon,
             const ddp::SolverOptions& options, std::uint64_t seed,
             const ddp::ConfidenceScaling* germs = nullptr, double margin = 0.0)
      : gpc::GpcPlanner(
            makeGpcProblem(spec, std::move(system), horizon, options, seed, germs, margin),
            options) {}
};

/// The guide path of a spec (its start, goal, obstacles and guideSettings), or null when none
/// exists with that clearance on the grid.
std::shared_ptr<const mpc::GuidePath> makeGuidePath(const ExperimentSpec& spec);

/// The target of a receding-horizon cycle from state x along `guide` (one of the spec's):
/// spec.goal with its positions replaced by mpc::GuidePath::aimFrom of x's position with the
/// spec's obstacles and guideSettings (advancing `progress`). Where the goal is in sight that
/// point is the goal: the guide changes nothing there.
VectorXd guideTarget(const ExperimentSpec& spec, const mpc::GuidePath& guide, const VectorXd& state,
                     double& progress);

}  // namespace gpcddp::apps
