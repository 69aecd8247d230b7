#include "gpcddp/ddp/gpc/chance_constraint.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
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

// The bound on lambda_max(Sigma) that the confidence radius uses, from the eigenvalues
// (ascending, >= 0): order 0 is lambda_max itself (the paper's), order p >= 2 the Schatten
// p-norm (sum_i lambda_i^p)^(1/p), a smooth upper bound of lambda_max, at most dim^(1/p) times it.
double spectralBound(const SmallVector& lambdas, int dim, int order) {
  const double top = lambdas[dim - 1];
  if (order == 0 || top <= 0.0) return top;
  double sum = 0.0;
  for (int i = 0; i < dim; ++i) sum += std::pow(lambdas[i] / top, order);
  return top * std::pow(sum, 1.0 / order);
}

// A spectral function phi(lambda(Sigma)) with what its Hessian in Sigma needs (Lewis 1996):
// g_i = dphi/dlambda_i, M_ik = d2phi/dlambda_i dlambda_k and the divided differences
// D_ik = (g_i - g_k) / (lambda_i - lambda_k) (i != k, the limit where they coincide). Then
//   d phi = sum_i g_i v_i^T dSigma v_i,
//   d2 phi[H, H] = sum_ik M_ik (v_i^T H v_i)(v_k^T H v_k) + sum_{i!=k} D_ik (v_i^T H v_k)^2.
struct Spectral {
  double value = 0.0;
  double g[3] = {0, 0, 0};
  double M[3][3] = {};
  double D[3][3] = {};
};

Spectral spectralDerivatives(const SmallVector& lambdas, int dim, int order, double gapMin) {
  Spectral f;
  const double top = lambdas[dim - 1];
  f.value = spectralBound(lambdas, dim, order);
  if (order == 0 || f.value <= 0.0) {
    // lambda_max: not differentiable where it is repeated; the solver's eigenvector gives a
    // valid subgradient and the gaps are floored (gapMin), which bounds the Hessian. At Sigma = 0
    // (every order) this is also the convention: dSigma vanishes there, only <G, d2Sigma> stays.
    f.g[dim - 1] = 1.0;
    for (int k = 0; k < dim - 1; ++k)
      f.D[k][dim - 1] = f.D[dim - 1][k] = 1.0 / std::max(top - lambdas[k], gapMin);
    return f;
  }
  double r[3];  // lambda_i / phi, in [0, 1]
  for (int i = 0; i < dim; ++i) r[i] = lambdas[i] / f.value;
  for (int i = 0; i < dim; ++i) f.g[i] = std::pow(r[i], order - 1);
  for (int i = 0; i < dim; ++i)
    for (int k = 0; k < dim; ++k) {
      f.M[i][k] =
          (order - 1) / f.value * ((i == k ? std::pow(r[i], order - 2) : 0.0) - f.g[i] * f.g[k]);
      if (i == k) continue;
      // (r_i^(p-1) - r_k^(p-1)) / (r_i - r_k) / phi = sum_m r_i^m r_k^(p-2-m) / phi.
      double sum = 0.0;
      for (int e = 0; e <= order - 2; ++e) sum += std::pow(r[i], e) * std::pow(r[k], order - 2 - e);
      f.D[i][k] = sum / f.value;
    }
  return f;
}

}  // namespace

GpcChanceConstraints::GpcChanceConstraints(std::shared_ptr<const GpcSystem> system,
                                           std::vector<int> positions,
                                           std::vector<BallObstacle> obstacles, double probability,
                                           std::shared_ptr<ConfidenceScaling> scaling,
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
  setBoundOrder(kDefaultBoundOrder);
  defaultScale_ = GaussianScaling::chiSquareQuantile(probability_, dim);
}

void GpcChanceConstraints::checkSizes(int stateSize, int, int horizon) const {
  system_->requireExpandedSize(stateSize, "GpcChanceConstraints");
  if (s_.size() > 0 && s_.size() != horizon + 1)
    throw std::invalid_argument("GpcChanceConstraints: s(p) holds " + std::to_string(s_.size()) +
                                " knots, the problem's horizon N = " + std::to_string(horizon) +
                                " has " + std::to_string(horizon + 1));
}

double GpcChanceConstraints::scaleAt(int k) const {
  if (s_.size() == 0) return defaultScale_;
  if (k < 0 || k >= s_.size())
    throw std::out_of_range("GpcChanceConstraints: knot " + std::to_string(k) + " is beyond the " +
                            std::to_string(s_.size()) + " knots of the last s(p) refresh");
  return s_[k];
}

