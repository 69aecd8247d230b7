#pragma once
// Total-degree multi-index sets {i in N^d : |i| = i_1 + ... + i_d <= r} in graded order.

#include <Eigen/Core>
#include <cstdint>

namespace gpcddp::uq {

class MultiIndexSet {
 public:
  using IndexMatrix = Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  /// Graded order: by total degree |i| ascending; within one degree, reverse lexicographic
  /// (the first variable's exponent descending), e.g. d = 2, r = 2:
  /// (0,0) (1,0) (0,1) (2,0) (1,1) (0,2). Index 0 is always the constant.
  /// Throws std::invalid_argument unless dimension >= 1 and degree >= 0.
  static MultiIndexSet totalDegree(int dimension, int degree);

  /// K + 1 = (r + d)! / (r! d!), computed exactly in integers.
  static std::int64_t totalDegreeCount(int dimension, int degree);

  int dimension() const { return static_cast<int>(indices_.cols()); }
  int degree() const { return degree_; }
  int size() const { return static_cast<int>(indices_.rows()); }
  /// Exponent of variable k in multi-index j.
  int operator()(int j, int k) const { return indices_(j, k); }
  /// size() x dimension(), one multi-index a row.
  const IndexMatrix& indices() const { return indices_; }

 private:
  MultiIndexSet(IndexMatrix indices, int degree) : indices_(std::move(indices)), degree_(degree) {}
  IndexMatrix indices_;
  int degree_;
};

}  // namespace gpcddp::uq
