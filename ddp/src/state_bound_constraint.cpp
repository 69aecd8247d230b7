#include "gpcddp/ddp/state_bound_constraint.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace gpcddp::ddp {

void validateStateBounds(const std::vector<StateBound>& bounds, int stateSize) {
  if (bounds.empty()) throw std::invalid_argument("state bounds: the list is empty");
  for (const auto& b : bounds) {
    if (b.state < 0 || (stateSize >= 0 && b.state >= stateSize))
      throw std::invalid_argument("state bounds: state index " + std::to_string(b.state) +
                                  " is out of range");
    if (!std::isfinite(b.lower) || !std::isfinite(b.upper) || !(b.lower < b.upper))
      throw std::invalid_argument("state bounds: state " + std::to_string(b.state) +
                                  " needs finite bounds with lower < upper");
  }
}

std::vector<StateBound> tightenedStateBounds(std::vector<StateBound> bounds, double margin) {
  for (auto& b : bounds) {
    if (!(b.upper - b.lower > 2.0 * margin))
      throw std::invalid_argument("state bounds: state " + std::to_string(b.state) +
                                  " is narrower than twice the margin " + std::to_string(margin));
    b.lower += margin;
    b.upper -= margin;
  }
  return bounds;
}

StateBoundConstraint::StateBoundConstraint(std::vector<StateBound> bounds)
    : bounds_(std::move(bounds)) {
  validateStateBounds(bounds_, -1);
}

void StateBoundConstraint::calc(ConstraintData& data, int, const ConstVectorRef& x,
                                const ConstVectorRef&) const {
  VectorXd& g = data.g;
  for (std::size_t b = 0; b < bounds_.size(); ++b) {
    const auto row = static_cast<Eigen::Index>(2 * b);
    const double v = x[bounds_[b].state];
    g[row] = v - bounds_[b].upper;
    g[row + 1] = bounds_[b].lower - v;
  }
}

void StateBoundConstraint::calcDiff(ConstraintData& d, int, const ConstVectorRef&,
                                    const ConstVectorRef&) const {
  d.gx.setZero();
  d.gu.setZero();
  for (std::size_t b = 0; b < bounds_.size(); ++b) {
    const auto row = static_cast<Eigen::Index>(2 * b);
    d.gx(row, bounds_[b].state) = 1.0;
    d.gx(row + 1, bounds_[b].state) = -1.0;
    d.gxx[2 * b].setZero();
    d.gxx[2 * b + 1].setZero();
    d.guu[2 * b].setZero();
    d.guu[2 * b + 1].setZero();
    d.gux[2 * b].setZero();
    d.gux[2 * b + 1].setZero();
  }
}

void StateBoundConstraint::checkSizes(int stateSize, int, int) const {
  validateStateBounds(bounds_, stateSize);
}

}  // namespace gpcddp::ddp