void GpcChanceConstraints::resizeScaling(Eigen::Index knots) {
  if (s_.size() == knots) return;
  s_ = Eigen::VectorXd::Constant(knots, defaultScale_);
  fresh_ = s_;
}

void GpcChanceConstraints::setForm(ObstacleForm form) {
  form_ = form;
}

void GpcChanceConstraints::setBoundOrder(int order) {
  if (order != 0 && (order < 2 || order > kMaxBoundOrder))
    throw std::invalid_argument("GpcChanceConstraints: bound order " + std::to_string(order) +
                                " is out of range: 0 (lambda_max) or 2.." +
                                std::to_string(kMaxBoundOrder));
  boundOrder_ = order;
}

void GpcChanceConstraints::setScaling(const Eigen::VectorXd& s) {
  if (s.size() < 2 || !s.allFinite() || (s.array() < 0.0).any())
    throw std::invalid_argument("setScaling: one finite value >= 0 per knot (N + 1 >= 2)");
  resizeScaling(s.size());
  s_ = s;
}

void GpcChanceConstraints::onNominalTrajectory(const ConstMatrixRef& states,
                                               const ConstMatrixRef&) {
  resizeScaling(states.cols());
  scaling_->compute(*system_, positions_, states, probability_, s_);
}

void GpcChanceConstraints::onNominalStep(const ConstMatrixRef& states,
                                         const ConstMatrixRef& controls) {
  if (relaxation_ == 1.0) {
    onNominalTrajectory(states, controls);
    return;
  }
  resizeScaling(states.cols());
  scaling_->compute(*system_, positions_, states, probability_, fresh_);
  s_ += relaxation_ * (fresh_ - s_);
}

void GpcChanceConstraints::setScalingRelaxation(double beta) {
  if (!(beta > 0.0 && beta <= 1.0))
    throw std::invalid_argument("GpcChanceConstraints: scaling relaxation " + std::to_string(beta) +
                                " is out of range: (0, 1]");
  relaxation_ = beta;
}

double GpcChanceConstraints::confidenceRadius(int k, const ConstVectorRef& X) const {
  const int dim = static_cast<int>(positions_.size());
  const SmallMatrix sigma = positionCovariance(*system_, positions_, X);
  Eigen::SelfAdjointEigenSolver<SmallMatrix> eig(sigma, Eigen::EigenvaluesOnly);
  const double bound = spectralBound(eig.eigenvalues().cwiseMax(0.0), dim, boundOrder_);
  return std::sqrt(scaleAt(k) * bound + epsilon_ * epsilon_);
}

namespace {
// The local Hessian's scratch of calcDiff (see there), for dim position coordinates and K1 terms.
std::size_t scratchSize(int dim, int K1) {
  const std::size_t nLocal = static_cast<std::size_t>(dim) * K1;
  const std::size_t pairs = static_cast<std::size_t>(dim) * (dim + 1) / 2;
  return nLocal * (nLocal + pairs + dim + 2) + nLocal;
}
}  // namespace

struct GpcChanceConstraints::Data final : ConstraintData {
  Data(int count, int n, int m, std::size_t scratchSize)
      : ConstraintData(count, n, m), scratch(scratchSize, 0.0) {}
  std::vector<double> scratch;
};

std::unique_ptr<ConstraintData> GpcChanceConstraints::createData(int stateSize,
                                                                 int controlSize) const {
  return std::make_unique<Data>(count(), stateSize, controlSize,
                                scratchSize(static_cast<int>(positions_.size()), system_->terms()));
}

void GpcChanceConstraints::calc(ConstraintData& data, int k, const ConstVectorRef& X,
                                const ConstVectorRef&) const {
  VectorXd& g = data.g;
  const double rho = confidenceRadius(k, X);
  const int dim = static_cast<int>(positions_.size());
  for (std::size_t o = 0; o < obstacles_.size(); ++o) {
    double dist2 = 0.0;
    for (int a = 0; a < dim; ++a) {
      const double e = X[system_->index(positions_[a], 0)] - obstacles_[o].center[a];
      dist2 += e * e;
    }
    const double reach = obstacles_[o].radius + rho;
    g[static_cast<Eigen::Index>(o)] = form_ == ObstacleForm::Squared
                                          ? reach * reach - dist2
                                          : reach - std::sqrt(dist2 + kDistanceSmoothing);
  }
}

