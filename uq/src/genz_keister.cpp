#include "gpcddp/uq/genz_keister.hpp"

#include <algorithm>
#include <array>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace gpcddp::uq {
namespace {

// 150 digits: the moment systems of the 35-point rule lose about 60 to cancellation.
using Real = boost::multiprecision::number<boost::multiprecision::cpp_bin_float<150>>;
using Polynomial = std::vector<Real>;  // coefficient t multiplies x^t

constexpr std::array<int, kGenzKeisterRules> kPoints = {1, 3, 9, 19, 35};
constexpr std::array<int, kGenzKeisterRules> kDegrees = {1, 5, 15, 29, 51};

void checkIndex(int i, const char* who) {
  if (i < 0 || i >= kGenzKeisterRules)
    throw std::invalid_argument(std::string(who) + ": rule " + std::to_string(i) +
                                " out of range 0.." + std::to_string(kGenzKeisterRules - 1));
}

// E[x^t] of the standard normal: (t - 1)!! for even t, 0 for odd t.
std::vector<Real> normalMoments(int count) {
  std::vector<Real> mu(static_cast<std::size_t>(count), Real(0));
  mu[0] = 1;
  for (int t = 2; t < count; t += 2) mu[t] = mu[t - 2] * (t - 1);
  return mu;
}

Real expectation(const Polynomial& p, const std::vector<Real>& mu, int shift = 0) {
  Real sum = 0;
  for (std::size_t t = 0; t < p.size(); ++t) sum += p[t] * mu[t + static_cast<std::size_t>(shift)];
  return sum;
}

Polynomial nodePolynomial(const std::vector<Real>& nodes) {
  Polynomial w{Real(1)};
  for (const Real& s : nodes) {  // w := w (x - s)
    w.push_back(Real(0));
    for (std::size_t t = w.size() - 1; t > 0; --t) w[t] = w[t - 1] - s * w[t];
    w[0] = -s * w[0];
  }
  return w;
}

void evaluate(const Polynomial& p, const Real& x, Real& value, Real& slope) {
  value = 0;
  slope = 0;
  for (std::size_t t = p.size(); t-- > 0;) {
    slope = slope * x + value;
    value = value * x + p[t];
  }
}

// Solves A c = b by Gaussian elimination with partial pivoting (A small, well inside 150 digits).
std::vector<Real> solve(std::vector<std::vector<Real>> A, std::vector<Real> b) {
  const std::size_t k = b.size();
  for (std::size_t c = 0; c < k; ++c) {
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < k; ++r)
      if (abs(A[r][c]) > abs(A[pivot][c])) pivot = r;
    std::swap(A[c], A[pivot]);
    std::swap(b[c], b[pivot]);
    for (std::size_t r = c + 1; r < k; ++r) {
      const Real f = A[r][c] / A[c][c];
      for (std::size_t j = c; j < k; ++j) A[r][j] -= f * A[c][j];
      b[r] -= f * b[c];
    }
  }
  std::vector<Real> x(k);
  for (std::size_t c = k; c-- > 0;) {
    Real s = b[c];
    for (std::size_t j = c + 1; j < k; ++j) s -= A[c][j] * x[j];
    x[c] = s / A[c][c];
  }
  return x;
}

