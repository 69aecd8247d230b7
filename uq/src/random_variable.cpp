#include "gpcddp/uq/random_variable.hpp"

#include <algorithm>
#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/gamma.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/triangular.hpp>
#include <boost/math/distributions/weibull.hpp>
#include <charconv>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "gpcddp/uq/gauss_quadrature.hpp"
#include "gpcddp/uq/stieltjes.hpp"

namespace gpcddp::uq {
namespace {

// The value as the shortest text that reads back to it (2.0000001 is not printed as 2).
[[noreturn]] void fail(const std::string& what, double value, const std::string& range) {
  char text[32];
  const auto [end, error] = std::to_chars(text, text + sizeof text, value);
  throw std::invalid_argument(what + " = " + (error == std::errc() ? std::string(text, end) : "?") +
                              " is out of range: " + range);
}

void requireFinite(const char* what, double value) {
  if (!std::isfinite(value)) fail(what, value, "must be finite");
}

}  // namespace

RandomVariable RandomVariable::normal(double mean, double stddev) {
  requireFinite("normal mean", mean);
  if (!std::isfinite(stddev) || stddev < 0.0) fail("normal std", stddev, "must be >= 0");
  // Its variance and the germ map's values must be representable.
  if (!std::isfinite(stddev * stddev)) fail("normal std", stddev, "must be below 1e154");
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
  if (!std::isfinite((high - low) * (high - low)))
    fail("uniform high", high, "must be within 1e154 of low (its variance must be finite)");
  return {Distribution::Uniform,
          PolynomialFamily::legendre(),
          0.5 * (low + high),
          0.5 * (high - low),
          low,
          high,
          0,
          0};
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
  return {Distribution::Beta,
          PolynomialFamily::jacobi(b - 1.0, a - 1.0),
          0.5 * (low + high),
          0.5 * (high - low),
          low,
          high,
          a,
          b};
}

RandomVariable RandomVariable::gamma(double shape, double scale) {
  if (!std::isfinite(shape) || shape <= 0.0) fail("gamma shape", shape, "must be > 0");
  if (!std::isfinite(scale) || scale <= 0.0) fail("gamma scale", scale, "must be > 0");
  if (!std::isfinite(shape * scale * scale))
    fail("gamma scale", scale, "must keep the variance shape * scale^2 finite");
  return {Distribution::Gamma,
          PolynomialFamily::laguerre(shape - 1.0),
          0.0,
          scale,
          shape,
          scale,
          shape,
          0};
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The discretizations' sizes: far beyond the degree 2 * 40 + 1 of the moments the families use.
constexpr int kHermiteNodes = 400, kLegendreNodes = 300;

// Gauss-Legendre nodes and weights on [lo, hi] (Lebesgue weights), n points.
void legendreOn(double lo, double hi, int n, std::vector<double>& x, std::vector<double>& w) {
  const QuadratureRule r = gaussQuadrature(PolynomialFamily::legendre(), n);
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    x.push_back(0.5 * (lo + hi) + 0.5 * (hi - lo) * r.nodes[i]);
    w.push_back((hi - lo) * r.weights[i]);  // the probability weights sum to 1: times length
  }
}

Eigen::VectorXd toVector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

double normalCdf(double z) {
  return 0.5 * std::erfc(-z / std::sqrt(2.0));
}

}  // namespace

RandomVariable RandomVariable::fromMeasure(Distribution d, const Eigen::VectorXd& nodes,
                                           const Eigen::VectorXd& weights, double lower,
                                           double upper, std::vector<double> definition) {
  // Nodes of zero weight (a far tail's below the smallest double) or beyond double (a Weibull
  // node mapped from such a tail) carry nothing.
  std::vector<double> keptX, keptW;
  for (Eigen::Index i = 0; i < nodes.size(); ++i)
    if (weights[i] > 0.0 && std::isfinite(nodes[i]) && std::isfinite(weights[i])) {
      keptX.push_back(nodes[i]);
      keptW.push_back(weights[i]);
    }
  const Eigen::VectorXd x = toVector(keptX), w = toVector(keptW);
  const double total = w.sum();
  const double m = x.dot(w) / total;
  const double s = std::sqrt((x.array() - m).square().matrix().dot(w) / total);
  if (!(s > 0.0) || !std::isfinite(s) || !std::isfinite(m))
    throw std::invalid_argument(
        "its mean or standard deviation is not finite in double, or it has no spread (numbers "
        "too large or too small)");
  const Eigen::VectorXd xi = (x.array() - m) / s;
  const int terms = static_cast<int>(std::min<Eigen::Index>(kDiscretizedDegree + 1, x.size()));
  const PolynomialFamily family = PolynomialFamily::discretized(
      discretizedRecurrence(xi, w, terms, (lower - m) / s, (upper - m) / s));
  return {d, family, m, s, m, s, 0, 0, std::move(definition)};
}

