#pragma once
// Scalar random variables with their gPC germ: zeta = toPhysical(xi), xi ~ the family's density.
//
//   distribution              family               germ xi            map zeta(xi)
//   Normal(mean, std)         Hermite              N(0, 1)            mean + std * xi
//   Uniform(low, high)        Legendre             U[-1, 1]           mid + half * xi
//   Beta(a, b) on [low,high]  Jacobi(b-1, a-1)     Jacobi density     low + (high-low)(1+xi)/2
//   Gamma(shape, scale)       Laguerre(shape-1)    Gamma(shape, 1)    scale * xi
//
//   Lognormal(mu, sigma)      Discretized          (zeta - m) / s     m + s * xi
//   TruncatedNormal(...)      Discretized          (zeta - m) / s     m + s * xi
//   Triangular(lo, mode, hi)  Discretized          (zeta - m) / s     m + s * xi
//   Weibull(shape, scale)     Discretized          (zeta - m) / s     m + s * xi
//   Empirical(samples)        Discretized          (zeta - m) / s     m + s * xi
//
// Beta(a, b) is the density t^(a-1) (1-t)^(b-1) / B(a,b) of t = (1+xi)/2 in [0, 1]; the Jacobi
// density (1-xi)^alpha (1+xi)^beta then has alpha = b-1 and beta = a-1. Outside the Askey
// scheme the germ is the standardized variable (m, s its mean and standard deviation) and its
// family comes from the discretized Stieltjes procedure (stieltjes.hpp) on a fine rule of the
// density: Gauss-Hermite in z with zeta = F^-1(Phi(z)) for the lognormal and the Weibull,
// Gauss-Legendre on the support (split at the mode) for the truncated normal and the
// triangular, the sample itself for an empirical distribution. Every map is affine, so zeta has
// the exact two-term expansion zeta = c0 phi_0(xi) + c1 phi_1(xi) (coefficients()).

#include <boost/random/beta_distribution.hpp>
#include <boost/random/gamma_distribution.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_01.hpp>
#include <boost/random/uniform_real_distribution.hpp>
#include <string>
#include <vector>

#include "gpcddp/uq/polynomial_family.hpp"

namespace gpcddp::uq {

enum class Distribution {
  Normal,
  Uniform,
  Beta,
  Gamma,
  Lognormal,
  TruncatedNormal,
  Triangular,
  Weibull,
  Empirical
};

class RandomVariable {
 public:
  /// std >= 0 (std = 0 is a deterministic value). Throws std::invalid_argument otherwise.
  static RandomVariable normal(double mean, double stddev);
  /// The paper's parametrization: variance >= 0.
  static RandomVariable normalFromVariance(double mean, double variance);
  /// low <= high.
  static RandomVariable uniform(double low, double high);
  /// Uniform(mean - delta, mean + delta), the paper's zeta = mu + Delta xi; delta >= 0.
  static RandomVariable uniformAround(double mean, double delta);
  /// a, b > 0 and low < high.
  static RandomVariable beta(double a, double b, double low, double high);
  /// shape > 0, scale > 0.
  static RandomVariable gamma(double shape, double scale);
  /// log(zeta) ~ Normal(mu, sigma), sigma in (0, 2] (beyond, the moments up to degree 2r + 1
  /// exceed what double represents to 1e-12).
  static RandomVariable lognormal(double mu, double sigma);
  /// The Normal(mean, std) conditioned on [low, high] (std > 0, low < high; infinite bounds
  /// allowed, at most one).
  static RandomVariable truncatedNormal(double mean, double stddev, double low, double high);
  /// low <= mode <= high, low < high.
  static RandomVariable triangular(double low, double mode, double high);
  /// Density (k/l) (z/l)^(k-1) exp(-(z/l)^k), shape k in [0.5, 50], scale l > 0.
  static RandomVariable weibull(double shape, double scale);
  /// The sample's distribution (each value with weight 1/N): at least 2 distinct finite values.
  static RandomVariable empirical(std::vector<double> samples);
  /// The highest degree of a Discretized family's polynomials (its Gauss rules have at most
  /// one more point).
  static constexpr int kDiscretizedDegree = 40;

