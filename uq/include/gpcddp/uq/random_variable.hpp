#pragma once
// Scalar random variables with their gPC germ: zeta = toPhysical(xi), xi ~ the family's density.
//
//   distribution              family               germ xi            map zeta(xi)
//   Normal(mean, std)         Hermite              N(0, 1)            mean + std * xi
//   Uniform(low, high)        Legendre             U[-1, 1]           mid + half * xi
//   Beta(a, b) on [low,high]  Jacobi(b-1, a-1)     Jacobi density     low + (high-low)(1+xi)/2
//   Gamma(shape, scale)       Laguerre(shape-1)    Gamma(shape, 1)    scale * xi
//
// Beta(a, b) is the density t^(a-1) (1-t)^(b-1) / B(a,b) of t = (1+xi)/2 in [0, 1]; the Jacobi
// density (1-xi)^alpha (1+xi)^beta then has alpha = b-1 and beta = a-1. Every map is affine, so
// zeta has the exact two-term expansion zeta = c0 phi_0(xi) + c1 phi_1(xi) (coefficients()).

#include <boost/random/beta_distribution.hpp>
#include <boost/random/gamma_distribution.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_real_distribution.hpp>
#include <string>

#include "gpcddp/uq/polynomial_family.hpp"

namespace gpcddp::uq {

enum class Distribution { Normal, Uniform, Beta, Gamma };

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

  Distribution distribution() const { return distribution_; }
  /// "normal", "uniform", "beta" or "gamma".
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
  /// beta (low, high) with shapes in shapeA()/shapeB(), gamma (shape, scale).
  double parameterA() const { return a_; }
  double parameterB() const { return b_; }
  double shapeA() const { return shapeA_; }
  double shapeB() const { return shapeB_; }

  /// Draws one germ xi from the family's density with Boost.Random (platform-independent).
  template <class Engine>
  double sampleGerm(Engine& engine) const {
    switch (distribution_) {
      case Distribution::Normal: return boost::random::normal_distribution<double>(0.0, 1.0)(engine);
      case Distribution::Uniform:
        return boost::random::uniform_real_distribution<double>(-1.0, 1.0)(engine);
      case Distribution::Beta:
        return 2.0 * boost::random::beta_distribution<double>(shapeA_, shapeB_)(engine) - 1.0;
      case Distribution::Gamma:
        return boost::random::gamma_distribution<double>(shapeA_, 1.0)(engine);
    }
    return 0.0;
  }

  /// The germ's inverse distribution function: xi with P(germ <= xi) = u, u in (0, 1) (Boost.Math
  /// quantiles); maps uniform quasi-random points to germs. Throws std::invalid_argument otherwise.
  double germQuantile(double u) const;

  template <class Engine>
  double sample(Engine& engine) const {
    return toPhysical(sampleGerm(engine));
  }

 private:
  RandomVariable(Distribution distribution, PolynomialFamily family, double offset, double scale,
                 double a, double b, double shapeA, double shapeB)
      : distribution_(distribution), family_(family), offset_(offset), scale_(scale), a_(a),
        b_(b), shapeA_(shapeA), shapeB_(shapeB) {}

  Distribution distribution_;
  PolynomialFamily family_;
  double offset_;
  double scale_;
  double a_, b_;
  double shapeA_, shapeB_;
};

}  // namespace gpcddp::uq
