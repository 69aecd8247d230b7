#include "gpcddp/uq/nested_rules.hpp"

#include <algorithm>
#include <array>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace gpcddp::uq {
namespace {

// 150 digits: the moment systems of the 35-point rule lose about 60 to cancellation.
using Real = boost::multiprecision::number<boost::multiprecision::cpp_bin_float<150>>;
using Polynomial = std::vector<Real>;  // coefficient t multiplies x^t

using Rules = std::array<QuadratureRule, kNestedRules>;

constexpr std::array<int, kNestedRules> kGenzKeisterPoints = {1, 3, 9, 19, 35};
constexpr std::array<int, kNestedRules> kGenzKeisterDegrees = {1, 5, 15, 29, 51};
constexpr std::array<int, kNestedRules> kGaussPattersonPoints = {1, 3, 7, 15, 31};
constexpr std::array<int, kNestedRules> kGaussPattersonDegrees = {1, 5, 11, 23, 47};

void checkIndex(int i, const char* who) {
  if (i < 0 || i >= kNestedRules)
    throw std::invalid_argument(std::string(who) + ": rule " + std::to_string(i) +
                                " out of range 0.." + std::to_string(kNestedRules - 1));
}

// E[x^t] of the standard normal: (t - 1)!! for even t, 0 for odd t.
std::vector<Real> normalMoments(int count) {
  std::vector<Real> mu(static_cast<std::size_t>(count), Real(0));
  mu[0] = 1;
  for (int t = 2; t < count; t += 2) mu[t] = mu[t - 2] * (t - 1);
  return mu;
}

// E[x^t] of the uniform density on [-1, 1]: 1 / (t + 1) for even t, 0 for odd t.
std::vector<Real> uniformMoments(int count) {
  std::vector<Real> mu(static_cast<std::size_t>(count), Real(0));
  for (int t = 0; t < count; t += 2) mu[t] = Real(1) / (t + 1);
  return mu;
}

// Where the positive roots of an extension are searched: up to `reach`, in steps of `step`
// (less than the closest two nodes' distance).
struct Scan {
  double reach, step;
};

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
                                     const std::vector<Real>& mu, Scan scan) {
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
  evaluate(q, Real(0), previous, unused);
  const int steps = static_cast<int>(std::ceil(scan.reach / scan.step));
  for (int s = 1; s <= steps; ++s) {
    Real lo = Real(scan.step * (s - 1)), hi = Real(scan.step * s);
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
    throw std::logic_error("nested rules: the extension by " + std::to_string(k) + " nodes has " +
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

Rules buildRules(const std::vector<Real>& mu, const std::array<int, kNestedRules>& points,
                 Scan scan) {
  Rules rules;
  std::vector<Real> nodes{Real(0)};
  for (int i = 0; i < kNestedRules; ++i) {
    if (i > 0) {
      const std::vector<Real> added =
          pattersonExtension(nodes, points[i] - points[i - 1], mu, scan);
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
  return kGenzKeisterPoints[static_cast<std::size_t>(i)];
}

int genzKeisterDegree(int i) {
  checkIndex(i, "genzKeisterDegree");
  return kGenzKeisterDegrees[static_cast<std::size_t>(i)];
}

const QuadratureRule& genzKeister(int i) {
  checkIndex(i, "genzKeister");
  // The nodes lie at least 0.1 apart within |x| < 10.
  static const Rules rules = buildRules(normalMoments(160), kGenzKeisterPoints, {12.0, 1.0 / 256});
  return rules[static_cast<std::size_t>(i)];
}

int gaussPattersonPoints(int i) {
  checkIndex(i, "gaussPattersonPoints");
  return kGaussPattersonPoints[static_cast<std::size_t>(i)];
}

int gaussPattersonDegree(int i) {
  checkIndex(i, "gaussPattersonDegree");
  return kGaussPattersonDegrees[static_cast<std::size_t>(i)];
}

const QuadratureRule& gaussPatterson(int i) {
  checkIndex(i, "gaussPatterson");
  // The 31-point rule's outermost nodes lie about 3e-3 apart, inside (-1, 1).
  static const Rules rules =
      buildRules(uniformMoments(160), kGaussPattersonPoints, {1.0, 1.0 / 8192});
  return rules[static_cast<std::size_t>(i)];
}

}  // namespace gpcddp::uq