RandomVariable RandomVariable::lognormal(double mu, double sigma) {
  requireFinite("lognormal mu", mu);
  if (!std::isfinite(sigma) || sigma <= 0.0 || sigma > 2.0)
    fail("lognormal sigma", sigma, "must be in (0, 2]");
  const QuadratureRule z = gaussQuadrature(PolynomialFamily::hermite(), kHermiteNodes);
  const Eigen::VectorXd x = (mu + sigma * z.nodes.array()).exp();
  return fromMeasure(Distribution::Lognormal, x, z.weights, 0.0, kInf, {mu, sigma});
}

RandomVariable RandomVariable::truncatedNormal(double mean, double stddev, double low,
                                               double high) {
  requireFinite("truncated normal mean", mean);
  if (!std::isfinite(stddev) || stddev <= 0.0) fail("truncated normal std", stddev, "must be > 0");
  if (std::isnan(low) || std::isnan(high) || !(low < high) || (std::isinf(low) && std::isinf(high)))
    fail("truncated normal high", high, "must be > low, with at most one bound infinite");
  // The parent's mass beyond 40 std is below the smallest double: an infinite bound is cut there.
  const double lo = std::max(low, mean - 40.0 * stddev), hi = std::min(high, mean + 40.0 * stddev);
  if (!(lo < hi)) fail("truncated normal low", low, "leaves no mass within 40 std of the mean");
  std::vector<double> x, w;
  // Pieces of at most 2 std, each with its own rule: spectral accuracy on the Gaussian.
  const int pieces = std::max(1, static_cast<int>(std::ceil((hi - lo) / (2.0 * stddev))));
  for (int p = 0; p < pieces; ++p)
    legendreOn(lo + (hi - lo) * p / pieces, lo + (hi - lo) * (p + 1) / pieces,
               std::max(40, kLegendreNodes / pieces), x, w);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double e = (x[i] - mean) / stddev;
    w[i] *= std::exp(-0.5 * e * e);
  }
  return fromMeasure(Distribution::TruncatedNormal, toVector(x), toVector(w), low, high,
                     {mean, stddev, low, high});
}

RandomVariable RandomVariable::triangular(double low, double mode, double high) {
  requireFinite("triangular low", low);
  requireFinite("triangular high", high);
  if (!(low < high)) fail("triangular high", high, "must be > low");
  if (!(mode >= low && mode <= high)) fail("triangular mode", mode, "must be in [low, high]");
  std::vector<double> x, w;
  // The density is linear on each side of the mode: Gauss-Legendre there is exact.
  if (mode > low) legendreOn(low, mode, kLegendreNodes / 2, x, w);
  if (high > mode) legendreOn(mode, high, kLegendreNodes / 2, x, w);
  for (std::size_t i = 0; i < x.size(); ++i)
    w[i] *= x[i] <= mode ? (mode > low ? (x[i] - low) / (mode - low) : 1.0)
                         : (high > mode ? (high - x[i]) / (high - mode) : 1.0);
  return fromMeasure(Distribution::Triangular, toVector(x), toVector(w), low, high,
                     {low, mode, high});
}

RandomVariable RandomVariable::weibull(double shape, double scale) {
  if (!std::isfinite(shape) || shape < 0.5 || shape > 50.0)
    fail("weibull shape", shape, "must be in [0.5, 50]");
  if (!std::isfinite(scale) || scale <= 0.0) fail("weibull scale", scale, "must be > 0");
  // zeta = F^-1(Phi(z)) = scale (-log(1 - Phi(z)))^(1/shape), 1 - Phi(z) = Phi(-z) in full
  // precision in both tails.
  const QuadratureRule z = gaussQuadrature(PolynomialFamily::hermite(), kHermiteNodes);
  Eigen::VectorXd x(z.size());
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    const double tail = normalCdf(-z.nodes[i]);
    const double t = z.nodes[i] < 0.0 ? -std::log1p(-normalCdf(z.nodes[i])) : -std::log(tail);
    x[i] = scale * std::pow(t, 1.0 / shape);
  }
  return fromMeasure(Distribution::Weibull, x, z.weights, 0.0, kInf, {shape, scale});
}

