#include "gpcddp/ddp/gpc/chance_constraint.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace gpcddp::ddp {
namespace {

constexpr int kMax = GpcChanceConstraints::kMaxDimension;
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMax, kMax>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMax, 1>;

// Covariance of the constrained coordinates from the coefficients X: sum_{j>=1} gamma_j Z_j Z_j^T.
SmallMatrix positionCovariance(const GpcSystem& system, const std::vector<int>& positions,
                               const ConstVectorRef& X) {
  const int dim = static_cast<int>(positions.size()), K1 = system.terms();
  const auto& gamma = system.basis().norms();
  SmallMatrix sigma = SmallMatrix::Zero(dim, dim);
  for (int a = 0; a < dim; ++a)
    for (int b = 0; b < dim; ++b)
      for (int j = 1; j < K1; ++j)
        sigma(a, b) +=
            gamma[j] * X[system.index(positions[a], j)] * X[system.index(positions[b], j)];
  return sigma;
}

}  // namespace

GpcChanceConstraints::GpcChanceConstraints(std::shared_ptr<const GpcSystem> system,
                                           std::vector<int> positions,
                                           std::vector<BallObstacle> obstacles, double probability,
                                           std::shared_ptr<ConfidenceScaling> scaling, int horizon,
                                           double epsilon)
    : system_(std::move(system)),
      positions_(std::move(positions)),
      obstacles_(std::move(obstacles)),
      probability_(probability),
      scaling_(std::move(scaling)),
      epsilon_(epsilon) {
  if (!system_ || !scaling_)
    throw std::invalid_argument("GpcChanceConstraints: null system or scaling");
  const int dim = static_cast<int>(positions_.size());
  if (dim < 1 || dim > kMax)
    throw std::invalid_argument("GpcChanceConstraints: need 1 to 3 positions");
  for (int p : positions_)
    if (p < 0 || p >= system_->stateSize())
      throw std::invalid_argument("GpcChanceConstraints: position index out of range");
  if (obstacles_.empty()) throw std::invalid_argument("GpcChanceConstraints: no obstacles");
  for (const auto& o : obstacles_) {
    if (o.center.size() != dim)
      throw std::invalid_argument("GpcChanceConstraints: obstacle center must have " +
                                  std::to_string(dim) + " coordinates");
    if (!std::isfinite(o.radius) || o.radius < 0.0)
      throw std::invalid_argument("GpcChanceConstraints: obstacle radius must be >= 0");
  }
  if (!(probability_ > 0.0 && probability_ < 1.0))
    throw std::invalid_argument("GpcChanceConstraints: probability p must be in (0, 1)");
  if (!(epsilon_ > 0.0)) throw std::invalid_argument("GpcChanceConstraints: epsilon must be > 0");
  if (horizon < 1) throw std::invalid_argument("GpcChanceConstraints: horizon must be >= 1");
  s_ =
      Eigen::VectorXd::Constant(horizon + 1, GaussianScaling::chiSquareQuantile(probability_, dim));
}

void GpcChanceConstraints::setScaling(const Eigen::VectorXd& s) {
  if (s.size() != s_.size()) throw std::invalid_argument("setScaling: one value per knot");
  s_ = s;
}

void GpcChanceConstraints::onNominalTrajectory(const ConstMatrixRef& states,
                                               const ConstMatrixRef&) {
  scaling_->compute(*system_, positions_, states, probability_, s_);
}

double GpcChanceConstraints::confidenceRadius(int k, const ConstVectorRef& X) const {
  const int dim = static_cast<int>(positions_.size());
  const SmallMatrix sigma = positionCovariance(*system_, positions_, X);
  Eigen::SelfAdjointEigenSolver<SmallMatrix> eig(sigma, Eigen::EigenvaluesOnly);
  const double lambda = std::max(0.0, eig.eigenvalues()[dim - 1]);
  return std::sqrt(s_[k] * lambda + epsilon_ * epsilon_);
}

void GpcChanceConstraints::evaluate(int k, const ConstVectorRef& X, const ConstVectorRef&,
                                    VectorRef g) const {
  const double rho = confidenceRadius(k, X);
  const int dim = static_cast<int>(positions_.size());
  for (std::size_t o = 0; o < obstacles_.size(); ++o) {
    double dist2 = 0.0;
    for (int a = 0; a < dim; ++a) {
      const double e = X[system_->index(positions_[a], 0)] - obstacles_[o].center[a];
      dist2 += e * e;
    }
    const double reach = obstacles_[o].radius + rho;
    g[static_cast<Eigen::Index>(o)] = reach * reach - dist2;
  }
}

