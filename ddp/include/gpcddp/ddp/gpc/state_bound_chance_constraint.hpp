#pragma once
// Chance constraints on single state coordinates, P[lo_i <= x_i <= hi_i] >= p per bound, of the
// gPC state (e.g. the quadrotor's roll and pitch: tilt bounded away from the Euler singularity),
// made deterministic like the obstacle constraints: the mean must keep kappa standard deviations
// from each bound,
//   xbar_i + kappa sigma_i - hi_i <= 0,   lo_i - xbar_i + kappa sigma_i <= 0,
//   sigma_i = sqrt(sum_{j>=1} gamma_j X_ij^2 + eps^2),  kappa = sqrt(chi2inv(p, 1)),
// the one-dimensional confidence interval (1.96 for p = 0.95; exact for a Gaussian x_i, and as
// the obstacle constraints' Gaussian scaling otherwise). Two rows per bound; a pure state
// constraint (knots 1..N). eps > 0 keeps sigma differentiable at a deterministic state (after a
// receding-horizon reset) and only tightens the bounds, by kappa eps.

#include <memory>
#include <vector>

#include "gpcddp/ddp/gpc/gpc_system.hpp"
#include "gpcddp/ddp/state_bound_constraint.hpp"

namespace gpcddp::ddp {

class GpcStateBoundConstraints final : public Constraint {
 public:
  /// Throws std::invalid_argument on bad bounds (validateStateBounds), p outside (0, 1) or
  /// eps <= 0.
  GpcStateBoundConstraints(std::shared_ptr<const GpcSystem> system, std::vector<StateBound> bounds,
                           double probability, double epsilon = 1e-4);

  int count() const override { return 2 * static_cast<int>(bounds_.size()); }
  bool dependsOnControl() const override { return false; }
  void calc(ConstraintData& data, int k, const ConstVectorRef& X,
            const ConstVectorRef& u) const override;
  void calcDiff(ConstraintData& data, int k, const ConstVectorRef& X,
                const ConstVectorRef& u) const override;
  /// The problem's state is the system's expanded one, n(K+1).
  void checkSizes(int stateSize, int controlSize, int horizon) const override;

  double kappa() const { return kappa_; }
  const std::vector<StateBound>& bounds() const { return bounds_; }

 private:
  double sigma(int state, const ConstVectorRef& X) const;
  std::shared_ptr<const GpcSystem> system_;
  std::vector<StateBound> bounds_;
  double kappa_, epsilon_;
};

}  // namespace gpcddp::ddp
