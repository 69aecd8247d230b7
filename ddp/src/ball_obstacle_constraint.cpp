#include "gpcddp/ddp/ball_obstacle_constraint.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace gpcddp::ddp {

BallObstacleConstraint::BallObstacleConstraint(std::vector<int> positionIndices, VectorXd center,
                                               double radius)
    : indices_(std::move(positionIndices)), center_(std::move(center)), radius_(radius) {
  if (indices_.empty() || static_cast<Eigen::Index>(indices_.size()) != center_.size())
    throw std::invalid_argument("BallObstacleConstraint: one center coordinate per index");
  if (!std::isfinite(radius_) || radius_ < 0.0)
    throw std::invalid_argument("BallObstacleConstraint: radius must be finite and >= 0");
}

void BallObstacleConstraint::calc(ConstraintData& data, int, const ConstVectorRef& x,
                                  const ConstVectorRef&) const {
  VectorXd& g = data.g;
  double dist2 = kDistanceSmoothing;
  for (std::size_t i = 0; i < indices_.size(); ++i) {
    const double e = x[indices_[i]] - center_[static_cast<Eigen::Index>(i)];
    dist2 += e * e;
  }
  g[0] = radius_ - std::sqrt(dist2);
}

// dg = -e / |e|, d2g = -(I - e e^T / |e|^2) / |e| on the position coordinates.
void BallObstacleConstraint::calcDiff(ConstraintData& d, int, const ConstVectorRef& x,
                                      const ConstVectorRef&) const {
  d.gx.setZero();
  d.gu.setZero();
  d.gxx[0].setZero();
  d.guu[0].setZero();
  d.gux[0].setZero();
  double dist2 = kDistanceSmoothing;
  for (std::size_t i = 0; i < indices_.size(); ++i) {
    const double e = x[indices_[i]] - center_[static_cast<Eigen::Index>(i)];
    dist2 += e * e;
  }
  const double dist = std::sqrt(dist2);
  for (std::size_t a = 0; a < indices_.size(); ++a) {
    const int ja = indices_[a];
    const double ea = x[ja] - center_[static_cast<Eigen::Index>(a)];
    d.gx(0, ja) = -ea / dist;
    for (std::size_t b = 0; b < indices_.size(); ++b) {
      const int jb = indices_[b];
      const double eb = x[jb] - center_[static_cast<Eigen::Index>(b)];
      d.gxx[0](ja, jb) = ea * eb / (dist2 * dist) - (a == b ? 1.0 / dist : 0.0);
    }
  }
}

void BallObstacleConstraint::checkSizes(int stateSize, int, int) const {
  for (int i : indices_)
    if (i < 0 || i >= stateSize)
      throw std::invalid_argument("BallObstacleConstraint: position index " + std::to_string(i) +
                                  " is out of range for a state of size " +
                                  std::to_string(stateSize));
}

}  // namespace gpcddp::ddp