  Distribution distribution() const { return distribution_; }
  /// "normal", "uniform", "beta", "gamma", "lognormal", "truncated_normal", "triangular",
  /// "weibull" or "empirical" (the scenario files' spelling).
  std::string distributionName() const;
  const PolynomialFamily& family() const { return family_; }

  /// zeta(xi) = offset + scale * xi.
  double toPhysical(double xi) const { return offset_ + scale_ * xi; }
  /// d zeta / d xi.
  double scale() const { return scale_; }
  double offset() const { return offset_; }

  /// zeta = coefficient0 * phi_0(xi) + coefficient1 * phi_1(xi) in the family's polynomials.
  double coefficient0() const;
  double coefficient1() const;

  double mean() const;
  double variance() const;

  /// The two numbers that define the distribution: normal (mean, std), uniform (low, high),
  /// beta (low, high) with shapes in shapeA()/shapeB(), gamma (shape, scale); the others
  /// (mean, std), so that xi = (zeta - a) / b, their defining numbers in definition().
  double parameterA() const { return a_; }
  double parameterB() const { return b_; }
  double shapeA() const { return shapeA_; }
  double shapeB() const { return shapeB_; }
  /// What the distribution was made from: lognormal (mu, sigma), truncated normal (mean, std,
  /// low, high), triangular (low, mode, high), weibull (shape, scale), empirical the samples;
  /// empty for the Askey ones.
  const std::vector<double>& definition() const { return definition_; }

  /// Draws one germ xi from the family's density with Boost.Random (platform-independent).
  template <class Engine>
  double sampleGerm(Engine& engine) const {
    switch (distribution_) {
      case Distribution::Normal:
        return boost::random::normal_distribution<double>(0.0, 1.0)(engine);
      case Distribution::Uniform:
        return boost::random::uniform_real_distribution<double>(-1.0, 1.0)(engine);
      case Distribution::Beta:
        return 2.0 * boost::random::beta_distribution<double>(shapeA_, shapeB_)(engine) - 1.0;
      case Distribution::Gamma:
        return boost::random::gamma_distribution<double>(shapeA_, 1.0)(engine);
      default: {
        // By the inverse distribution function of a uniform draw in (0, 1).
        double u = 0.0;
        while (!(u > 0.0)) u = boost::random::uniform_01<double>()(engine);
        return germQuantile(u);
      }
    }
  }

  /// The germ's inverse distribution function: xi with P(germ <= xi) = u, u in (0, 1) (Boost.Math
  /// quantiles); maps uniform quasi-random points to germs. Throws std::invalid_argument otherwise.
  double germQuantile(double u) const;

  /// The inverse distribution function in physical units: P(zeta <= x) = u, u in (0, 1).
  double quantile(double u) const;

  template <class Engine>
  double sample(Engine& engine) const {
    if (family_.kind() != FamilyKind::Discretized) return toPhysical(sampleGerm(engine));
    // The inverse distribution function itself: an empirical draw is one of the samples, bit
    // for bit.
    double u = 0.0;
    while (!(u > 0.0)) u = boost::random::uniform_01<double>()(engine);
    return quantile(u);
  }

 private:
  RandomVariable(Distribution distribution, PolynomialFamily family, double offset, double scale,
                 double a, double b, double shapeA, double shapeB,
                 std::vector<double> definition = {})
      : distribution_(distribution),
        family_(std::move(family)),
        offset_(offset),
        scale_(scale),
        a_(a),
        b_(b),
        shapeA_(shapeA),
        shapeB_(shapeB),
        definition_(std::move(definition)) {}

  // A distribution outside the Askey scheme from its discrete measure (physical nodes, weights):
  // standardized, its Stieltjes family, mean and std.
  static RandomVariable fromMeasure(Distribution d, const Eigen::VectorXd& nodes,
                                    const Eigen::VectorXd& weights, double lower, double upper,
                                    std::vector<double> definition);
  double physicalQuantile(double u) const;

  Distribution distribution_;
  PolynomialFamily family_;
  double offset_;
  double scale_;
  double a_, b_;
  double shapeA_, shapeB_;
  std::vector<double> definition_;
};

}  // namespace gpcddp::uq
