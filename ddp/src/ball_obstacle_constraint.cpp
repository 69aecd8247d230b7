#include "gpcddp/ddp/ball_obstacle_constraint.hpp"

#include <cmath>
#include <stdexcept>

namespace gpcddp::ddp {

BallObstacleConstraint::BallObstacleConstraint(std::vector<int> positionIndices, VectorXd center,
                                               double radius)
    : indices_(std::move(positionIndices)), center_(std::move(center)), radius_(radius) {
  if (indices_.empty() || static_cast<Eigen::Index>(indices_.size()) != center_.size())
    throw std::invalid_argument("BallObstacleConstraint: one center coordinate per index");
  if (!std::isfinite(radius_) || radius_ < 0.0)
    throw std::invalid_argument("BallObstacleConstraint: radius must be finite and >= 0");
}

void BallObstacleConstraint::evaluate(int, const ConstVectorRef& x, const ConstVectorRef&,
                                      VectorRef g) const {
  double dist2 = 0.0;
  for (std::size_t i = 0; i < indices_.size(); ++i) {
    const double e = x[indices_[i]] - center_[static_cast<Eigen::Index>(i)];
    dist2 += e * e;
  }
  g[0] = radius_ * radius_ - dist2;
}

void BallObstacleConstraint::derivatives(int, const ConstVectorRef& x, const ConstVectorRef&,
                                         ConstraintDerivatives& d) const {
  d.gx.setZero();
  d.gu.setZero();
  d.gxx[0].setZero();
  d.guu[0].setZero();
  d.gux[0].setZero();
  for (std::size_t i = 0; i < indices_.size(); ++i) {
    const int j = indices_[i];
    d.gx(0, j) = -2.0 * (x[j] - center_[static_cast<Eigen::Index>(i)]);
    d.gxx[0](j, j) = -2.0;
  }
}

}  // namespace gpcddp::ddp
