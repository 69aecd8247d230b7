#include "gpcddp/ddp/jacobian_blocks.hpp"

#include <algorithm>
#include <stdexcept>

namespace gpcddp::ddp {

JacobianBlocks::JacobianBlocks(int blockSize, int blocks)
    : blockSize_(blockSize),
      blocks_(blocks),
      kind_(static_cast<std::size_t>(blocks) * blocks, Kind::Dense),
      scale_(static_cast<std::size_t>(blocks) * blocks, 0.0) {
  if (blockSize < 1 || blocks < 1)
    throw std::invalid_argument("JacobianBlocks: block size and block count must be >= 1");
}

int JacobianBlocks::denseCount() const {
  return static_cast<int>(std::count(kind_.begin(), kind_.end(), Kind::Dense));
}

// Block column g of fx as runs of consecutive non-zero blocks: calls run(first, end, anyDense)
// for each, with blocks first..end-1 non-zero and anyDense whether one of them is dense.
template <class Run>
void JacobianBlocks::forEachRun(int g, Run&& run) const {
  int i = 0;
  while (i < blocks_) {
    if (kind(i, g) == Kind::Zero) {
      ++i;
      continue;
    }
    int end = i;
    bool anyDense = false;
    while (end < blocks_ && kind(end, g) != Kind::Zero) anyDense |= kind(end++, g) == Kind::Dense;
    run(i, end, anyDense);
    i = end;
  }
}

void JacobianBlocks::multiplyRight(const Eigen::MatrixXd& V, const Eigen::MatrixXd& fx,
                                   Eigen::MatrixXd& out) const {
  if (!known()) {
    out.noalias() = V * fx;
    return;
  }
  out.setZero();
  addProduct(V, fx, out, false);
}

void JacobianBlocks::addProductLower(const Eigen::MatrixXd& A, const Eigen::MatrixXd& fx,
                                     Eigen::MatrixXd& out) const {
  if (!known()) {
    out.noalias() += A * fx;
    return;
  }
  addProduct(A, fx, out, true);
}

void JacobianBlocks::addProduct(const Eigen::MatrixXd& A, const Eigen::MatrixXd& fx,
                                Eigen::MatrixXd& out, bool lowerOnly) const {
  const int b = blockSize_, height = static_cast<int>(A.rows());
  // Column block g of A fx is the sum over i of A's column block i times block (i, g). A run that
  // holds a dense block is one matrix-vector product per column with the run's rows of fx (its
  // c I blocks are stored in fx too): at these sizes (b about 6) Eigen's GEMV beats its blocked
  // GEMM, which packs both operands for a product only b columns wide. A run of c I blocks only is
  // a sum of scaled columns. lowerOnly keeps rows from g b on.
  for (int g = 0; g < blocks_; ++g) {
    const int r0 = lowerOnly ? g * b : 0, rows = height - r0;
    forEachRun(g, [&](int first, int end, bool anyDense) {
      const int depth = (end - first) * b;
      if (anyDense) {
        const auto Arun = A.block(r0, first * b, rows, depth);
        for (int c = g * b; c < (g + 1) * b; ++c)
          out.col(c).tail(rows).noalias() += Arun * fx.col(c).segment(first * b, depth);
      } else {
        for (int j = first; j < end; ++j)
          out.block(r0, g * b, rows, b) += scale(j, g) * A.block(r0, j * b, rows, b);
      }
    });
  }
}

}  // namespace gpcddp::ddp
