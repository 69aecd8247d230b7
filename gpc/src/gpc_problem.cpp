#include "gpcddp/gpc/gpc_problem.hpp"

#include <stdexcept>

#include "gpcddp/ddp/gpc/gpc_cost.hpp"
#include "gpcddp/ddp/gpc/gpc_dynamics.hpp"
#include "gpcddp/ddp/gpc/state_bound_chance_constraint.hpp"

namespace gpcddp::gpc {
namespace {

std::shared_ptr<ddp::GpcChanceConstraints> makeObstacleConstraints(
    const std::shared_ptr<const ddp::GpcSystem>& system, const GpcProblemSettings& s,
    const std::shared_ptr<ddp::ConfidenceScaling>& scaling) {
  if (s.obstacles.empty()) return nullptr;
  auto c = std::make_shared<ddp::GpcChanceConstraints>(
      system, s.positions, ddp::inflatedObstacles(s.obstacles, s.margin), s.probability, scaling);
  c->setScalingRelaxation(s.scalingRelaxation);
  c->setForm(s.obstacleForm);
  c->setBoundOrder(s.boundOrder);
  return c;
}

std::shared_ptr<ddp::ConfidenceScaling> scalingOf(const GpcProblemSettings& s) {
  if (s.obstacles.empty()) return s.scaling;
  return s.scaling ? s.scaling : std::make_shared<ddp::GaussianScaling>();
}

}  // namespace

GpcProblem::GpcProblem(std::shared_ptr<const ddp::GpcSystem> system,
                       const GpcProblemSettings& settings, int horizon)
    : system_(std::move(system)),
      cost_(ddp::makeExpectedCost(*system_, settings.stateWeight, settings.terminalWeight,
                                  settings.controlWeight, settings.target)),
      expandedTarget_(VectorXd::Zero(system_->expandedSize())),
      scaling_(scalingOf(settings)),
      constraints_(makeObstacleConstraints(system_, settings, scaling_)) {
  if (settings.controlReference.size() > 0) cost_->setControlReference(settings.controlReference);
  problem_.dynamics = std::make_shared<ddp::GpcDynamics>(system_);
  problem_.cost = cost_;
  if (constraints_) problem_.constraints.push_back(constraints_);
  if (!settings.stateBounds.empty())
    problem_.constraints.push_back(std::make_shared<ddp::GpcStateBoundConstraints>(
        system_, ddp::tightenedStateBounds(settings.stateBounds, settings.margin),
        settings.probability));
  problem_.controlLower = settings.controlLower;
  problem_.controlUpper = settings.controlUpper;
  problem_.horizon = horizon;
}

void GpcProblem::setTarget(const VectorXd& x) {
  if (x.size() != system_->stateSize())
    throw std::invalid_argument("GpcProblem::setTarget: the target needs one entry per state");
  for (int i = 0; i < system_->stateSize(); ++i) expandedTarget_[system_->index(i, 0)] = x[i];
  cost_->setDesiredColumn(0, expandedTarget_);
}

}  // namespace gpcddp::gpc
