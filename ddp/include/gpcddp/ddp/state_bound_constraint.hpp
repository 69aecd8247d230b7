#pragma once
// Bounds on single state coordinates, lo_i <= x_i <= hi_i (e.g. the quadrotor's roll and pitch):
// two rows per bounded coordinate, x_i - hi_i <= 0 and lo_i - x_i <= 0. A pure state constraint
// (knots 1..N). The deterministic MPC's version of GpcStateBoundConstraints.

#include <vector>

#include "gpcddp/ddp/constraint.hpp"

namespace gpcddp::ddp {

struct StateBound {
  int state = 0;       ///< index into x
  double lower = 0.0;  ///< finite, < upper
  double upper = 0.0;
};

class StateBoundConstraint final : public Constraint {
 public:
  /// Throws std::invalid_argument on an empty list, a negative index or lower >= upper.
  explicit StateBoundConstraint(std::vector<StateBound> bounds);

  int count() const override { return 2 * static_cast<int>(bounds_.size()); }
  bool dependsOnControl() const override { return false; }
  void calc(ConstraintData& data, int k, const ConstVectorRef& x,
            const ConstVectorRef& u) const override;
  void calcDiff(ConstraintData& data, int k, const ConstVectorRef& x,
                const ConstVectorRef& u) const override;
  /// Every bounded state index below the state size.
  void checkSizes(int stateSize, int controlSize, int horizon) const override;
  const std::vector<StateBound>& bounds() const { return bounds_; }

 private:
  std::vector<StateBound> bounds_;
};

/// Checks a bound list against a state size (0 <= index < n; n < 0: unchecked), finite bounds
/// with lower < upper; throws std::invalid_argument naming the state.
void validateStateBounds(const std::vector<StateBound>& bounds, int stateSize);

/// The bounds narrowed by margin on each side (e.g. a solver's constraint tolerance, so that an
/// accepted violation stays inside the true bounds, as inflatedObstacles for the obstacles).
/// Throws std::invalid_argument when a bound's width is not larger than 2 margin.
std::vector<StateBound> tightenedStateBounds(std::vector<StateBound> bounds, double margin);

}  // namespace gpcddp::ddp
