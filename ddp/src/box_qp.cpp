#include "gpcddp/ddp/box_qp.hpp"

#include <algorithm>
#include <cmath>

namespace gpcddp::ddp {
namespace {

// L L^T y = b for each column b of B, in place: L lower (column-major, leading dimension ld),
// inverse[i] = 1 / L_ii. Size M, or size m at run time for M = 0.
template <int M>
void substituteColumns(const double* l, Eigen::Index ld, const double* inverse, double* B,
                       Eigen::Index cols, Eigen::Index stride, int m = M) {
  const int size = M > 0 ? M : m;
  for (Eigen::Index j = 0; j < cols; ++j) {
    double* b = B + j * stride;
    for (int i = 0; i < size; ++i) {  // L z = b
      const double z = (b[i] *= inverse[i]);
      for (int r = i + 1; r < size; ++r) b[r] -= z * l[r + i * ld];
    }
    for (int i = size - 1; i >= 0; --i) {  // L^T y = z
      double s = 0.0;
      for (int r = i + 1; r < size; ++r) s += l[r + i * ld] * b[r];
      b[i] = (b[i] - s) * inverse[i];
    }
  }
}

}  // namespace

BoxQpSolver::BoxQpSolver(int size)
    : n_(size),
      free_(Eigen::VectorXd::Ones(size)),
      gradient_(size),
      direction_(size),
      candidate_(size),
      reduced_(size, size),
      pivotInverse_(size),
      llt_(size) {}

void BoxQpSolver::factorize() {
  llt_.compute(reduced_);
  if (llt_.info() != Eigen::Success) return;
  for (int i = 0; i < n_; ++i) pivotInverse_[i] = 1.0 / llt_.matrixLLT()(i, i);
  if (n_ == 4) {
    inverse4_.setIdentity();
    llt_.solveInPlace(inverse4_);
  }
}

double BoxQpSolver::objective(const Eigen::Ref<const Eigen::MatrixXd>& h,
                              const Eigen::Ref<const Eigen::VectorXd>& q,
                              const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return 0.5 * x.dot(h.lazyProduct(x)) + q.dot(x);
}

void BoxQpSolver::solveFree(Eigen::Ref<Eigen::MatrixXd> rhs) const {
  for (int i = 0; i < n_; ++i)
    if (free_[i] == 0.0) rhs.row(i).setZero();
  // L L^T y = rhs by substitution, column by column. Eigen's LLT::solveInPlace does the same
  // arithmetic in the same order (a reciprocal of each pivot, then multiplications), but for
  // m x n right-hand sides it sets up its blocked triangular solver, which cost ~15 times the
  // arithmetic for m = 2 (the robot's m x n(K+1) gains).
  const Eigen::MatrixXd& L = llt_.matrixLLT();  // lower triangle
  const double* l = L.data();
  const double* inverse = pivotInverse_.data();
  const Eigen::Index ld = L.outerStride(), cols = rhs.cols(), stride = rhs.outerStride();
  // The control dimensions of the experiments with their loops unrolled (the same expressions).
  switch (n_) {
    case 1:
      substituteColumns<1>(l, ld, inverse, rhs.data(), cols, stride);
      break;
    case 2:
      substituteColumns<2>(l, ld, inverse, rhs.data(), cols, stride);
      break;
    case 4:
      // Four independent 4-wide multiply-adds per column instead of the substitution's chain of
      // dependent ones (the quadrotor's 4 x 72 gains: the substitution was latency-bound).
      for (Eigen::Index j = 0; j < cols; ++j) {
        const Eigen::Vector4d b = rhs.col(j);
        rhs.col(j) = inverse4_ * b;
      }
      break;
    default:
      substituteColumns<0>(l, ld, inverse, rhs.data(), cols, stride, n_);
  }
}

BoxQpResult BoxQpSolver::solve(const Eigen::Ref<const Eigen::MatrixXd>& h,
                               const Eigen::Ref<const Eigen::VectorXd>& q,
                               const Eigen::Ref<const Eigen::VectorXd>& lower,
                               const Eigen::Ref<const Eigen::VectorXd>& upper,
                               Eigen::Ref<Eigen::VectorXd> x) {
  BoxQpResult result;
  x = x.cwiseMax(lower).cwiseMin(upper);
  double value = objective(h, q, x);
  Eigen::VectorXd& candidate = candidate_;  // trial point of the projected line search
  bool factorized = false;

  for (int iter = 0; iter < maxIterations; ++iter) {
    result.iterations = iter + 1;
    gradient_ = q;
    gradient_.noalias() += h * x;
    // Clamped: at a bound with the gradient pointing out of the box.
    int freeCount = 0;
    bool freeSetChanged = !factorized;
    for (int i = 0; i < n_; ++i) {
      const bool clamped =
          (x[i] <= lower[i] && gradient_[i] > 0.0) || (x[i] >= upper[i] && gradient_[i] < 0.0);
      const double f = clamped ? 0.0 : 1.0;
      if (factorized && f != free_[i]) freeSetChanged = true;
      free_[i] = f;
      freeCount += clamped ? 0 : 1;
    }
    if (freeCount == 0) {
      // Factorize the identity so that solveFree() gives zero gains.
      reduced_.setIdentity();
      factorize();
      result.status = BoxQpResult::Status::AllClamped;
      return result;
    }
    if (freeSetChanged) {
      for (int i = 0; i < n_; ++i)
        for (int j = 0; j < n_; ++j)
          reduced_(i, j) = (free_[i] != 0.0 && free_[j] != 0.0) ? h(i, j) : (i == j ? 1.0 : 0.0);
      factorize();
      if (llt_.info() != Eigen::Success) {
        result.status = BoxQpResult::Status::HessianNotPositiveDefinite;
        return result;
      }
      factorized = true;
    }
    double freeGradientNorm = 0.0;
    for (int i = 0; i < n_; ++i)
      if (free_[i] != 0.0) freeGradientNorm = std::max(freeGradientNorm, std::abs(gradient_[i]));
    if (freeGradientNorm < gradientTolerance) {
      result.status = BoxQpResult::Status::Converged;
      return result;
    }
    // Newton step on the free variables; clamped ones stay.
    direction_ = -gradient_.cwiseProduct(free_);
    llt_.solveInPlace(direction_);
    direction_ = direction_.cwiseProduct(free_);
    const double slope = gradient_.dot(direction_);
    if (slope >= 0.0) {
      result.status = BoxQpResult::Status::Converged;
      return result;
    }
    double step = 1.0, newValue = value;
    bool accepted = false;
    while (step > minStep) {
      candidate = (x + step * direction_).cwiseMax(lower).cwiseMin(upper);
      newValue = objective(h, q, candidate);
      if (newValue - value <= armijo * step * slope) {
        accepted = true;
        break;
      }
      step *= 0.5;
    }
    if (!accepted) {
      result.status = BoxQpResult::Status::Converged;
      return result;
    }
    x = candidate;
    const double improvement = value - newValue;
    value = newValue;
    if (improvement < 1e-14 * (1.0 + std::abs(value))) {
      // Recompute the free set at the new point before returning.
      gradient_ = q;
      gradient_.noalias() += h * x;
      bool changed = false;
      for (int i = 0; i < n_; ++i) {
        const bool clamped =
            (x[i] <= lower[i] && gradient_[i] > 0.0) || (x[i] >= upper[i] && gradient_[i] < 0.0);
        if ((clamped ? 0.0 : 1.0) != free_[i]) changed = true;
      }
      if (!changed) {
        result.status = BoxQpResult::Status::Converged;
        return result;
      }
    }
  }
  result.status = BoxQpResult::Status::MaxIterations;
  return result;
}

}  // namespace gpcddp::ddp
