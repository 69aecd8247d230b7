#pragma once
// Deterministic keep-out ball (circle in 2-D, sphere in 3-D) on selected state coordinates:
//   g(x) = r - ||z - c|| <= 0,  z = (x[i_1], ..., x[i_d]),
// in the distance form the gPC chance constraint uses too (ObstacleForm::Distance), so that a
// violation of g is a penetration depth in metres and the solver's constraint tolerance is a
// length. ||z - c|| is smoothed as sqrt(|e|^2 + kDistanceSmoothing) so the gradient exists at
// the centre. A pure state constraint (imposed at knots 1..N). Used by the deterministic MPC
// CDDP baseline and the nonlinear solver tests; the gPC chance constraint lives in gpc/.

#include <vector>

#include "gpcddp/ddp/constraint.hpp"

namespace gpcddp::ddp {

class BallObstacleConstraint final : public Constraint {
 public:
  static constexpr double kDistanceSmoothing = 1e-12;  ///< [m^2]

  /// positionIndices: which state coordinates form z (2 or 3 of them); center: same size;
  /// radius [m] >= 0.
  BallObstacleConstraint(std::vector<int> positionIndices, VectorXd center, double radius);

  int count() const override { return 1; }
  bool dependsOnControl() const override { return false; }
  void calc(ConstraintData& data, int k, const ConstVectorRef& x,
            const ConstVectorRef& u) const override;
  void calcDiff(ConstraintData& data, int k, const ConstVectorRef& x,
                const ConstVectorRef& u) const override;
  /// Every position index below the state size.
  void checkSizes(int stateSize, int controlSize, int horizon) const override;

  const VectorXd& center() const { return center_; }
  double radius() const { return radius_; }

 private:
  std::vector<int> indices_;
  VectorXd center_;
  double radius_;
};

}  // namespace gpcddp::ddp
