// The backward pass's small kernels: the transpose against Eigen's, the value-function update
// against its two-pass form, and the product against exact integer arithmetic,
// extended-precision sums, and (the claim its header makes) Eigen's own product to the last bit.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <tuple>

#include "gpcddp/ddp/small_products.hpp"

using Eigen::MatrixXd;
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

TEST(SmallProducts, ExactZerosComeOutPositive) {
  // -0 * 1 + -0 * 1 is -0 in IEEE arithmetic; Eigen's product adds it to its zeroed
  // destination and returns +0, and so does the kernel (the backward pass's depth-m products
  // are a zeroed destination plus addProduct).
  for (int depth : {2, 3}) {
    MatrixXd a = MatrixXd::Constant(20, depth, -0.0), b = MatrixXd::Ones(depth, 20);
    MatrixXd out = MatrixXd::Zero(20, 20), eigen(20, 20);
    gpcddp::ddp::addProduct(a, b, out);
    eigen.noalias() = a * b;
    for (Eigen::Index i = 0; i < out.size(); ++i) {
      EXPECT_EQ(out.data()[i], 0.0);
      EXPECT_FALSE(std::signbit(out.data()[i])) << "depth " << depth;
      EXPECT_FALSE(std::signbit(eigen.data()[i])) << "depth " << depth;
    }
  }
}

TEST(SmallProducts, ZeroedAddProductRoundsLikeEigensAssignedProduct) {
  // The backward pass forms Quu K and K^T (Quu K / 2 + Qux) as a zeroed destination plus
  // addProduct, in place of `out.noalias() = A * B` (and of K.transpose() * C for the second,
  // with K^T stored by transposeInto); it relies on the same numbers, bit for bit: the shapes
  // of the robot (m = 2) and the quadrotor (m = 4), and other depths and even row counts.
  std::mt19937 rng(11);
  for (int depth = 1; depth <= 7; ++depth)
    for (auto [rows, cols] :
         {std::pair{30, 30}, {72, 72}, {2, 30}, {4, 72}, {12, 12}, {18, 1}, {6, 20}}) {
      if (rows + cols + depth < 20) continue;  // Eigen takes its coefficient-wise path there
      const MatrixXd a = randomMatrix(rows, depth, rng), b = randomMatrix(depth, cols, rng);
      MatrixXd expected(rows, cols), out = MatrixXd::Zero(rows, cols);
      expected.noalias() = a * b;
      gpcddp::ddp::addProduct(a, b, out);
      EXPECT_TRUE(bitwiseEqual(out, expected)) << rows << " x " << depth << " x " << cols;
    }
  for (auto [m, n] : {std::pair{2, 30}, {4, 72}}) {
    const MatrixXd K = randomMatrix(m, n, rng), C = randomMatrix(m, n, rng);
    MatrixXd expected(n, n), Kt(n, m), out = MatrixXd::Zero(n, n);
    expected.noalias() = K.transpose() * C;
    transposeInto(K, Kt);
    gpcddp::ddp::addProduct(Kt, C, out);
    EXPECT_TRUE(bitwiseEqual(out, expected)) << "K^T C, m = " << m << ", n = " << n;
  }
}

// The value-function update's two-pass form: V = Q + S + S^T, then each off-diagonal pair
// replaced by its mean, the diagonal kept.
MatrixXd twoPassSymmetricUpdate(const MatrixXd& Q, const MatrixXd& S) {
  MatrixXd V = Q + S + S.transpose();
  const Eigen::VectorXd diagonal = V.diagonal();
  const MatrixXd Vt = V.transpose();
  V = 0.5 * (V + Vt);
  V.diagonal() = diagonal;
  return V;
}

TEST(SmallProducts, SymmetricUpdateMatchesTheTwoPassFormToTheBit) {
  std::mt19937 rng(11);
  for (int n : {1, 2, 3, 4, 5, 6, 7, 8, 9, 12, 13, 30, 31, 72}) {
    const MatrixXd Q = randomMatrix(n, n, rng), S = randomMatrix(n, n, rng);
    MatrixXd V = MatrixXd::Constant(n, n, NAN);
    gpcddp::ddp::symmetricUpdate(Q, S, V);
    EXPECT_TRUE(bitwiseEqual(V, twoPassSymmetricUpdate(Q, S))) << n;
    EXPECT_TRUE(bitwiseEqual(V, V.transpose())) << n;
  }
}