void GpcChanceConstraints::calcDiff(ConstraintData& d, int k, const ConstVectorRef& X,
                                    const ConstVectorRef&) const {
  const int dim = static_cast<int>(positions_.size()), K1 = system_->terms();
  const auto& gamma = system_->basis().norms();
  const double s = scaleAt(k);
  // Position coefficients Z (dim x K1), covariance and its eigen-decomposition.
  auto z = [&](int a, int j) { return X[system_->index(positions_[a], j)]; };
  Eigen::SelfAdjointEigenSolver<SmallMatrix> eig(positionCovariance(*system_, positions_, X));
  const SmallVector lambdas = eig.eigenvalues().cwiseMax(0.0);
  const SmallMatrix& V = eig.eigenvectors();
  const double gapMin = gapFloor * std::max(lambdas[dim - 1], epsilon_ * epsilon_ / s);
  const Spectral f = spectralDerivatives(lambdas, dim, boundOrder_, gapMin);
  const double rho = std::sqrt(s * f.value + epsilon_ * epsilon_);

  // Local variables y = (a, j), flat index a * K1 + j, are the position coefficients; the
  // coefficients of position a sit at rows positions[a] K1 + j of X. The local Hessians are
  // stored column-major ([q * nLocal + p] holds entry (p, q)), so that the final Hessians are
  // written one contiguous column segment at a time. Scratch is the knot's own (sized by
  // createData), so concurrent knots never share it and calls do not allocate.
  const int nLocal = dim * K1, pairs = dim * (dim + 1) / 2;
  auto first = [&](int a) { return system_->index(positions_[a], 0); };
  auto* data = dynamic_cast<Data*>(&d);
  if (data == nullptr)
    throw std::invalid_argument(
        "GpcChanceConstraints::calcDiff: data not made by GpcChanceConstraints::createData");
  double* w = data->scratch.data();      // dim x K1: w[i * K1 + j] = v_i^T Z_j
  double* T = w + dim * K1;              // pairs x nLocal: T_ik(y) = v_i^T dSigma/dy v_k, i <= k
  double* U = T + pairs * nLocal;        // dim x nLocal: U_i = sum_k M_ik T_kk
  double* gradBound = U + dim * nLocal;  // nLocal
  double* gradRho = gradBound + nLocal;  // nLocal
  double* hess = gradRho + nLocal;       // nLocal x nLocal: of the bound, then of rho
  auto at = [nLocal](double* m, int p, int q) -> double& { return m[q * nLocal + p]; };
  auto pairIndex = [dim](int i, int k) { return i * dim - i * (i - 1) / 2 + (k - i); };  // i <= k
  for (int i = 0; i < dim; ++i)
    for (int j = 0; j < K1; ++j) {
      double sum = 0.0;
      for (int a = 0; a < dim; ++a) sum += V(a, i) * z(a, j);
      w[i * K1 + j] = sum;
    }
  // dSigma/dZ(a, j) = gamma_j (e_a Z_j^T + Z_j e_a^T), j >= 1 (the mean does not enter Sigma).
  for (int i = 0; i < dim; ++i)
    for (int k = i; k < dim; ++k) {
      double* t = T + pairIndex(i, k) * nLocal;
      for (int a = 0; a < dim; ++a)
        for (int j = 0; j < K1; ++j)
          t[a * K1 + j] =
              j == 0 ? 0.0 : gamma[j] * (V(a, i) * w[k * K1 + j] + w[i * K1 + j] * V(a, k));
    }
  // Gradient of the bound: sum_i g_i T_ii.
  for (int p = 0; p < nLocal; ++p) {
    double sum = 0.0;
    for (int i = 0; i < dim; ++i) sum += f.g[i] * T[pairIndex(i, i) * nLocal + p];
    gradBound[p] = sum;
  }
  // Hessian of the bound: sum_ik M_ik T_ii T_kk^T + 2 sum_{i<k} D_ik T_ik T_ik^T (the spectral
  // part) + <G, d2Sigma>, with G = sum_i g_i v_i v_i^T and d2Sigma/dZ(a,j)dZ(b,h) =
  // gamma_j delta_jh (e_a e_b^T + e_b e_a^T), i.e. the term 2 gamma_j delta_jh G_ab.
  for (int i = 0; i < dim; ++i)
    for (int p = 0; p < nLocal; ++p) {
      double sum = 0.0;
      for (int k = 0; k < dim; ++k) sum += f.M[i][k] * T[pairIndex(k, k) * nLocal + p];
      U[i * nLocal + p] = sum;
    }
  std::fill(hess, hess + static_cast<std::size_t>(nLocal) * nLocal, 0.0);
  for (int q = 0; q < nLocal; ++q)
    for (int p = 0; p < nLocal; ++p) {
      double sum = 0.0;
      for (int i = 0; i < dim; ++i) {
        sum += T[pairIndex(i, i) * nLocal + p] * U[i * nLocal + q];
        for (int k = i + 1; k < dim; ++k) {
          const double* t = T + pairIndex(i, k) * nLocal;
          sum += 2.0 * f.D[i][k] * t[p] * t[q];
        }
      }
      at(hess, p, q) = sum;
    }
  for (int a = 0; a < dim; ++a)
    for (int b = 0; b < dim; ++b) {
      double G = 0.0;
      for (int i = 0; i < dim; ++i) G += f.g[i] * V(a, i) * V(b, i);
      for (int j = 1; j < K1; ++j) at(hess, a * K1 + j, b * K1 + j) += 2.0 * gamma[j] * G;
    }
  // rho = sqrt(s bound + eps^2); its Hessian in place of the bound's.
  for (int p = 0; p < nLocal; ++p) gradRho[p] = s * gradBound[p] / (2.0 * rho);
  for (int q = 0; q < nLocal; ++q)
    for (int p = 0; p < nLocal; ++p)
      at(hess, p, q) = s * at(hess, p, q) / (2.0 * rho) -
                       s * s * gradBound[p] * gradBound[q] / (4.0 * rho * rho * rho);

  for (std::size_t o = 0; o < obstacles_.size(); ++o) {
    const auto row = static_cast<Eigen::Index>(o);
    d.gx.row(row).setZero();
    d.gu.row(row).setZero();
    d.gxx[o].setZero();
    d.guu[o].setZero();
    d.gux[o].setZero();
    const double reach = obstacles_[o].radius + rho;
    // Squared form: G = reach^2 - |e|^2, dG = 2 reach drho - 2 e, d2G = 2 drho drho^T +
    // 2 reach d2rho - 2 I. Distance form: G = reach - |e|, dG = drho - e / |e|,
    // d2G = d2rho - (I - e e^T / |e|^2) / |e|, |e| smoothed (kDistanceSmoothing).
    const bool squared = form_ == ObstacleForm::Squared;
    double e[kMax] = {0, 0, 0}, dist2 = kDistanceSmoothing;
    for (int a = 0; a < dim; ++a) {
      e[a] = z(a, 0) - obstacles_[o].center[a];
      dist2 += e[a] * e[a];
    }
    const double dist = std::sqrt(dist2);
    const double rhoScale = squared ? 2.0 * reach : 1.0;
    for (int a = 0; a < dim; ++a)
      for (int j = 0; j < K1; ++j) {
        double grad = rhoScale * gradRho[a * K1 + j];
        if (j == 0) grad -= squared ? 2.0 * e[a] : e[a] / dist;
        d.gx(row, first(a) + j) = grad;
      }
    // Column (b, h) of the Hessian, position block a: rows first(a) .. first(a) + K1 - 1.
    auto& out = d.gxx[o];
    const double outerScale = squared ? 2.0 : 0.0;
    for (int b = 0; b < dim; ++b)
      for (int h = 0; h < K1; ++h) {
        const int q = b * K1 + h;
        double* column = out.col(first(b) + h).data();
        const double gq = gradRho[q];
        const double* hessColumn = &at(hess, 0, q);
        for (int a = 0; a < dim; ++a) {
          double* target = column + first(a);
          const double* gp = gradRho + a * K1;
          const double* hp = hessColumn + a * K1;
          for (int j = 0; j < K1; ++j) target[j] = outerScale * gp[j] * gq + rhoScale * hp[j];
        }
      }
    // The mean's distance term on the mean coefficients.
    for (int a = 0; a < dim; ++a)
      for (int b = 0; b < dim; ++b)
        out(first(a), first(b)) -=
            squared ? (a == b ? 2.0 : 0.0) : ((a == b ? 1.0 : 0.0) - e[a] * e[b] / dist2) / dist;
  }
}

}  // namespace gpcddp::ddp
