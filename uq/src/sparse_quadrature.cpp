#include "gpcddp/uq/sparse_quadrature.hpp"

#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>

#include "gpcddp/uq/gauss_quadrature.hpp"
#include "gpcddp/uq/nested_rules.hpp"

namespace gpcddp::uq {

QuadratureRule clenshawCurtis(int n) {
  if (n < 1 || n > (1 << 20) + 1)
    throw std::invalid_argument("clenshawCurtis: n = " + std::to_string(n) +
                                " out of range 1..2^20 + 1");
  QuadratureRule r{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
  if (n == 1) {
    r.weights[0] = 1.0;
    return r;
  }
  const int m = n - 1;
  for (int j = 0; j <= m; ++j) {
    // x_j = -cos(pi j / m) from the reduced fraction, so that a node of a nested rule has the
    // same bits at every level; the centre is exactly 0 and the rule exactly symmetric.
    const int g = std::gcd(j, m);
    const double x = 2 * j == m ? 0.0 : -std::cos(M_PI * (j / g) / static_cast<double>(m / g));
    r.nodes[j] = x;
    // w_j = c_j / m (1 - sum_{k=1}^{m/2} b_k cos(2 k theta_j) / (4 k^2 - 1)), b_k = 1 at k = m/2
    // (m even), else 2; c_j = 1 at the ends, else 2 (Lebesgue weights summing to 2).
    double sum = 0.0;
    for (int k = 1; 2 * k <= m; ++k) {
      const double b = 2 * k == m ? 1.0 : 2.0;
      sum += b * std::cos(2.0 * k * M_PI * j / m) / (4.0 * k * k - 1.0);
    }
    const double c = (j == 0 || j == m) ? 1.0 : 2.0;
    r.weights[j] = 0.5 * c / m * (1.0 - sum);  // halved: the probability density 1/2
  }
  for (int j = 0; j < n / 2; ++j) {  // mirror exactly
    r.nodes[n - 1 - j] = -r.nodes[j];
    r.weights[n - 1 - j] = r.weights[j];
  }
  return r;
}

namespace {

constexpr int kMaxLevel = 12;

void checkLevel(int level, const char* who) {
  if (level < 1 || level > kMaxLevel)
    throw std::invalid_argument(std::string(who) + ": level " + std::to_string(level) +
                                " out of range 1.." + std::to_string(kMaxLevel));
}

// The smallest rule of a nested sequence (degrees: the i-th rule's) exact to degree 2l - 1.
int nestedIndex(int level, int (*degree)(int)) {
  int i = 0;
  while (degree(i) < 2 * level - 1) ++i;
  return i;
}

double binomial(int n, int k) {
  double b = 1.0;
  for (int i = 1; i <= k; ++i) b = b * (n - k + i) / i;
  return b;
}

}  // namespace

namespace {

// Which 1-D rule a level of a sequence takes for a family, and its index or size.
struct LevelRule {
  enum Kind { Gauss, GenzKeister, GaussPatterson, ClenshawCurtis } kind;
  int index;  // Genz-Keister / Gauss-Patterson rule index, or the points (Gauss, Clenshaw-Curtis)
};

LevelRule levelRule(const PolynomialFamily& family, int level, SparseSequence sequence) {
  if (sequence != SparseSequence::Gauss) {
    if (family.kind() == FamilyKind::Hermite)
      return {LevelRule::GenzKeister, nestedIndex(level, genzKeisterDegree)};
    if (family.kind() == FamilyKind::Legendre)
      return sequence == SparseSequence::Nested
                 ? LevelRule{LevelRule::GaussPatterson, nestedIndex(level, gaussPattersonDegree)}
                 : LevelRule{LevelRule::ClenshawCurtis, level == 1 ? 1 : (1 << (level - 1)) + 1};
  }
  return {LevelRule::Gauss, level};
}

}  // namespace

QuadratureRule sparseRule(const PolynomialFamily& family, int level, SparseSequence sequence) {
  checkLevel(level, "sparseRule");
  const LevelRule r = levelRule(family, level, sequence);
  switch (r.kind) {
    case LevelRule::GenzKeister:
      return genzKeister(r.index);
    case LevelRule::GaussPatterson:
      return gaussPatterson(r.index);
    case LevelRule::ClenshawCurtis:
      return clenshawCurtis(r.index);
    case LevelRule::Gauss:
      break;
  }
  return gaussQuadrature(family, r.index);
}

int sparseRulePoints(const PolynomialFamily& family, int level, SparseSequence sequence) {
  checkLevel(level, "sparseRulePoints");
  const LevelRule r = levelRule(family, level, sequence);
  switch (r.kind) {
    case LevelRule::GenzKeister:
      return genzKeisterPoints(r.index);
    case LevelRule::GaussPatterson:
      return gaussPattersonPoints(r.index);
    case LevelRule::ClenshawCurtis:
    case LevelRule::Gauss:
      break;
  }
  return r.index;
}

SparseQuadrature::SparseQuadrature(const std::vector<PolynomialFamily>& families, int level,
                                   SparseSequence sequence)
    : level_(level) {
  if (families.empty()) throw std::invalid_argument("SparseQuadrature: no germ dimension");
  checkLevel(level, "SparseQuadrature");
  const int d = static_cast<int>(families.size()), q = level + d - 1;
  // The 1-D rules of every level used.
  std::vector<std::vector<QuadratureRule>> rules(families.size());
  for (int k = 0; k < d; ++k) {
    for (int l = 1; l <= level; ++l) rules[k].push_back(sparseRule(families[k], l, sequence));
    largest_.push_back(static_cast<int>(rules[k].back().size()));
  }
  // Sum the tensor products of the combination technique into merged nodes.
  struct Merged {
    Eigen::VectorXd node;
    double weight, magnitude;  // the sum of the contributions and of their absolute values
  };
  std::map<std::vector<long long>, Merged> merged;
  std::vector<int> l(families.size(), 1);
  std::vector<int> digit(families.size());
  Eigen::VectorXd node(d);
  std::vector<long long> key(families.size());
  long evaluated = 0;
  // Enumerate l in {1..level}^d with max(d, q - d + 1) <= |l| <= q (odometer).
  while (true) {
    const int sum = std::accumulate(l.begin(), l.end(), 0);
    if (sum >= std::max(d, q - d + 1) && sum <= q) {
      const double c = ((q - sum) % 2 == 0 ? 1.0 : -1.0) * binomial(d - 1, q - sum);
      std::fill(digit.begin(), digit.end(), 0);
      while (true) {
        double w = c;
        for (int k = 0; k < d; ++k) {
          const QuadratureRule& r = rules[k][l[k] - 1];
          node[k] = r.nodes[digit[k]];
          w *= r.weights[digit[k]];
          // Nodes within 1e-10 of each other are one node (distinct Gauss nodes lie much farther
          // apart; one node computed by two rules differs by rounding).
          key[k] = std::llround(node[k] * 1e10);
        }
        auto it = merged.find(key);
        if (it == merged.end()) {
          merged.emplace(key, Merged{node, w, std::abs(w)});
        } else {
          it->second.weight += w;
          it->second.magnitude += std::abs(w);
        }
        if (++evaluated > 50'000'000)
          throw std::invalid_argument("SparseQuadrature: more than 5e7 tensor nodes");
        int k = 0;
        while (k < d && ++digit[k] == rules[k][l[k] - 1].size()) digit[k++] = 0;
        if (k == d) break;
      }
    }
    int k = 0;
    while (k < d && ++l[k] > level) l[k++] = 1;
    if (k == d) break;
  }
  // Nodes whose contributions cancel (to rounding of their sizes) carry no information.
  nodes_.resize(d, static_cast<Eigen::Index>(merged.size()));
  weights_.resize(static_cast<Eigen::Index>(merged.size()));
  Eigen::Index i = 0;
  for (const auto& entry : merged) {
    const Merged& m = entry.second;
    if (std::abs(m.weight) <= 64 * 2.220446049250313e-16 * m.magnitude) continue;
    nodes_.col(i) = m.node;
    weights_[i] = m.weight;
    ++i;
  }
  nodes_.conservativeResize(d, i);
  weights_.conservativeResize(i);
  description_ = std::string("Smolyak sparse grid of level ") + std::to_string(level) +
                 (sequence == SparseSequence::Nested
                      ? " (Genz-Keister for Hermite germs, Gauss-Patterson for Legendre germs, "
                        "Gauss otherwise)"
                  : sequence == SparseSequence::ClenshawCurtis
                      ? " (Clenshaw-Curtis for Legendre germs, Genz-Keister for Hermite germs, "
                        "Gauss otherwise)"
                      : " (Gauss rules)");
}

}  // namespace gpcddp::uq
