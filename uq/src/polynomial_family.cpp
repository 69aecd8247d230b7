#include "gpcddp/uq/polynomial_family.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace gpcddp::uq {
namespace {

void requireParameterAboveMinusOne(const char* family, const char* name, double value) {
  if (!std::isfinite(value) || value <= -1.0) {
    std::ostringstream msg;
    msg << family << " parameter " << name << " = " << value << " is out of range: must be > -1";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

PolynomialFamily PolynomialFamily::hermite() {
  return {FamilyKind::Hermite, 0.0, 0.0};
}
PolynomialFamily PolynomialFamily::legendre() {
  return {FamilyKind::Legendre, 0.0, 0.0};
}

PolynomialFamily PolynomialFamily::laguerre(double alpha) {
  requireParameterAboveMinusOne("laguerre", "alpha", alpha);
  return {FamilyKind::Laguerre, alpha, 0.0};
}

PolynomialFamily PolynomialFamily::jacobi(double alpha, double beta) {
  requireParameterAboveMinusOne("jacobi", "alpha", alpha);
  requireParameterAboveMinusOne("jacobi", "beta", beta);
  return {FamilyKind::Jacobi, alpha, beta};
}

PolynomialFamily PolynomialFamily::discretized(MonicRecurrence recurrence) {
  const std::size_t n = recurrence.alpha.size();
  if (n == 0 || recurrence.beta.size() != n)
    throw std::invalid_argument("discretized family: alpha and beta need the same size >= 1");
  if (recurrence.beta[0] != 1.0)
    throw std::invalid_argument("discretized family: beta_0 must be 1 (a probability measure)");
  for (std::size_t k = 0; k < n; ++k)
    if (!std::isfinite(recurrence.alpha[k]) || !std::isfinite(recurrence.beta[k]) ||
        !(recurrence.beta[k] > 0.0))
      throw std::invalid_argument("discretized family: coefficient " + std::to_string(k) +
                                  " is not finite or beta <= 0");
  PolynomialFamily f(FamilyKind::Discretized, 0.0, 0.0);
  f.table_ = std::make_shared<const MonicRecurrence>(std::move(recurrence));
  return f;
}

int PolynomialFamily::maxDegree() const {
  return kind_ == FamilyKind::Discretized ? static_cast<int>(table_->alpha.size()) - 1
                                          : std::numeric_limits<int>::max();
}

std::string PolynomialFamily::name() const {
  switch (kind_) {
    case FamilyKind::Discretized:
      return "discretized";
    case FamilyKind::Hermite:
      return "hermite";
    case FamilyKind::Legendre:
      return "legendre";
    case FamilyKind::Laguerre:
      return "laguerre";
    case FamilyKind::Jacobi:
      return "jacobi";
  }
  return "unknown";
}

Recurrence PolynomialFamily::recurrence(int n) const {
  const double nn = n;
  switch (kind_) {
    case FamilyKind::Discretized:
      if (n < 0 || n >= static_cast<int>(table_->alpha.size()))
        throw std::out_of_range("discretized family: degree " + std::to_string(n + 1) +
                                " beyond its table (" + std::to_string(table_->alpha.size() - 1) +
                                ")");
      return {1.0, -table_->alpha[static_cast<std::size_t>(n)],
              n == 0 ? 0.0 : table_->beta[static_cast<std::size_t>(n)]};
    case FamilyKind::Hermite:  // He_{n+1} = x He_n - n He_{n-1}
      return {1.0, 0.0, nn};
    case FamilyKind::Legendre:  // (n+1) P_{n+1} = (2n+1) x P_n - n P_{n-1}
      return {(2.0 * nn + 1.0) / (nn + 1.0), 0.0, nn / (nn + 1.0)};
    case FamilyKind::Laguerre:  // (n+1) L_{n+1} = (2n+1+a-x) L_n - (n+a) L_{n-1}
      return {-1.0 / (nn + 1.0), (2.0 * nn + 1.0 + alpha_) / (nn + 1.0),
              (nn + alpha_) / (nn + 1.0)};
    case FamilyKind::Jacobi: {
      const double a = alpha_, b = beta_, s = a + b;
      if (n == 0) return {0.5 * (s + 2.0), 0.5 * (a - b), 0.0};  // P_1 = ((s+2)x + a-b)/2
      const double t = 2.0 * nn + s;                             // > 0 for n >= 1
      const double den = 2.0 * (nn + 1.0) * (nn + s + 1.0) * t;
      return {(t + 1.0) * (t + 2.0) * t / den, (a * a - b * b) * (t + 1.0) / den,
              2.0 * (nn + a) * (nn + b) * (t + 2.0) / den};
    }
  }
  return {};
}

double PolynomialFamily::monicDiagonal(int n) const {
  const Recurrence r = recurrence(n);
  return -r.b / r.a;
}

double PolynomialFamily::monicOffDiagonalSquared(int n) const {
  // Closed forms where they are cheap and exact; the general conversion c_n / (a_n a_{n-1}).
  const double nn = n;
  switch (kind_) {
    case FamilyKind::Discretized:
      return recurrence(n).c;
    case FamilyKind::Hermite:
      return nn;
    case FamilyKind::Legendre:
      return nn * nn / (4.0 * nn * nn - 1.0);
    case FamilyKind::Laguerre:
      return nn * (nn + alpha_);
    case FamilyKind::Jacobi: {
      const Recurrence now = recurrence(n), before = recurrence(n - 1);
      return now.c / (now.a * before.a);
    }
  }
  return 0.0;
}

double PolynomialFamily::norm(int n) const {
  // From the recurrence: <phi_n^2> / <phi_{n-1}^2> = c_n a_{n-1} / a_n (exact for any
  // three-term family); a product of n well-conditioned factors.
  double h = 1.0;
  for (int k = 1; k <= n; ++k) {
    const Recurrence now = recurrence(k), before = recurrence(k - 1);
    h *= now.c * before.a / now.a;
  }
  return h;
}

double PolynomialFamily::density(double x) const {
  using std::numbers::pi;
  switch (kind_) {
    case FamilyKind::Discretized:
      throw std::logic_error("a discretized family has no tabulated density");
    case FamilyKind::Hermite:
      return std::exp(-0.5 * x * x) / std::sqrt(2.0 * pi);
    case FamilyKind::Legendre:
      return (x >= -1.0 && x <= 1.0) ? 0.5 : 0.0;
    case FamilyKind::Laguerre:
      if (x < 0.0) return 0.0;
      return std::exp(alpha_ * std::log(x) - x - std::lgamma(alpha_ + 1.0));
    case FamilyKind::Jacobi: {
      if (x < -1.0 || x > 1.0) return 0.0;
      const double a = alpha_, b = beta_;
      const double logB = std::lgamma(a + 1.0) + std::lgamma(b + 1.0) - std::lgamma(a + b + 2.0);
      return std::exp(a * std::log1p(-x) + b * std::log1p(x) - (a + b + 1.0) * std::log(2.0) -
                      logB);
    }
  }
  return 0.0;
}

double PolynomialFamily::supportLower() const {
  switch (kind_) {
    case FamilyKind::Discretized:
      return table_->lower;
    case FamilyKind::Hermite:
      return -std::numeric_limits<double>::infinity();
    case FamilyKind::Laguerre:
      return 0.0;
    default:
      return -1.0;
  }
}

double PolynomialFamily::supportUpper() const {
  switch (kind_) {
    case FamilyKind::Discretized:
      return table_->upper;
    case FamilyKind::Hermite:
    case FamilyKind::Laguerre:
      return std::numeric_limits<double>::infinity();
    default:
      return 1.0;
  }
}

void PolynomialFamily::evaluate(double x, double* values, int count) const {
  if (count <= 0) return;
  values[0] = 1.0;
  double previous = 0.0;
  for (int n = 0; n + 1 < count; ++n) {
    const Recurrence r = recurrence(n);
    values[n + 1] = (r.a * x + r.b) * values[n] - r.c * previous;
    previous = values[n];
  }
}

void PolynomialFamily::evaluate(double x, Eigen::Ref<Eigen::VectorXd> values) const {
  evaluate(x, values.data(), static_cast<int>(values.size()));
}

void PolynomialFamily::evaluate(double x, Eigen::Ref<Eigen::VectorXd> values,
                                Eigen::Ref<Eigen::VectorXd> derivatives) const {
  if (values.size() != derivatives.size())
    throw std::invalid_argument(
        "PolynomialFamily::evaluate: values and derivatives differ in size");
  const Eigen::Index count = values.size();
  if (count == 0) return;
  values[0] = 1.0;
  derivatives[0] = 0.0;
  for (Eigen::Index n = 0; n + 1 < count; ++n) {
    const Recurrence r = recurrence(static_cast<int>(n));
    const double prevValue = n > 0 ? values[n - 1] : 0.0;
    const double prevDerivative = n > 0 ? derivatives[n - 1] : 0.0;
    values[n + 1] = (r.a * x + r.b) * values[n] - r.c * prevValue;
    derivatives[n + 1] = r.a * values[n] + (r.a * x + r.b) * derivatives[n] - r.c * prevDerivative;
  }
}

}  // namespace gpcddp::uq