TEST(SmallProducts, SymmetricUpdateIsExactOnIntegers) {
  // Integers: every sum is exact, so V is the true symmetric part of Q plus S + S^T.
  std::mt19937 rng(13);
  std::uniform_int_distribution<int> pick(-50, 50);
  for (int n : {5, 30}) {
    MatrixXd Q(n, n), S(n, n);
    for (Eigen::Index i = 0; i < Q.size(); ++i) {
      Q.data()[i] = pick(rng);
      S.data()[i] = pick(rng);
    }
    MatrixXd V(n, n);
    gpcddp::ddp::symmetricUpdate(Q, S, V);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double expected =
            i == j ? Q(i, i) + 2.0 * S(i, i) : (Q(i, j) + Q(j, i)) / 2.0 + S(i, j) + S(j, i);
        EXPECT_EQ(V(i, j), expected) << n << ": (" << i << ", " << j << ")";
      }
  }
}

TEST(SmallProducts, AddProductRoundsLikeEigenForEveryShape) {
  // Every row count below Eigen's blocking threshold (48) against depths and column counts
  // around the kernel's peeling (8) and column groups (4), plus shapes it leaves to Eigen;
  // operands and destination as column blocks of larger matrices, as in the backward pass, and
  // B also read through strides (a transposed copy). Single-row and single-column products go
  // to Eigen's matrix-vector kernels, whose rounding depends on the operands' storage order:
  // those are checked against an extended-precision sum instead.
  std::mt19937 rng(17);
  int bitwise = 0, accurate = 0;
  auto check = [&](int rows, int depth, int cols) {
    const MatrixXd A = randomMatrix(rows, depth + 3, rng), B = randomMatrix(depth, cols + 2, rng);
    const MatrixXd start = randomMatrix(rows, cols + 1, rng);
    const MatrixXd Bt = B.leftCols(cols).transpose();
    const Eigen::Map<const MatrixXd, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>> strided(
        Bt.data(), depth, cols, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>(1, cols));
    MatrixXd actual = start, actualStrided = start;
    gpcddp::ddp::addProduct(A.middleCols(2, depth), B.leftCols(cols), actual.middleCols(1, cols));
    gpcddp::ddp::addProduct(A.middleCols(2, depth), strided, actualStrided.middleCols(1, cols));
    const std::string shape =
        std::to_string(rows) + " x " + std::to_string(depth) + " x " + std::to_string(cols);
    if (rows >= 2 && cols >= 2) {
      MatrixXd expected = start, expectedStrided = start;
      expected.middleCols(1, cols).noalias() += A.middleCols(2, depth) * B.leftCols(cols);
      expectedStrided.middleCols(1, cols).noalias() += A.middleCols(2, depth) * Bt.transpose();
      EXPECT_TRUE(bitwiseEqual(actual, expected)) << shape;
      EXPECT_TRUE(bitwiseEqual(actualStrided, expectedStrided)) << "strided " << shape;
      ++bitwise;
    } else {
      for (int j = 0; j < cols; ++j)
        for (int i = 0; i < rows; ++i) {
          long double sum = start(i, j + 1), magnitude = std::abs(start(i, j + 1));
          for (int k = 0; k < depth; ++k) {
            sum += static_cast<long double>(A(i, k + 2)) * B(k, j);
            magnitude += std::abs(static_cast<long double>(A(i, k + 2)) * B(k, j));
          }
          const double tolerance = 1e-15 * static_cast<double>(magnitude) * (depth + 1);
          EXPECT_NEAR(actual(i, j + 1), static_cast<double>(sum), tolerance) << shape;
          EXPECT_NEAR(actualStrided(i, j + 1), static_cast<double>(sum), tolerance) << shape;
        }
      ++accurate;
    }
  };
  for (int rows = 1; rows < 48; ++rows)
    for (int depth : {1, 2, 3, 7, 8, 9, 10, 15, 16, 17, 20, 30, 47})
      for (int cols : {1, 2, 3, 4, 5, 8, 10, 11, 30}) check(rows, depth, cols);
  for (auto [rows, depth, cols] : {std::tuple{72, 72, 6},
                                   {72, 6, 72},
                                   {30, 50, 10},
                                   {48, 30, 10},
                                   {30, 30, 48},
                                   {2, 60, 60},
                                   {10, 27, 3},
                                   {3, 10, 27}})
    check(rows, depth, cols);
  EXPECT_EQ(bitwise, 46 * 13 * 8 + 8);
  EXPECT_EQ(accurate, 47 * 13 + 13 * 8);
}

