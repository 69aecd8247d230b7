#pragma once
// Smolyak sparse-grid quadrature over d independent germs (Smolyak 1963; Gerstner and Griebel
// 1998), by the combination technique:
//   A(L, d) = sum_{max(d, q - d + 1) <= |l| <= q} (-1)^(q - |l|) C(d - 1, q - |l|) U_l1 x ... x
//   U_ld, q = L + d - 1, levels l_k >= 1,
// with a 1-D rule sequence U_l per dimension exact to degree 2l - 1 (SparseSequence): nested
// rules where the family has them (each containing the previous one's nodes, so the grid shares
// them; uq/nested_rules.hpp), Genz-Keister for the normal (Hermite germs) and Gauss-Patterson
// for the uniform density (Legendre germs), at each level the smallest rule exact to degree
// 2l - 1 (1, 3, 3, 9, 9, 9, 9, 9, 19, ... points for Hermite; 1, 3, 3, 7, 7, 7, 15, ... for
// Legendre; a level that repeats its rule adds no node); or Gauss rules of l points; or
// Clenshaw-Curtis rules for Legendre germs (2^(l-1) + 1 points). Families without nested rules
// use Gauss rules of l points in every sequence.
// A(L, d) integrates every polynomial of total degree <= 2L - 1 exactly; a gPC projection of
// degree r needs 2r, i.e. L >= r + 1 (the default). Nodes repeated across the tensor products
// are merged (their weights added; a node whose contributions cancel to rounding is dropped).
// Weights sum to 1 and may be negative. Where the tensor rule of L points per dimension needs L^d
// nodes, the sparse grid needs O(2^L d^(L-1) / (L-1)!).

#include <vector>

#include "gpcddp/uq/gauss_quadrature.hpp"
#include "gpcddp/uq/polynomial_family.hpp"
#include "gpcddp/uq/quadrature_grid.hpp"

namespace gpcddp::uq {

/// The 1-D rule sequence of a sparse grid.
enum class SparseSequence {
  Nested,          ///< Genz-Keister (Hermite), Gauss-Patterson (Legendre), Gauss otherwise: the
                   ///< default (fewer nodes and, on the robot, far smaller errors than Gauss)
  Gauss,           ///< Gauss rules of l points, every family (not nested)
  ClenshawCurtis,  ///< Clenshaw-Curtis for Legendre germs (nested, 2^(l-1) + 1 points: many more
                   ///< nodes from level 5 on), Genz-Keister for Hermite, Gauss otherwise
};

/// The 1-D rule of level l >= 1 of the sequence for a family (see above): exact to degree 2l - 1.
/// Throws std::invalid_argument for l < 1 or l > 12.
QuadratureRule sparseRule(const PolynomialFamily& family, int level, SparseSequence sequence);
/// Its number of points (without building it).
int sparseRulePoints(const PolynomialFamily& family, int level, SparseSequence sequence);

/// The Clenshaw-Curtis rule of n points for the uniform density on [-1, 1] (weights summing to
/// 1; nodes cos(pi j / (n - 1)) ascending; n = 1: the midpoint). Exact to degree n - 1 (n for
/// odd n). Throws std::invalid_argument unless 1 <= n <= 2^20 + 1.
QuadratureRule clenshawCurtis(int n);

class SparseQuadrature : public QuadratureGrid {
 public:
  /// level L >= 1 (at most 12; the grid at most 5e7 nodes). Throws std::invalid_argument
  /// otherwise or for an empty family list.
  SparseQuadrature(const std::vector<PolynomialFamily>& families, int level,
                   SparseSequence sequence = SparseSequence::Nested);

  int level() const { return level_; }
  /// Total degree integrated exactly: 2L - 1.
  int exactDegree() const { return 2 * level_ - 1; }
  /// The number of points of the largest 1-D rule of dimension k (its nodes reach farthest:
  /// sparseRule(family, level, sequence) is that rule).
  int largestRulePoints(int k) const { return largest_[static_cast<std::size_t>(k)]; }

 private:
  int level_;
  std::vector<int> largest_;
};

}  // namespace gpcddp::uq
