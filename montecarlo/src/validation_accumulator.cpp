#include "gpcddp/montecarlo/validation_accumulator.hpp"

#include <cmath>
#include <stdexcept>

#include "gpcddp/montecarlo/monte_carlo_scaling.hpp"

namespace gpcddp::montecarlo {

ValidationAccumulator::ValidationAccumulator(int stateSize, int knots, ObstacleSet obstacles,
                                             const Prediction* prediction)
    : n_(stateSize), knots_(knots), obstacles_(std::move(obstacles)) {
  if (stateSize < 1 || knots < 1)
    throw std::invalid_argument("ValidationAccumulator: state size and knots must be >= 1");
  mean_.assign(knots, VectorXd::Zero(n_));
  m2_.assign(knots, MatrixXd::Zero(n_, n_));
  knotCollisions_ = VectorXd::Zero(knots);
  inside_ = VectorXd::Zero(knots);
  delta_ = VectorXd::Zero(n_);
  if (prediction) {
    if (static_cast<int>(prediction->mean.size()) != knots ||
        static_cast<int>(prediction->covariance.size()) != knots)
      throw std::invalid_argument(
          "ValidationAccumulator: the prediction needs one moment per knot");
    hasPrediction_ = true;
    prediction_ = *prediction;
    hasCoverage_ = prediction->scaling.size() == knots && !obstacles_.positions.empty();
    if (hasCoverage_) {
      const int dim = static_cast<int>(obstacles_.positions.size());
      for (int k = 0; k < knots; ++k) {
        MatrixXd sigma(dim, dim);
        for (int a = 0; a < dim; ++a)
          for (int b = 0; b < dim; ++b)
            sigma(a, b) =
                prediction->covariance[k](obstacles_.positions[a], obstacles_.positions[b]);
        predictedPosition_.emplace_back(sigma);
      }
    }
  }
}

bool ValidationAccumulator::insideConfidenceRegion(int k, const Realization& r) const {
  const int dim = static_cast<int>(obstacles_.positions.size());
  const auto& eig = predictedPosition_[static_cast<std::size_t>(k)];
  double lmax = std::max(0.0, eig.eigenvalues()[dim - 1]), magnitude = 0.0;
  for (int b = 0; b < dim; ++b)
    magnitude = std::max(magnitude, std::abs(prediction_.mean[k][obstacles_.positions[b]]));
  // A spread at the rounding level of the mean is none, as for the estimator of s(p).
  if (ddp::GpcSystem::isRoundingSpread(lmax, magnitude)) lmax = 0.0;
  double d2 = 0.0;
  for (int a = 0; a < dim; ++a) {
    double proj = 0.0;  // eigenvector a . (z - zbar)
    for (int b = 0; b < dim; ++b)
      proj += eig.eigenvectors()(b, a) *
              (r.states(obstacles_.positions[b], k) - prediction_.mean[k][obstacles_.positions[b]]);
    const double l = eig.eigenvalues()[a], f = prediction_.varianceFloor;
    if (lmax > 0 && (f > 0 || l > 1e-10 * lmax))
      // f = 0: the Mahalanobis distance; f > 0: every direction has a finite weight, at most
      // (1 + f) / (f l_max), as in the estimator of s(p).
      d2 += proj * proj * flooredWeight(l, lmax, f);
    else if (std::abs(proj) > 1e-9)
      return false;  // a deviation along a direction the model says has no spread
  }
  return d2 <= prediction_.scaling[k] * (1 + 1e-12);
}

void ValidationAccumulator::add(const Realization& r, Eigen::Ref<Eigen::VectorXd> collisions) {
  if (r.states.rows() != n_ || r.states.cols() != knots_)
    throw std::invalid_argument("ValidationAccumulator::add: states must be n x (N+1)");
  if (collisions.size() != knots_)
    throw std::invalid_argument("ValidationAccumulator::add: collisions must have N+1 entries");
  ++realizations_;
  bool collided = false;
  for (int k = 0; k < knots_; ++k) {
    double inside = 0.0;
    for (std::size_t o = 0; o < obstacles_.centers.size(); ++o) {
      double d2 = 0.0;
      for (std::size_t a = 0; a < obstacles_.positions.size(); ++a) {
        const double e = r.states(obstacles_.positions[a], k) -
                         obstacles_.centers[o][static_cast<Eigen::Index>(a)];
        d2 += e * e;
      }
      if (d2 < obstacles_.radii[o] * obstacles_.radii[o]) inside = 1.0;
    }
    collisions[k] = inside;
    collided = collided || inside > 0.0;
  }
  if (r.status == RealizationStatus::NonFiniteState) return;
  ++finite_;
  if (collided) ++collided_;
  knotCollisions_ += collisions;
  for (int k = 0; k < knots_; ++k) {
    // Welford: mean += delta / count; M2 += delta (x - mean_new)^T.
    delta_ = r.states.col(k) - mean_[k];
    mean_[k] += delta_ / finite_;
    m2_[k].noalias() += delta_ * (r.states.col(k) - mean_[k]).transpose();
    if (hasCoverage_ && insideConfidenceRegion(k, r)) inside_[k] += 1.0;
  }
}

ValidationStatistics ValidationAccumulator::statistics() const {
  ValidationStatistics st;
  st.realizations = realizations_;
  st.finiteRealizations = finite_;
  const int F = finite_;
  st.mean = mean_;
  st.covariance.assign(knots_, MatrixXd::Zero(n_, n_));
  if (F > 1)
    for (int k = 0; k < knots_; ++k) {
      // Symmetrized: the Welford sum is symmetric only up to rounding.
      st.covariance[k] = 0.5 * (m2_[k] + m2_[k].transpose()) / (F - 1);
    }
  st.knotCollisionRate = F > 0 ? VectorXd(knotCollisions_ / F) : VectorXd::Zero(knots_);
  st.collisionProbability = F > 0 ? clopperPearson(collided_, F) : ProportionInterval{};
  if (hasPrediction_ && F > 1) {
    st.meanError = VectorXd::Zero(knots_);
    st.stdRelativeError = VectorXd::Zero(knots_);
    for (int k = 0; k < knots_; ++k)
      for (int i = 0; i < n_; ++i) {
        const double sdEmp = std::sqrt(std::max(0.0, st.covariance[k](i, i)));
        const double sdGpc = std::sqrt(std::max(0.0, prediction_.covariance[k](i, i)));
        const double scale = std::max(sdEmp, 1e-12);
        st.meanError[k] =
            std::max(st.meanError[k], std::abs(prediction_.mean[k][i] - st.mean[k][i]) / scale);
        if (sdEmp > 1e-12)
          st.stdRelativeError[k] = std::max(st.stdRelativeError[k], std::abs(sdGpc / sdEmp - 1.0));
      }
    if (hasCoverage_) st.coverage = inside_ / F;
  }
  return st;
}

}  // namespace gpcddp::montecarlo
