// The backward pass's small kernels: the transpose against Eigen's, and the shallow product
// against exact integer arithmetic, extended-precision sums, and (the claim its header makes)
// Eigen's own product to the last bit.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "gpcddp/ddp/small_products.hpp"

using Eigen::MatrixXd;
using gpcddp::ddp::multiplyShallow;
using gpcddp::ddp::transposeInto;

namespace {

MatrixXd randomMatrix(int rows, int cols, std::mt19937& rng) {
  std::normal_distribution<double> N01;
  MatrixXd a(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) a(i, j) = N01(rng);
  return a;
}

bool bitwiseEqual(const MatrixXd& a, const MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (a.data()[i] != b.data()[i] || std::signbit(a.data()[i]) != std::signbit(b.data()[i]))
      return false;
  return true;
}

}  // namespace

TEST(SmallProducts, TransposeMatchesEigenForTiledAndRaggedShapes) {
  std::mt19937 rng(3);
  for (auto [rows, cols] : {std::pair{1, 1},
                            {3, 5},
                            {4, 4},
                            {5, 3},
                            {8, 12},
                            {30, 30},
                            {30, 2},
                            {2, 30},
                            {13, 7},
                            {72, 72},
                            {72, 4}}) {
    const MatrixXd a = randomMatrix(rows, cols, rng);
    MatrixXd t = MatrixXd::Constant(cols, rows, NAN);
    transposeInto(a, t);
    EXPECT_TRUE(bitwiseEqual(t, a.transpose())) << rows << " x " << cols;
  }
}

TEST(SmallProducts, ShallowProductIsExactOnIntegers) {
  // Small integers: every product and sum is exact, so the result is the true product.
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> pick(-9, 9);
  for (int depth = 1; depth <= 6; ++depth) {
    MatrixXd a(17, depth), b(depth, 11), expected = MatrixXd::Zero(17, 11);
    for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = pick(rng);
    for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = pick(rng);
    for (int r = 0; r < 17; ++r)
      for (int c = 0; c < 11; ++c)
        for (int i = 0; i < depth; ++i) expected(r, c) += a(r, i) * b(i, c);
    MatrixXd out(17, 11);
    multiplyShallow(a, b, out);
    EXPECT_TRUE(bitwiseEqual(out, expected)) << "depth " << depth;
  }
}

TEST(SmallProducts, ShallowProductIsAccurateAgainstExtendedPrecision) {
  std::mt19937 rng(7);
  for (int depth : {1, 2, 3, 4, 7})
    for (int rows : {30, 9}) {
      const MatrixXd a = randomMatrix(rows, depth, rng), b = randomMatrix(depth, 30, rng);
      MatrixXd out(rows, 30);
      multiplyShallow(a, b, out);
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < 30; ++c) {
          long double sum = 0.0L, magnitude = 0.0L;
          for (int i = 0; i < depth; ++i) {
            sum += static_cast<long double>(a(r, i)) * b(i, c);
            magnitude += std::fabs(static_cast<long double>(a(r, i)) * b(i, c));
          }
          EXPECT_LE(std::fabs(out(r, c) - static_cast<double>(sum)),
                    depth * 1.2e-16 * static_cast<double>(magnitude))
              << "depth " << depth << " at " << r << ", " << c;
        }
    }
}

TEST(SmallProducts, ShallowProductRoundsLikeEigensBlockedProduct) {
  // The backward pass relies on this to keep its results when it swaps Eigen's product for the
  // kernel: the shapes of the robot (m = 2) and the quadrotor (m = 4), and other even row counts.
  std::mt19937 rng(11);
  for (int depth = 1; depth <= 7; ++depth)
    for (auto [rows, cols] :
         {std::pair{30, 30}, {72, 72}, {2, 30}, {4, 72}, {12, 12}, {18, 1}, {6, 20}}) {
      if (rows + cols + depth < 20) continue;  // Eigen takes its coefficient-wise path there
      const MatrixXd a = randomMatrix(rows, depth, rng), b = randomMatrix(depth, cols, rng);
      MatrixXd expected(rows, cols), out(rows, cols);
      expected.noalias() = a * b;
      multiplyShallow(a, b, out);
      EXPECT_TRUE(bitwiseEqual(out, expected)) << rows << " x " << depth << " x " << cols;
    }
  // Transposed left operand, as in K^T (Quu K / 2 + Qux).
  const MatrixXd K = randomMatrix(2, 30, rng), C = randomMatrix(2, 30, rng);
  MatrixXd expected(30, 30), Kt(30, 2), out(30, 30);
  expected.noalias() = K.transpose() * C;
  transposeInto(K, Kt);
  multiplyShallow(Kt, C, out);
  EXPECT_TRUE(bitwiseEqual(out, expected));
}

TEST(SmallProducts, ExactZerosComeOutPositive) {
  // -0 * 1 + -0 * 1 is -0 in IEEE arithmetic; Eigen's product adds it to its zeroed
  // destination and returns +0, and so does the kernel.
  for (int depth : {2, 3}) {
    MatrixXd a = MatrixXd::Constant(20, depth, -0.0), b = MatrixXd::Ones(depth, 20);
    MatrixXd out(20, 20), eigen(20, 20);
    multiplyShallow(a, b, out);
    eigen.noalias() = a * b;
    for (Eigen::Index i = 0; i < out.size(); ++i) {
      EXPECT_EQ(out.data()[i], 0.0);
      EXPECT_FALSE(std::signbit(out.data()[i])) << "depth " << depth;
      EXPECT_FALSE(std::signbit(eigen.data()[i])) << "depth " << depth;
    }
  }
}
