#pragma once
// One-dimensional orthogonal polynomial families of the Wiener–Askey scheme (paper, Table I).
//
// Every family here is orthogonal for a *probability density* rho on its support, and the
// polynomials use the classical normalization that the paper uses (not orthonormal):
//
//   family      density rho(x)                                   support     <phi_n^2>
//   Hermite     exp(-x^2/2)/sqrt(2 pi)  (probabilists' He_n)     (-inf,inf)  n!
//   Legendre    1/2                      (P_n, P_n(1) = 1)        [-1, 1]     1/(2n+1)
//   Laguerre    x^a exp(-x)/Gamma(a+1)   (L_n^(a), a > -1)        [0, inf)    Gamma(n+a+1)/(n!
//   Gamma(a+1)) Jacobi      (1-x)^a (1+x)^b / (2^(a+b+1) B(a+1,b+1))         [-1, 1]     see norm()
//               (P_n^(a,b), P_n(1) = binom(n+a, n), a, b > -1)
//
// (Table I of the paper prints the Jacobi density as (1-x)^a (1-x)^b; the correct one is above.)
// <.,.> always denotes E[.] under rho, so <phi_0^2> = 1 for every family.
//
// Any other probability measure gets a Discretized family (stieltjes.hpp): the monic orthogonal
// polynomials p_{n+1} = (x - alpha_n) p_n - beta_n p_{n-1} of its recurrence coefficients up to
// a maximal degree, <p_n^2> = beta_1 ... beta_n.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace gpcddp::uq {

enum class FamilyKind { Hermite, Legendre, Laguerre, Jacobi, Discretized };

/// Monic recurrence coefficients of a probability measure: alpha_k (k < size), beta_k (beta_0 = 1,
/// the measure's mass), with the support's bounds (infinite where unbounded).
struct MonicRecurrence {
  std::vector<double> alpha, beta;
  double lower = 0.0, upper = 0.0;
};

/// Three-term recurrence phi_{n+1}(x) = (a x + b) phi_n(x) - c phi_{n-1}(x), with phi_{-1} = 0.
struct Recurrence {
  double a = 0.0;
  double b = 0.0;
  double c = 0.0;
};

class PolynomialFamily {
 public:
  static PolynomialFamily hermite();
  static PolynomialFamily legendre();
  /// Generalized Laguerre L^(alpha); throws std::invalid_argument unless alpha > -1.
  static PolynomialFamily laguerre(double alpha = 0.0);
  /// Jacobi P^(alpha, beta); throws std::invalid_argument unless alpha, beta > -1.
  static PolynomialFamily jacobi(double alpha, double beta);
  /// The monic family of a measure known by its recurrence (e.g. from discretizedRecurrence()),
  /// of degree at most recurrence.alpha.size() - 1. Throws std::invalid_argument for an empty
  /// table, mismatched sizes, beta_0 != 1 or a beta_k <= 0 or non-finite.
  static PolynomialFamily discretized(MonicRecurrence recurrence);

  FamilyKind kind() const { return kind_; }
  /// Lower-case name: "hermite", "legendre", "laguerre", "jacobi" or "discretized".
  std::string name() const;
  /// Family parameters (0 where the family has none).
  double alpha() const { return alpha_; }
  double beta() const { return beta_; }

  /// Coefficients of the recurrence that produces phi_{n+1} from phi_n and phi_{n-1}, n >= 0
  /// (a Discretized family: n < maxDegree(), else std::out_of_range).
  Recurrence recurrence(int n) const;
  /// The highest degree the family has polynomials of (a Discretized family's table; the
  /// classical ones: unbounded, INT_MAX).
  int maxDegree() const;

  /// Monic recurrence p_{n+1} = (x - diag_n) p_n - offdiag2_n p_{n-1}: the Jacobi matrix of the
  /// density has diagonal diag_n and sub-diagonal sqrt(offdiag2_n).
  double monicDiagonal(int n) const;
  /// Defined for n >= 1.
  double monicOffDiagonalSquared(int n) const;

  /// <phi_n, phi_n> = E[phi_n(xi)^2] under the probability density.
  double norm(int n) const;

  /// Probability density rho(x) (0 outside the support); a Discretized family has none
  /// (std::logic_error).
  double density(double x) const;
  double supportLower() const;
  double supportUpper() const;

  /// Writes phi_0(x) .. phi_r(x) into values (size r+1 sets r).
  void evaluate(double x, Eigen::Ref<Eigen::VectorXd> values) const;
  /// Values and first derivatives; both vectors must have the same size r+1.
  void evaluate(double x, Eigen::Ref<Eigen::VectorXd> values,
                Eigen::Ref<Eigen::VectorXd> derivatives) const;
  /// Raw-pointer form for hot loops (no Eigen temporaries): values[0..count-1].
  void evaluate(double x, double* values, int count) const;

  bool operator==(const PolynomialFamily& other) const = default;

 private:
  PolynomialFamily(FamilyKind kind, double alpha, double beta)
      : kind_(kind), alpha_(alpha), beta_(beta) {}

  FamilyKind kind_;
  double alpha_;
  double beta_;
  std::shared_ptr<const MonicRecurrence> table_;  // Discretized only
};

}  // namespace gpcddp::uq
