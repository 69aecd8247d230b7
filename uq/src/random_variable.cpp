#include "gpcddp/uq/random_variable.hpp"

#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/gamma.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace gpcddp::uq {
namespace {

[[noreturn]] void fail(const std::string& what, double value, const std::string& range) {
  std::ostringstream msg;
  msg << what << " = " << value << " is out of range: " << range;
  throw std::invalid_argument(msg.str());
}

void requireFinite(const char* what, double value) {
  if (!std::isfinite(value)) fail(what, value, "must be finite");
}

}  // namespace

RandomVariable RandomVariable::normal(double mean, double stddev) {
  requireFinite("normal mean", mean);
  if (!std::isfinite(stddev) || stddev < 0.0) fail("normal std", stddev, "must be >= 0");
  return {Distribution::Normal, PolynomialFamily::hermite(), mean, stddev, mean, stddev, 0, 0};
}

RandomVariable RandomVariable::normalFromVariance(double mean, double variance) {
  if (!std::isfinite(variance) || variance < 0.0) fail("normal variance", variance, "must be >= 0");
  return normal(mean, std::sqrt(variance));
}

RandomVariable RandomVariable::uniform(double low, double high) {
  requireFinite("uniform low", low);
  requireFinite("uniform high", high);
  if (high < low) fail("uniform high", high, "must be >= low");
  return {Distribution::Uniform, PolynomialFamily::legendre(), 0.5 * (low + high),
          0.5 * (high - low), low, high, 0, 0};
}

RandomVariable RandomVariable::uniformAround(double mean, double delta) {
  if (!std::isfinite(delta) || delta < 0.0) fail("uniform delta", delta, "must be >= 0");
  return uniform(mean - delta, mean + delta);
}

RandomVariable RandomVariable::beta(double a, double b, double low, double high) {
  if (!std::isfinite(a) || a <= 0.0) fail("beta a", a, "must be > 0");
  if (!std::isfinite(b) || b <= 0.0) fail("beta b", b, "must be > 0");
  requireFinite("beta low", low);
  requireFinite("beta high", high);
  if (high <= low) fail("beta high", high, "must be > low");
  return {Distribution::Beta, PolynomialFamily::jacobi(b - 1.0, a - 1.0), 0.5 * (low + high),
          0.5 * (high - low), low, high, a, b};
}

RandomVariable RandomVariable::gamma(double shape, double scale) {
  if (!std::isfinite(shape) || shape <= 0.0) fail("gamma shape", shape, "must be > 0");
  if (!std::isfinite(scale) || scale <= 0.0) fail("gamma scale", scale, "must be > 0");
  return {Distribution::Gamma, PolynomialFamily::laguerre(shape - 1.0), 0.0, scale, shape, scale,
          shape, 0};
}

std::string RandomVariable::distributionName() const {
  switch (distribution_) {
    case Distribution::Normal: return "normal";
    case Distribution::Uniform: return "uniform";
    case Distribution::Beta: return "beta";
    case Distribution::Gamma: return "gamma";
  }
  return "unknown";
}

// phi_1 = (r.a xi + r.b) for every family, so xi = (phi_1 - r.b) / r.a.
double RandomVariable::coefficient1() const { return scale_ / family_.recurrence(0).a; }

double RandomVariable::coefficient0() const {
  const Recurrence r = family_.recurrence(0);
  return offset_ - scale_ * r.b / r.a;
}

double RandomVariable::mean() const { return coefficient0(); }

double RandomVariable::variance() const {
  const double c1 = coefficient1();
  return c1 * c1 * family_.norm(1);
}

double RandomVariable::germQuantile(double u) const {
  if (!(u > 0.0 && u < 1.0)) throw std::invalid_argument("germQuantile: u must be in (0, 1)");
  switch (distribution_) {
    case Distribution::Normal:
      return boost::math::quantile(boost::math::normal_distribution<>(), u);
    case Distribution::Uniform:
      return 2.0 * u - 1.0;
    case Distribution::Beta:
      return 2.0 * boost::math::quantile(boost::math::beta_distribution<>(shapeA_, shapeB_), u) -
             1.0;
    case Distribution::Gamma:
      return boost::math::quantile(boost::math::gamma_distribution<>(shapeA_, 1.0), u);
  }
  return 0.0;
}

}  // namespace gpcddp::uq
