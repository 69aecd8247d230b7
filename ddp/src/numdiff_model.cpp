#include "gpcddp/ddp/numdiff_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace gpcddp::ddp {
namespace {

// Stack vectors of at most NumDiffModel::kMaxSize entries: no heap allocation.
using StackVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, NumDiffModel::kMaxSize, 1>;

double stateStep(double h, double v) {
  return h * std::max(1.0, std::abs(v));
}
double parameterStep(double h, double v) {
  return h * std::max(std::abs(v), 1e-300);
}

// Column j of a Jacobian by central differences: perturb entry j of `v` (a copy of the point,
// restored on return) by +-step and difference f.
template <class Vector, class F>
void centralColumn(F&& f, Vector& v, Eigen::Index j, double step, Vector& plus, Vector& minus,
                   MatrixRef jacobian) {
  const double v0 = v[j];
  v[j] = v0 + step;
  f(v, plus);
  v[j] = v0 - step;
  f(v, minus);
  v[j] = v0;
  jacobian.col(j) = (plus - minus) / (2.0 * step);
}

// Column by column (a column is the derivative with respect to one variable, and the scales of
// the variables differ by orders of magnitude): the largest |analytic - numeric| relative to
// max(1, the column's largest |numeric|).
// A non-finite entry (e.g. one the model left unwritten: the checker fills its outputs with NaN
// first) counts as an infinite deviation.
double deviation(const MatrixXd& analytic, const MatrixXd& numeric) {
  if (!analytic.allFinite()) return std::numeric_limits<double>::infinity();
  double worst = 0.0;
  for (Eigen::Index j = 0; j < numeric.cols(); ++j) {
    const double scale = std::max(1.0, numeric.col(j).cwiseAbs().maxCoeff());
    worst = std::max(worst, (analytic.col(j) - numeric.col(j)).cwiseAbs().maxCoeff() / scale);
  }
  return worst;
}

}  // namespace

NumDiffModel::NumDiffModel(std::shared_ptr<const ParametricModel> model, double step)
    : model_(std::move(model)), step_(step) {
  if (!model_) throw std::invalid_argument("NumDiffModel: null model");
  if (!(step_ > 0.0) || !std::isfinite(step_))
    throw std::invalid_argument("NumDiffModel: step " + std::to_string(step_) +
                                " is out of range: must be > 0");
  for (int size : {model_->stateSize(), model_->controlSize(), model_->parameterSize()})
    if (size > kMaxSize)
      throw std::invalid_argument("NumDiffModel: a model size of " + std::to_string(size) +
                                  " is above the largest supported, " + std::to_string(kMaxSize));
}

void NumDiffModel::calc(const ConstVectorRef& x, const ConstVectorRef& u,
                        const ConstVectorRef& zeta, VectorRef xNext) const {
  model_->calc(x, u, zeta, xNext);
}

void NumDiffModel::calcDiff(const ConstVectorRef& x, const ConstVectorRef& u,
                            const ConstVectorRef& zeta, MatrixRef fx, MatrixRef fu,
                            MatrixRef fzeta) const {
  const int n = stateSize();
  StackVector plus(n), minus(n), xv = x, uv = u, zv = zeta;
  for (Eigen::Index j = 0; j < xv.size(); ++j)
    centralColumn([&](const StackVector& v, StackVector& out) { model_->calc(v, u, zeta, out); },
                  xv, j, stateStep(step_, x[j]), plus, minus, fx);
  for (Eigen::Index j = 0; j < uv.size(); ++j)
    centralColumn([&](const StackVector& v, StackVector& out) { model_->calc(x, v, zeta, out); },
                  uv, j, stateStep(step_, u[j]), plus, minus, fu);
  if (fzeta.size() == 0) return;  // optional
  for (Eigen::Index j = 0; j < zv.size(); ++j)
    centralColumn([&](const StackVector& v, StackVector& out) { model_->calc(x, u, v, out); }, zv,
                  j, parameterStep(step_, zeta[j]), plus, minus, fzeta);
}

double DerivativeCheck::worst() const {
  return std::max({fx, fu, fzeta, combined, hxx, hux, huu});
}

DerivativeCheck checkDerivatives(const ParametricModel& model, const VectorXd& x, const VectorXd& u,
                                 const VectorXd& zeta, const VectorXd& w, double step) {
  const int n = model.stateSize(), m = model.controlSize(), p = model.parameterSize();
  if (x.size() != n || u.size() != m || zeta.size() != p || w.size() != n)
    throw std::invalid_argument("checkDerivatives: x and w need " + std::to_string(n) +
                                " entries, u " + std::to_string(m) + ", zeta " + std::to_string(p));
  // Jacobians: the analytic ones against the wrapper's central differences.
  const auto shared = std::shared_ptr<const ParametricModel>(&model, [](const ParametricModel*) {});
  const NumDiffModel numeric(shared, step);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  MatrixXd fx = MatrixXd::Constant(n, n, nan), fu = MatrixXd::Constant(n, m, nan),
           fz = MatrixXd::Constant(n, p, nan), nfx(n, n), nfu(n, m), nfz(n, p);
  model.calcDiff(x, u, zeta, fx, fu, fz);
  numeric.calcDiff(x, u, zeta, nfx, nfu, nfz);
  DerivativeCheck check;
  check.fx = deviation(fx, nfx);
  check.fu = deviation(fu, nfu);
  check.fzeta = deviation(fz, nfz);
  // The combined call gives what the separate ones give.
  VectorXd next(n), nextCombined = VectorXd::Constant(n, nan);
  MatrixXd fxC = MatrixXd::Constant(n, n, nan), fuC = MatrixXd::Constant(n, m, nan);
  model.calc(x, u, zeta, next);
  model.calcWithDiff(x, u, zeta, nextCombined, fxC, fuC);
  check.combined =
      std::max({deviation(nextCombined, next), deviation(fxC, fx), deviation(fuC, fu)});
  if (!model.hasHessianProduct()) return check;
  // Hessian products: d/d(x, u) of (fx^T w, fu^T w) by central differences of the analytic
  // Jacobians.
  MatrixXd hxx = MatrixXd::Constant(n, n, nan), hux = MatrixXd::Constant(m, n, nan),
           huu = MatrixXd::Constant(m, m, nan);
  model.calcHessianProduct(x, u, zeta, w, hxx, hux, huu);
  MatrixXd d(n + m, n + m), jx(n, n), ju(n, m), none(0, 0);
  VectorXd xu(n + m), plus(n + m), minus(n + m);
  xu << x, u;
  auto gradient = [&](const VectorXd& z, VectorXd& out) {
    model.calcDiff(z.head(n), z.tail(m), zeta, jx, ju, none);
    out << jx.transpose() * w, ju.transpose() * w;
  };
  for (int j = 0; j < n + m; ++j)
    centralColumn(gradient, xu, j, stateStep(step, xu[j]), plus, minus, d);
  check.hxx = deviation(hxx, d.topLeftCorner(n, n));
  check.hux = deviation(hux, d.bottomLeftCorner(m, n));
  check.huu = deviation(huu, d.bottomRightCorner(m, m));
  return check;
}

}  // namespace gpcddp::ddp
