// The block-structured product V fx against Eigen's dense product, for random structures that
// mix zero, c I and dense blocks (including runs of c I blocks next to dense ones, and whole
// columns of zeros), and the lower half of the symmetric triple product fx^T V fx the backward
// pass forms with it.
#include <gtest/gtest.h>

#include <random>

#include "gpcddp/ddp/jacobian_blocks.hpp"

using Eigen::MatrixXd;
using gpcddp::ddp::JacobianBlocks;

namespace {

// A random fx with a random block structure, consistent with it.
MatrixXd randomStructuredJacobian(JacobianBlocks& blocks, std::mt19937& rng) {
  const int b = blocks.blockSize(), nb = blocks.blocks();
  std::uniform_int_distribution<int> pick(0, 2);
  std::normal_distribution<double> N01;
  MatrixXd fx = MatrixXd::Zero(nb * b, nb * b);
  for (int g = 0; g < nb; ++g)
    for (int i = 0; i < nb; ++i) {
      switch (pick(rng)) {
        case 0:
          blocks.set(i, g, JacobianBlocks::Kind::Zero);
          break;
        case 1: {
          const double c = N01(rng);
          blocks.set(i, g, JacobianBlocks::Kind::ScaledIdentity, c);
          fx.block(i * b, g * b, b, b).diagonal().setConstant(c);
          break;
        }
        default:
          blocks.set(i, g, JacobianBlocks::Kind::Dense);
          for (int h = 0; h < b; ++h)
            for (int j = 0; j < b; ++j) fx(i * b + j, g * b + h) = N01(rng);
      }
    }
  return fx;
}

}  // namespace

TEST(JacobianBlocks, MultiplyRightMatchesTheDenseProduct) {
  std::mt19937 rng(3);
  for (const auto& [b, nb] : std::vector<std::pair<int, int>>{{1, 1}, {10, 3}, {6, 12}, {4, 5}}) {
    for (int trial = 0; trial < 20; ++trial) {
      JacobianBlocks blocks(b, nb);
      const MatrixXd fx = randomStructuredJacobian(blocks, rng);
      const MatrixXd V = MatrixXd::Random(7, nb * b);
      MatrixXd out = MatrixXd::Constant(7, nb * b, 99.0);  // stale values must be overwritten
      blocks.multiplyRight(V, fx, out);
      const MatrixXd dense = V * fx;
      EXPECT_LT((out - dense).cwiseAbs().maxCoeff(), 1e-13 * (1.0 + dense.cwiseAbs().maxCoeff()))
          << "b " << b << ", blocks " << nb << ", trial " << trial;
    }
  }
}

TEST(JacobianBlocks, LowerTripleProductOfTheBackwardPassIsFxTransposeVFx) {
  std::mt19937 rng(8);
  for (const auto& [b, nb] : std::vector<std::pair<int, int>>{{1, 1}, {10, 3}, {6, 12}, {4, 5}}) {
    for (int trial = 0; trial < 10; ++trial) {
      JacobianBlocks blocks(b, nb);
      const int n = b * nb;
      const MatrixXd fx = randomStructuredJacobian(blocks, rng);
      const MatrixXd A = MatrixXd::Random(n, n);
      const MatrixXd V = A * A.transpose();  // symmetric, as the value Hessian
      MatrixXd VF(n, n);
      blocks.multiplyRight(V, fx, VF);
      const MatrixXd VFt = VF.transpose();
      const MatrixXd offset = MatrixXd::Random(n, n);
      MatrixXd Q = offset;
      blocks.addProductLower(VFt, fx, Q);
      const MatrixXd reference = offset + fx.transpose() * V * fx;
      const double scale = 1.0 + reference.cwiseAbs().maxCoeff();
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          if (i / b >= j / b) {  // on or below the diagonal blocks: the product
            EXPECT_NEAR(Q(i, j), reference(i, j), 1e-12 * scale)
                << "b " << b << ", " << i << "," << j;
          } else {  // above: untouched
            EXPECT_EQ(Q(i, j), offset(i, j)) << "b " << b << ", " << i << "," << j;
          }
        }
    }
  }
}

TEST(JacobianBlocks, UnknownStructureIsTheDenseProductAndCountsAreReported) {
  const MatrixXd fx = MatrixXd::Random(5, 5), V = MatrixXd::Random(3, 5);
  MatrixXd out(3, 5);
  const JacobianBlocks unknown;
  EXPECT_FALSE(unknown.known());
  unknown.multiplyRight(V, fx, out);
  EXPECT_EQ(out, (V * fx).eval());
  const MatrixXd W = MatrixXd::Random(5, 5);
  MatrixXd sum = MatrixXd::Ones(5, 5);
  unknown.addProductLower(W, fx, sum);  // the full product when no structure is known
  EXPECT_LT((sum - (MatrixXd::Ones(5, 5) + W * fx)).cwiseAbs().maxCoeff(), 1e-14);
  JacobianBlocks blocks(2, 3);
  EXPECT_EQ(blocks.denseCount(), 9);
  blocks.set(0, 1, JacobianBlocks::Kind::Zero);
  blocks.set(2, 2, JacobianBlocks::Kind::ScaledIdentity, 0.5);
  EXPECT_EQ(blocks.denseCount(), 7);
  EXPECT_EQ(blocks.scale(2, 2), 0.5);
  EXPECT_THROW(JacobianBlocks(0, 3), std::invalid_argument);
}