// The k nodes extending `nodes`: the real roots of the monic q of degree k with E[w q x^j] = 0,
// j < k. q is even (the nodes are symmetric), so its positive roots are bracketed by a scan and
// polished by bracketed Newton steps.
std::vector<Real> pattersonExtension(const std::vector<Real>& nodes, int k,
                                     const std::vector<Real>& mu) {
  const Polynomial w = nodePolynomial(nodes);
  std::vector<std::vector<Real>> A(static_cast<std::size_t>(k), std::vector<Real>(k));
  std::vector<Real> b(static_cast<std::size_t>(k));
  for (int j = 0; j < k; ++j) {
    for (int i = 0; i < k; ++i) A[j][i] = expectation(w, mu, i + j);
    b[j] = -expectation(w, mu, k + j);
  }
  Polynomial q = solve(A, b);
  q.push_back(Real(1));
  std::vector<Real> added;
  Real value, slope, previous, unused;
  const double step = 1.0 / 256;  // the rules' nodes lie at least 0.1 apart, within |x| < 10
  evaluate(q, Real(0), previous, unused);
  for (int s = 1; s <= 12 * 256; ++s) {
    Real lo = Real(step * (s - 1)), hi = Real(step * s);
    evaluate(q, hi, value, slope);
    if ((value < 0) == (previous < 0)) {
      previous = value;
      continue;
    }
    previous = value;
    const bool risingAtHi = value > 0;
    Real x = (lo + hi) / 2;
    for (int it = 0; it < 400; ++it) {
      evaluate(q, x, value, slope);
      if ((value > 0) == risingAtHi)
        hi = x;
      else
        lo = x;
      Real next = x - value / slope;
      if (!(next > lo && next < hi)) next = (lo + hi) / 2;
      if (abs(next - x) < Real("1e-140") * (1 + abs(x))) {
        x = next;
        break;
      }
      x = next;
    }
    added.push_back(x);
    added.push_back(-x);
  }
  if (static_cast<int>(added.size()) != k)
    throw std::logic_error("genzKeister: the extension by " + std::to_string(k) + " nodes has " +
                           std::to_string(added.size()) + " real roots");
  return added;
}

// Interpolatory weights: w_i = E[l_i(x)], l_i the Lagrange polynomial of node i.
std::vector<Real> interpolatoryWeights(const std::vector<Real>& nodes,
                                       const std::vector<Real>& mu) {
  std::vector<Real> weights;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    std::vector<Real> others;
    Real denominator = 1;
    for (std::size_t j = 0; j < nodes.size(); ++j)
      if (j != i) {
        others.push_back(nodes[j]);
        denominator *= nodes[i] - nodes[j];
      }
    weights.push_back(expectation(nodePolynomial(others), mu) / denominator);
  }
  return weights;
}

std::array<QuadratureRule, kGenzKeisterRules> buildRules() {
  const std::vector<Real> mu = normalMoments(160);
  std::array<QuadratureRule, kGenzKeisterRules> rules;
  std::vector<Real> nodes{Real(0)};
  for (int i = 0; i < kGenzKeisterRules; ++i) {
    if (i > 0) {
      const std::vector<Real> added = pattersonExtension(nodes, kPoints[i] - kPoints[i - 1], mu);
      nodes.insert(nodes.end(), added.begin(), added.end());
    }
    std::sort(nodes.begin(), nodes.end());
    const std::vector<Real> weights = interpolatoryWeights(nodes, mu);
    QuadratureRule& r = rules[static_cast<std::size_t>(i)];
    r.nodes.resize(static_cast<Eigen::Index>(nodes.size()));
    r.weights.resize(r.nodes.size());
    for (std::size_t j = 0; j < nodes.size(); ++j) {
      r.nodes[static_cast<Eigen::Index>(j)] = static_cast<double>(nodes[j]);
      r.weights[static_cast<Eigen::Index>(j)] = static_cast<double>(weights[j]);
    }
  }
  return rules;
}

}  // namespace

int genzKeisterPoints(int i) {
  checkIndex(i, "genzKeisterPoints");
  return kPoints[static_cast<std::size_t>(i)];
}

int genzKeisterDegree(int i) {
  checkIndex(i, "genzKeisterDegree");
  return kDegrees[static_cast<std::size_t>(i)];
}

const QuadratureRule& genzKeister(int i) {
  checkIndex(i, "genzKeister");
  static const std::array<QuadratureRule, kGenzKeisterRules> rules = buildRules();
  return rules[static_cast<std::size_t>(i)];
}

}  // namespace gpcddp::uq
