#pragma once
// The robot's and the quadrotor's gPC MPC set-ups of data/wheeled_robot.json and
// data/quadrotor.json, written out with the library's API (no scenario file, no apps layer): the
// models and parameter distributions, the gPC problem's settings, the solver and cycle options
// with the 1 cm back-off, the Monte Carlo s(p) options, and the quadrotor's guide path.

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gpcddp/ddp/gpc/gpc_system.hpp"
#include "gpcddp/ddp/models/quadrotor.hpp"
#include "gpcddp/ddp/models/wheeled_robot.hpp"
#include "gpcddp/gpc/gpc_mpc_controller.hpp"
#include "gpcddp/montecarlo/monte_carlo_scaling.hpp"
#include "gpcddp/mpc/guide_path.hpp"

namespace gpcddp::bench {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct GpcMpcCase {
  std::shared_ptr<const ddp::ParametricModel> model;
  std::vector<uq::RandomVariable> parameters;
  ddp::GpcSettings gpc;
  gpc::GpcProblemSettings problem;  ///< its scaling is set per problem (one estimator each)
  bool monteCarlo = true;           ///< s(p) by Monte Carlo, else chi2inv
  montecarlo::MonteCarloScalingOptions scaling;
  long openLoopSamples = 32768;  ///< the open-loop plan's M
  ddp::SolverOptions solver = gpc::recedingHorizonSolverOptions(), openLoopSolver;
  mpc::RecedingHorizonOptions cycle;
  VectorXd x0, initialControl, safeControl;
  int horizon = 0, predictionHorizon = 0;       ///< N, H
  std::shared_ptr<const mpc::GuidePath> guide;  ///< null: track the goal
  mpc::GuidePathSettings guideSettings;
  std::uint64_t seed = 1;
};

inline VectorXd values(std::initializer_list<double> list) {
  VectorXd v(static_cast<Eigen::Index>(list.size()));
  Eigen::Index i = 0;
  for (double x : list) v[i++] = x;
  return v;
}

// What both scenarios share: Monte Carlo s(p) (16 scrambled Sobol' nets, reuse within 1e-2,
// variance floor 1e-2, relaxation 0.3), the 1 cm back-off with anytime solves and plans accepted
// within it, 200 iterations for the plan before the start.
inline void setCommon(GpcMpcCase& c) {
  c.scaling.samples = 16384;
  c.scaling.sampling = montecarlo::GermSampling::ScrambledSobol;
  c.scaling.randomizations = 16;
  c.scaling.reuseTolerance = 1e-2;
  c.scaling.varianceFloor = 1e-2;
  c.scaling.parallel = false;
  c.problem.scalingRelaxation = 0.3;
  c.problem.margin = 1e-2;
  c.solver.anytimeTolerance = c.problem.margin;
  c.cycle.acceptanceTolerance = c.problem.margin;
  c.cycle.firstMaxIterations = 200;
}

inline GpcMpcCase robotCase(bool monteCarlo = true) {
  GpcMpcCase c;
  c.model = std::make_shared<ddp::WheeledRobot>(0.02);
  c.parameters.assign(3, uq::RandomVariable::normalFromVariance(0.2, 1.5e-3));
  c.gpc = ddp::GpcSettings{2, {3, 3, 3}};
  gpc::GpcProblemSettings& p = c.problem;
  p.stateWeight = values({10, 10, 0}).asDiagonal();
  p.terminalWeight = values({100, 100, 0}).asDiagonal();
  p.controlWeight = values({5e-3, 5e-3}).asDiagonal();
  p.target = values({3, 3, 0});
  p.controlLower = VectorXd::Constant(2, -100);
  p.controlUpper = VectorXd::Constant(2, 100);
  p.positions = {0, 1};
  p.obstacles = {
      {values({0.9, 2.1}), 0.45}, {values({2.1, 0.9}), 0.45}, {values({2.3, 2.9}), 0.25}};
  setCommon(c);
  c.monteCarlo = monteCarlo;
  c.solver.maxIterations = 15;
  c.solver.penaltyInit = c.openLoopSolver.penaltyInit = 100;
  c.openLoopSolver.maxIterations = 600;
  c.x0 = VectorXd::Zero(3);
  c.initialControl = c.safeControl = VectorXd::Zero(2);
  c.horizon = 60;
  c.predictionHorizon = 10;
  return c;
}

inline GpcMpcCase quadrotorCase() {
  GpcMpcCase c;
  c.model = std::make_shared<ddp::Quadrotor>(0.02);
  c.parameters = {
      uq::RandomVariable::uniform(1.14e-7 - 3.8e-8, 1.14e-7 + 3.8e-8),
      uq::RandomVariable::uniform(2.98e-6 - 9.933333333333333e-7, 2.98e-6 + 9.933333333333333e-7)};
  c.gpc = ddp::GpcSettings{2, {3, 3}};
  gpc::GpcProblemSettings& p = c.problem;
  p.stateWeight = values({1, 1, 10, 1, 1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1}).asDiagonal();
  p.terminalWeight = values({100, 100, 100, 10, 10, 10, 10, 10, 10, 1, 1, 1}).asDiagonal();
  p.controlWeight = 0.1 * MatrixXd::Identity(4, 4);
  p.target = VectorXd::Zero(12);
  p.controlLower = VectorXd::Zero(4);
  p.controlUpper = VectorXd::Constant(4, 3.0);
  p.positions = {0, 1, 2};
  p.obstacles = {{values({2.0, -2.1, 2.0}), 0.4},
                 {values({1.0, -0.8, 1.1}), 0.35},
                 {values({1.8, -1.0, 1.2}), 0.3}};
  p.stateBounds = {{3, -1.0472, 1.0472}, {4, -1.0472, 1.0472}};  // roll, pitch [rad]
  setCommon(c);
  c.solver.maxIterations = 20;
  c.openLoopSolver.maxIterations = 1500;
  c.x0 = VectorXd::Zero(12);
  c.x0.head(3) = values({3, -3, 3});
  c.initialControl = VectorXd::Zero(4);
  c.safeControl = VectorXd::Constant(4, 1.14777);  // hover
  c.horizon = 100;
  c.predictionHorizon = 25;
  c.guideSettings.clearance = 0.1;
  c.guideSettings.resolution = 0.1;
  c.guideSettings.lookahead = 2.5;
  const std::optional<mpc::GuidePath> guide =
      mpc::GuidePath::plan(c.x0.head(3), p.target.head(3), p.obstacles, c.guideSettings);
  if (guide) c.guide = std::make_shared<const mpc::GuidePath>(*guide);
  return c;
}

/// The case's gPC system (the cycles' and the open-loop plan's: no measurement noise).
inline std::shared_ptr<const ddp::GpcSystem> makeSystem(const GpcMpcCase& c) {
  return std::make_shared<const ddp::GpcSystem>(c.model, c.parameters,
                                                std::vector<ddp::UncertainInitialState>{}, c.gpc);
}

/// The s(p) source of one problem on `system`: Monte Carlo (receding-horizon reuse for a
/// cycle's problem; none and the open-loop M for a plan's) sharing the table of `germs` where it
/// can (drawn for the same system and seed), or chi2inv (null).
inline std::shared_ptr<ddp::ConfidenceScaling> makeScaling(
    const GpcMpcCase& c, const ddp::GpcSystem& system, bool cycles,
    const montecarlo::MonteCarloScaling* germs = nullptr) {
  if (!c.monteCarlo) return nullptr;
  montecarlo::MonteCarloScalingOptions o = c.scaling;
  o.reuseNeighbours = cycles;
  if (cycles) o.reuseGenerations = 4;
  if (!cycles) o.samples = c.openLoopSamples;
  if (germs && germs->sharesGermsWith(o))
    return std::make_shared<montecarlo::MonteCarloScaling>(*germs, o);
  return std::make_shared<montecarlo::MonteCarloScaling>(system, o, c.seed);
}

/// The germ table every estimator of a case shares (null for chi2inv).
inline std::shared_ptr<montecarlo::MonteCarloScaling> makeGerms(const GpcMpcCase& c,
                                                                const ddp::GpcSystem& system) {
  if (!c.monteCarlo) return nullptr;
  return std::make_shared<montecarlo::MonteCarloScaling>(system, c.scaling, c.seed);
}

/// The goal with its position replaced by the guide path's aim from x's position.
inline VectorXd guideTarget(const GpcMpcCase& c, const VectorXd& x, double& progress) {
  const std::vector<int>& positions = c.problem.positions;
  VectorXd z(static_cast<Eigen::Index>(positions.size()));
  for (Eigen::Index a = 0; a < z.size(); ++a) z[a] = x[positions[static_cast<std::size_t>(a)]];
  const VectorXd aim = c.guide->aimFrom(z, progress, c.problem.obstacles, c.guideSettings);
  VectorXd target = c.problem.target;
  for (Eigen::Index a = 0; a < aim.size(); ++a)
    target[positions[static_cast<std::size_t>(a)]] = aim[a];
  return target;
}

/// The plan before the start from x0, on a problem of its own (s(p) refreshed at every step).
inline ddp::SolverResult planBeforeStart(const GpcMpcCase& c,
                                         const std::shared_ptr<const ddp::GpcSystem>& system,
                                         const montecarlo::MonteCarloScaling* germs) {
  gpc::GpcProblemSettings settings = c.problem;
  settings.scaling = makeScaling(c, *system, false, germs);
  gpc::GpcProblem problem(system, settings, c.predictionHorizon);
  double progress = 0.0;
  if (c.guide) problem.setTarget(guideTarget(c, c.x0, progress));
  return gpc::planBeforeStart(problem, c.x0, c.initialControl.replicate(1, c.predictionHorizon),
                              c.solver, c.cycle.firstMaxIterations);
}

/// One realization's controller: its own problem and estimator (on the shared germ table),
/// warm-started from the plan before the start.
inline gpc::GpcMpcController makeController(const GpcMpcCase& c,
                                            const std::shared_ptr<const ddp::GpcSystem>& system,
                                            const montecarlo::MonteCarloScaling* germs,
                                            const ddp::SolverResult* plan) {
  gpc::GpcProblemSettings settings = c.problem;
  settings.scaling = makeScaling(c, *system, true, germs);
  return gpc::GpcMpcController(gpc::GpcProblem(system, settings, c.predictionHorizon), c.solver,
                               c.initialControl.replicate(1, c.predictionHorizon),
                               c.safeControl.replicate(1, c.predictionHorizon), c.cycle, plan);
}

}  // namespace gpcddp::bench
