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
    : a_(std::move(a)),
      aFinal_(std::move(aFinal)),
      r_(std::move(r)),
      uRef_(VectorXd::Zero(r_.rows())),
      aWeight_(a_),
      aFinalWeight_(aFinal_),
      rWeight_(r_) {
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

void QuadraticTrackingCost::checkSizes(int stateSize, int controlSize, int horizon) const {
  auto mismatch = [](const std::string& what, Eigen::Index have, int need) {
    throw std::invalid_argument("QuadraticTrackingCost: " + what + " has size " +
                                std::to_string(have) + ", the problem needs " +
                                std::to_string(need));
  };
  if (a_.rows() != stateSize) mismatch("A (state weight)", a_.rows(), stateSize);
  if (r_.rows() != controlSize) mismatch("R (control weight)", r_.rows(), controlSize);
  if (desired_.cols() != 1 && desired_.cols() < horizon + 1)
    throw std::invalid_argument("QuadraticTrackingCost: the desired trajectory has " +
                                std::to_string(desired_.cols()) +
                                " columns: 1, or at least N + 1 = " + std::to_string(horizon + 1));
}

void QuadraticTrackingCost::setControlReference(VectorXd reference) {
  if (reference.size() != r_.rows() || !reference.allFinite())
    throw std::invalid_argument("QuadraticTrackingCost: control reference needs m finite entries");
  uRef_ = std::move(reference);
}

void QuadraticTrackingCost::setDesiredColumn(int k, const ConstVectorRef& x) {
  if (k < 0 || k >= desired_.cols() || x.size() != desired_.rows())
    throw std::invalid_argument("QuadraticTrackingCost: desired column out of range");
  desired_.col(k) = x;
}

QuadraticTrackingCost::Weight::Weight(const MatrixXd& m)
    : diagonal(m.rows() == m.cols() &&
               (m.array() != 0.0).count() == (m.diagonal().array() != 0.0).count()),
      entries(diagonal ? VectorXd(m.diagonal()) : VectorXd()) {}

// lazyProduct: coefficient-wise evaluation, so no temporary vector is allocated. Off-diagonal
// zeros add nothing to those sums, so the diagonal path gives the same values.
template <typename Delta>
double QuadraticTrackingCost::quadraticForm(const MatrixXd& m, const Weight& w, const Delta& dx) {
  return w.diagonal ? dx.dot(w.entries.cwiseProduct(dx)) : dx.dot(m.lazyProduct(dx));
}

template <typename Delta>
void QuadraticTrackingCost::gradient(const MatrixXd& m, const Weight& w, const Delta& dx,
                                     VectorRef out) {
  if (w.diagonal)
    out = w.entries.cwiseProduct(dx);
  else
    out.noalias() = m.lazyProduct(dx);
}

double QuadraticTrackingCost::running(int k, const ConstVectorRef& x,
                                      const ConstVectorRef& u) const {
  const auto dx = x - desired_.col(desiredColumn(k));
  return 0.5 * quadraticForm(a_, aWeight_, dx) + 0.5 * quadraticForm(r_, rWeight_, u - uRef_);
}

void QuadraticTrackingCost::calc(CostData& data, int k, const ConstVectorRef& x,
                                 const ConstVectorRef& u) const {
  data.value = running(k, x, u);
}

void QuadraticTrackingCost::calcTerminal(CostData& data, const ConstVectorRef& x) const {
  data.value = terminal(x);
}

void QuadraticTrackingCost::calcDiff(CostData& d, int k, const ConstVectorRef& x,
                                     const ConstVectorRef& u) const {
  gradient(a_, aWeight_, x - desired_.col(desiredColumn(k)), d.lx);
  gradient(r_, rWeight_, u - uRef_, d.lu);
  d.lxx = a_;
  d.luu = r_;
  d.lux.setZero();
}

double QuadraticTrackingCost::terminal(const ConstVectorRef& x) const {
  return 0.5 * quadraticForm(aFinal_, aFinalWeight_, x - desired_.col(desired_.cols() - 1));
}

void QuadraticTrackingCost::calcDiffTerminal(CostData& d, const ConstVectorRef& x) const {
  gradient(aFinal_, aFinalWeight_, x - desired_.col(desired_.cols() - 1), d.lx);
  d.lxx = aFinal_;
  d.lu.setZero();
  d.luu.setZero();
  d.lux.setZero();
}

}  // namespace gpcddp::ddp