TEST(SmallProducts, AddProductIsExactOnIntegers) {
  // Small integers: all sums exact, so the result is the true product plus the start.
  std::mt19937 rng(19);
  std::uniform_int_distribution<int> pick(-9, 9);
  // The backward pass's depth-m products of the robot (m = 2) and the quadrotor (m = 4) too:
  // Quu K and K^T (Quu K / 2 + Qux).
  for (auto [rows, depth, cols] : {std::tuple{30, 30, 10},
                                   {30, 30, 2},
                                   {6, 17, 5},
                                   {2, 2, 30},
                                   {30, 2, 30},
                                   {4, 4, 72},
                                   {72, 4, 72}}) {
    MatrixXd a(rows, depth), b(depth, cols), out(rows, cols);
    for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = pick(rng);
    for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = pick(rng);
    for (Eigen::Index i = 0; i < out.size(); ++i) out.data()[i] = pick(rng);
    MatrixXd expected = out;
    for (int j = 0; j < cols; ++j)
      for (int i = 0; i < rows; ++i)
        for (int k = 0; k < depth; ++k) expected(i, j) += a(i, k) * b(k, j);
    gpcddp::ddp::addProduct(a, b, out);
    EXPECT_EQ(out, expected) << rows << " x " << depth << " x " << cols;
  }
}

TEST(SmallProducts, AddProductMatchesEigenOnTheGpcDynamicsForms) {
  // The three forms the gPC dynamics use, against the Eigen expressions they replace, for the
  // robot's (n = 3, K + 1 = 10, Q = 27, m = 2) and other shapes: a row-major left operand
  // (stored column-major for the kernel), a row-major destination (Eigen computes its
  // transpose), and a product of two transposes.
  using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  std::mt19937 rng(29);
  for (auto [n, terms, nodes, m] : {std::tuple{3, 10, 27, 2}, {4, 6, 16, 1}, {2, 15, 25, 3}}) {
    if (!gpcddp::ddp::addProductUsesKernel(n, terms, nodes)) continue;
    const MatrixXd coefficientsColumnMajor = randomMatrix(n, terms, rng);
    const RowMajorMatrix coefficients = coefficientsColumnMajor;  // X's layout
    const MatrixXd phiT = randomMatrix(terms, nodes, rng),
                   projector = randomMatrix(nodes, terms, rng);
    const MatrixXd nodeNext = randomMatrix(n, nodes, rng), nodeFu = randomMatrix(n * m, nodes, rng);
    // x at the nodes: coefficients(X) * phiT
    const MatrixXd nodeStates = coefficients * phiT;
    MatrixXd kernel = MatrixXd::Zero(n, nodes);
    gpcddp::ddp::addProduct(MatrixXd(coefficients), phiT, kernel);
    EXPECT_TRUE(bitwiseEqual(kernel, nodeStates)) << n << " " << terms << " " << nodes;
    // the next coefficients into a row-major n x (K+1) destination
    RowMajorMatrix next(n, terms);
    next.noalias() = nodeNext * projector;
    MatrixXd nextT = MatrixXd::Zero(terms, n);
    const MatrixXd projectorT = projector.transpose();
    gpcddp::ddp::addProduct(projectorT, gpcddp::ddp::transposedView(nodeNext), nextT);
    EXPECT_TRUE(bitwiseEqual(nextT, MatrixXd(next.transpose()))) << n << " " << terms;
    // df/du projected: P^T nodeFu^T
    const MatrixXd blocksU = projector.transpose() * nodeFu.transpose();
    MatrixXd kernelU = MatrixXd::Zero(terms, n * m);
    gpcddp::ddp::addProduct(projectorT, gpcddp::ddp::transposedView(nodeFu), kernelU);
    EXPECT_TRUE(bitwiseEqual(kernelU, blocksU)) << n << " " << m;
  }
}