RandomVariable RandomVariable::empirical(std::vector<double> samples) {
  for (double v : samples) requireFinite("empirical sample", v);
  std::sort(samples.begin(), samples.end());
  std::vector<double> unique = samples;
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
  if (unique.size() < 2)
    throw std::invalid_argument("empirical: needs at least 2 distinct finite samples");
  // The sample as a discrete measure: each distinct value weighted by its count.
  Eigen::VectorXd x(static_cast<Eigen::Index>(unique.size())), w(x.size());
  std::size_t j = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    x[i] = unique[static_cast<std::size_t>(i)];
    double count = 0.0;
    while (j < samples.size() && samples[j] == x[i]) {
      ++count;
      ++j;
    }
    w[i] = count;
  }
  return fromMeasure(Distribution::Empirical, x, w, unique.front(), unique.back(),
                     std::move(samples));
}

std::string RandomVariable::distributionName() const {
  switch (distribution_) {
    case Distribution::Lognormal:
      return "lognormal";
    case Distribution::TruncatedNormal:
      return "truncated_normal";
    case Distribution::Triangular:
      return "triangular";
    case Distribution::Weibull:
      return "weibull";
    case Distribution::Empirical:
      return "empirical";
    case Distribution::Normal:
      return "normal";
    case Distribution::Uniform:
      return "uniform";
    case Distribution::Beta:
      return "beta";
    case Distribution::Gamma:
      return "gamma";
  }
  return "unknown";
}

// phi_1 = (r.a xi + r.b) for every family, so xi = (phi_1 - r.b) / r.a.
double RandomVariable::coefficient1() const {
  return scale_ / family_.recurrence(0).a;
}

double RandomVariable::coefficient0() const {
  const Recurrence r = family_.recurrence(0);
  return offset_ - scale_ * r.b / r.a;
}

double RandomVariable::mean() const {
  return coefficient0();
}

double RandomVariable::variance() const {
  const double c1 = coefficient1();
  return c1 * c1 * family_.norm(1);
}

double RandomVariable::quantile(double u) const {
  if (!(u > 0.0 && u < 1.0)) throw std::invalid_argument("quantile: u must be in (0, 1)");
  return physicalQuantile(u);
}

double RandomVariable::physicalQuantile(double u) const {
  const std::vector<double>& d = definition_;
  switch (distribution_) {
    case Distribution::Lognormal:
      return std::exp(d[0] + d[1] * boost::math::quantile(boost::math::normal_distribution<>(), u));
    case Distribution::TruncatedNormal: {
      const boost::math::normal_distribution<> parent(d[0], d[1]);
      if (d[2] > d[0]) {
        // Both bounds above the mean: in survival probabilities, which keep their relative
        // accuracy in the upper tail (the distribution function rounds to 1 there).
        const double lo = boost::math::cdf(boost::math::complement(parent, d[2]));
        const double hi =
            std::isinf(d[3]) ? 0.0 : boost::math::cdf(boost::math::complement(parent, d[3]));
        const double q = std::max(lo - u * (lo - hi), std::numeric_limits<double>::min());
        return std::clamp(boost::math::quantile(boost::math::complement(parent, q)), d[2], d[3]);
      }
      const double lo = std::isinf(d[2]) ? 0.0 : boost::math::cdf(parent, d[2]);
      const double hi = std::isinf(d[3]) ? 1.0 : boost::math::cdf(parent, d[3]);
      const double q = lo + u * (hi - lo);
      return std::clamp(boost::math::quantile(parent, std::clamp(q, 1e-300, 1.0 - 1e-16)), d[2],
                        d[3]);
    }
    case Distribution::Triangular:
      return boost::math::quantile(boost::math::triangular_distribution<>(d[0], d[1], d[2]), u);
    case Distribution::Weibull:
      return boost::math::quantile(boost::math::weibull_distribution<>(d[0], d[1]), u);
    case Distribution::Empirical: {
      // The sorted sample's order statistic: P(zeta <= x_(i)) = i / N.
      const auto n = static_cast<double>(d.size());
      const auto i = static_cast<std::size_t>(std::min(n - 1.0, std::floor(u * n)));
      return d[i];
    }
    default:
      return toPhysical(germQuantile(u));
  }
}

double RandomVariable::germQuantile(double u) const {
  if (!(u > 0.0 && u < 1.0)) throw std::invalid_argument("germQuantile: u must be in (0, 1)");
  switch (distribution_) {
    case Distribution::Lognormal:
    case Distribution::TruncatedNormal:
    case Distribution::Triangular:
    case Distribution::Weibull:
    case Distribution::Empirical:
      return (physicalQuantile(u) - offset_) / scale_;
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
