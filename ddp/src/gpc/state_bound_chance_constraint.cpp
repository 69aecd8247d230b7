#include "gpcddp/ddp/gpc/state_bound_chance_constraint.hpp"

#include <cmath>
#include <stdexcept>

#include "gpcddp/ddp/gpc/confidence_scaling.hpp"

namespace gpcddp::ddp {

GpcStateBoundConstraints::GpcStateBoundConstraints(std::shared_ptr<const GpcSystem> system,
                                                   std::vector<StateBound> bounds,
                                                   double probability, double epsilon)
    : system_(std::move(system)), bounds_(std::move(bounds)), epsilon_(epsilon) {
  if (!system_) throw std::invalid_argument("GpcStateBoundConstraints: null system");
  validateStateBounds(bounds_, system_->stateSize());
  kappa_ = std::sqrt(GaussianScaling::chiSquareQuantile(probability, 1));
  if (!(epsilon_ > 0.0))
    throw std::invalid_argument("GpcStateBoundConstraints: epsilon must be > 0");
}

double GpcStateBoundConstraints::sigma(int state, const ConstVectorRef& X) const {
  const auto& gamma = system_->basis().norms();
  double variance = epsilon_ * epsilon_;
  for (int j = 1; j < system_->terms(); ++j) {
    const double c = X[system_->index(state, j)];
    variance += gamma[j] * c * c;
  }
  return std::sqrt(variance);
}

void GpcStateBoundConstraints::calc(ConstraintData& data, int, const ConstVectorRef& X,
                                    const ConstVectorRef&) const {
  VectorXd& g = data.g;
  for (std::size_t b = 0; b < bounds_.size(); ++b) {
    const int i = bounds_[b].state;
    const double mean = X[system_->index(i, 0)], spread = kappa_ * sigma(i, X);
    const auto row = static_cast<Eigen::Index>(2 * b);
    g[row] = mean + spread - bounds_[b].upper;
    g[row + 1] = bounds_[b].lower - mean + spread;
  }
}

void GpcStateBoundConstraints::calcDiff(ConstraintData& d, int, const ConstVectorRef& X,
                                        const ConstVectorRef&) const {
  const auto& gamma = system_->basis().norms();
  const int K1 = system_->terms();
  d.gx.setZero();
  d.gu.setZero();
  for (std::size_t b = 0; b < bounds_.size(); ++b) {
    const int i = bounds_[b].state;
    const double s = sigma(i, X);
    const auto row = static_cast<Eigen::Index>(2 * b);
    // d sigma / dX_ij = gamma_j X_ij / sigma; d2 sigma = diag(gamma) / sigma - g g^T / sigma.
    MatrixXd& upper = d.gxx[2 * b];
    upper.setZero();
    d.gx(row, system_->index(i, 0)) = 1.0;
    d.gx(row + 1, system_->index(i, 0)) = -1.0;
    for (int j = 1; j < K1; ++j) {
      const int a = system_->index(i, j);
      const double gj = gamma[j] * X[a] / s;
      d.gx(row, a) = d.gx(row + 1, a) = kappa_ * gj;
      for (int h = 1; h < K1; ++h) {
        const int c = system_->index(i, h);
        upper(a, c) = -kappa_ * gj * gamma[h] * X[c] / (s * s);
      }
      upper(a, a) += kappa_ * gamma[j] / s;
    }
    d.gxx[2 * b + 1] = upper;  // the spread enters both rows alike; the mean is linear
    d.guu[2 * b].setZero();
    d.guu[2 * b + 1].setZero();
    d.gux[2 * b].setZero();
    d.gux[2 * b + 1].setZero();
  }
}

void GpcStateBoundConstraints::checkSizes(int stateSize, int, int) const {
  system_->requireExpandedSize(stateSize, "GpcStateBoundConstraints");
}

}  // namespace gpcddp::ddp