void GpcChanceConstraints::derivatives(int k, const ConstVectorRef& X, const ConstVectorRef&,
                                       ConstraintDerivatives& d) const {
  const int dim = static_cast<int>(positions_.size()), K1 = system_->terms();
  const auto& gamma = system_->basis().norms();
  const double s = s_[k];
  // Position coefficients Z (dim x K1) and covariance.
  auto z = [&](int a, int j) { return X[system_->index(positions_[a], j)]; };
  Eigen::SelfAdjointEigenSolver<SmallMatrix> eig(positionCovariance(*system_, positions_, X));
  const double lambda = std::max(0.0, eig.eigenvalues()[dim - 1]);
  const SmallVector v = eig.eigenvectors().col(dim - 1);
  const double rho = std::sqrt(s * lambda + epsilon_ * epsilon_);
  const double gapMin = gapFloor * std::max(lambda, epsilon_ * epsilon_ / s);

  // Local variables y = (a, j), flat index a * K1 + j, are the position coefficients; the
  // coefficients of position a sit at rows positions[a] K1 + j of X. The local Hessians are
  // stored column-major ([q * nLocal + p] holds entry (p, q)), so that the final Hessians are
  // written one contiguous column segment at a time. Scratch is thread-local (sized on first
  // use), so concurrent knots never share it and repeated calls do not allocate.
  const int nLocal = dim * K1;
  auto first = [&](int a) { return system_->index(positions_[a], 0); };
  thread_local std::vector<double> scratch;
  const std::size_t need = static_cast<std::size_t>(nLocal) * (nLocal + 3) + K1;
  if (scratch.size() < need) scratch.resize(need);
  double* w = scratch.data();             // K1: w_j = v^T Z_j
  double* gradLambda = w + K1;            // nLocal
  double* gradRho = gradLambda + nLocal;  // nLocal
  double* t = gradRho + nLocal;           // nLocal
  double* hessLambda = t + nLocal;        // nLocal x nLocal
  auto at = [nLocal](double* m, int p, int q) -> double& { return m[q * nLocal + p]; };
  for (int j = 0; j < K1; ++j) {
    w[j] = 0.0;
    for (int a = 0; a < dim; ++a) w[j] += v[a] * z(a, j);
  }
  for (std::size_t o = 0; o < obstacles_.size(); ++o) {
    d.gx.row(static_cast<Eigen::Index>(o)).setZero();
    d.gxx[o].setZero();
    d.gu.row(static_cast<Eigen::Index>(o)).setZero();
    d.guu[o].setZero();
    d.gux[o].setZero();
  }
  // d lambda / d Z(a, j) = 2 gamma_j v_a w_j  (j >= 1)
  for (int a = 0; a < dim; ++a)
    for (int j = 0; j < K1; ++j)
      gradLambda[a * K1 + j] = j == 0 ? 0.0 : 2.0 * gamma[j] * v[a] * w[j];
  // v^T d2Sigma v = 2 gamma_j delta_jh v_a v_b
  std::fill(hessLambda, hessLambda + nLocal * nLocal, 0.0);
  for (int a = 0; a < dim; ++a)
    for (int b = 0; b < dim; ++b)
      for (int j = 1; j < K1; ++j)
        at(hessLambda, a * K1 + j, b * K1 + j) += 2.0 * gamma[j] * v[a] * v[b];
  // Eigenvector part (Nelson): 2 sum_k t_k t_k^T / (lambda - lambda_k),
  // t_k(a, j) = v^T dSigma/dZ(a,j) u_k = gamma_j (u_k,a w_j + v_a u_k^T Z_j).
  for (int kk = 0; kk < dim - 1; ++kk) {
    const SmallVector uk = eig.eigenvectors().col(kk);
    const double gap = std::max(lambda - eig.eigenvalues()[kk], gapMin);
    for (int j = 0; j < K1; ++j) {
      double y = 0.0;
      for (int b = 0; b < dim; ++b) y += uk[b] * z(b, j);
      for (int a = 0; a < dim; ++a)
        t[a * K1 + j] = j == 0 ? 0.0 : gamma[j] * (uk[a] * w[j] + v[a] * y);
    }
    for (int q = 0; q < nLocal; ++q)
      for (int p = 0; p < nLocal; ++p) at(hessLambda, p, q) += 2.0 * t[p] * t[q] / gap;
  }
  // rho = sqrt(s lambda + eps^2)
  for (int p = 0; p < nLocal; ++p) gradRho[p] = s * gradLambda[p] / (2.0 * rho);
  // Hessian of rho, once for all obstacles, in place of the Hessian of lambda.
  double* hessRho = hessLambda;
  for (int q = 0; q < nLocal; ++q)
    for (int p = 0; p < nLocal; ++p)
      at(hessRho, p, q) = s * at(hessLambda, p, q) / (2.0 * rho) -
                          s * s * gradLambda[p] * gradLambda[q] / (4.0 * rho * rho * rho);

  for (std::size_t o = 0; o < obstacles_.size(); ++o) {
    const double reach = obstacles_[o].radius + rho;
    auto& hess = d.gxx[o];
    const auto row = static_cast<Eigen::Index>(o);
    for (int a = 0; a < dim; ++a)
      for (int j = 0; j < K1; ++j) {
        double grad = 2.0 * reach * gradRho[a * K1 + j];
        if (j == 0) grad -= 2.0 * (z(a, 0) - obstacles_[o].center[a]);
        d.gx(row, first(a) + j) = grad;
      }
    // Column (b, h) of the Hessian, position block a: rows first(a) .. first(a) + K1 - 1.
    for (int b = 0; b < dim; ++b)
      for (int h = 0; h < K1; ++h) {
        const int q = b * K1 + h;
        double* column = hess.col(first(b) + h).data();
        const double gq = gradRho[q];
        const double* hessColumn = &at(hessRho, 0, q);
        for (int a = 0; a < dim; ++a) {
          double* target = column + first(a);
          const double* gp = gradRho + a * K1;
          const double* hp = hessColumn + a * K1;
          for (int j = 0; j < K1; ++j) target[j] = 2.0 * gp[j] * gq + 2.0 * reach * hp[j];
        }
      }
    // The mean's distance term -||zbar - z_c||^2: -2 on the diagonal of the mean coefficients.
    for (int a = 0; a < dim; ++a) hess(first(a), first(a)) -= 2.0;
  }
}

}  // namespace gpcddp::ddp
