#include "gpcddp/ddp/quadratic_tracking_cost.hpp"

#include <stdexcept>

namespace gpcddp::ddp {
namespace {

void requireSymmetric(const MatrixXd& m, const char* name) {
  if (m.rows() != m.cols() || !m.isApprox(m.transpose(), 1e-12))
    throw std::invalid_argument(std::string("QuadraticTrackingCost: ") + name +
                                " must be square and symmetric");
}

}  // namespace

QuadraticTrackingCost::QuadraticTrackingCost(MatrixXd a, MatrixXd aFinal, MatrixXd r,
                                             MatrixXd desired)
    : a_(std::move(a)), aFinal_(std::move(aFinal)), r_(std::move(r)) {
  requireSymmetric(a_, "A");
  requireSymmetric(aFinal_, "A_f");
  requireSymmetric(r_, "R");
  if (aFinal_.rows() != a_.rows())
    throw std::invalid_argument("QuadraticTrackingCost: A and A_f differ in size");
  setDesired(std::move(desired));
}

void QuadraticTrackingCost::setDesired(MatrixXd desired) {
  if (desired.rows() != a_.rows() || desired.cols() < 1)
    throw std::invalid_argument("QuadraticTrackingCost: desired trajectory needs n rows");
  desired_ = std::move(desired);
}

// lazyProduct: coefficient-wise evaluation, so no temporary vector is allocated.
double QuadraticTrackingCost::running(int k, const ConstVectorRef& x,
                                      const ConstVectorRef& u) const {
  const auto dx = x - desired_.col(desiredColumn(k));
  return 0.5 * dx.dot(a_.lazyProduct(dx)) + 0.5 * u.dot(r_.lazyProduct(u));
}

void QuadraticTrackingCost::runningDerivatives(int k, const ConstVectorRef& x,
                                               const ConstVectorRef& u, CostDerivatives& d) const {
  d.lx.noalias() = a_.lazyProduct(x - desired_.col(desiredColumn(k)));
  d.lu.noalias() = r_.lazyProduct(u);
  d.lxx = a_;
  d.luu = r_;
  d.lux.setZero();
}

double QuadraticTrackingCost::terminal(const ConstVectorRef& x) const {
  const auto dx = x - desired_.col(desired_.cols() - 1);
  return 0.5 * dx.dot(aFinal_.lazyProduct(dx));
}

void QuadraticTrackingCost::terminalDerivatives(const ConstVectorRef& x, CostDerivatives& d) const {
  d.lx.noalias() = aFinal_.lazyProduct(x - desired_.col(desired_.cols() - 1));
  d.lxx = aFinal_;
  d.lu.setZero();
  d.luu.setZero();
  d.lux.setZero();
}

}  // namespace gpcddp::ddp
