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
  const int b = blockSize_;
  // Column block g of V fx is the sum over i of V's column block i times block (i, g). A run that
  // holds a dense block is one product with the run's rows of fx (its c I blocks are stored in fx
  // too); a run of c I blocks only is a sum of scaled columns.
  out.setZero();
  for (int g = 0; g < blocks_; ++g) {
    auto target = out.middleCols(g * b, b);
    forEachRun(g, [&](int first, int end, bool anyDense) {
      const int rows = (end - first) * b;
      if (anyDense) {
        target.noalias() += V.middleCols(first * b, rows) * fx.block(first * b, g * b, rows, b);
      } else {
        for (int j = first; j < end; ++j) target += scale(j, g) * V.middleCols(j * b, b);
      }
    });
  }
}

void JacobianBlocks::addTransposeProduct(const Eigen::MatrixXd& fx, const Eigen::MatrixXd& B,
                                         Eigen::MatrixXd& out) const {
  if (!known()) {
    out.noalias() += fx.transpose() * B;
    return;
  }
  const int b = blockSize_;
  // Row block g of fx^T B is the sum over i of block (i, g)^T times B's row block i.
  for (int g = 0; g < blocks_; ++g) {
    auto target = out.middleRows(g * b, b);
    forEachRun(g, [&](int first, int end, bool anyDense) {
      const int rows = (end - first) * b;
      if (anyDense) {
        target.noalias() +=
            fx.block(first * b, g * b, rows, b).transpose() * B.middleRows(first * b, rows);
      } else {
        for (int j = first; j < end; ++j) target += scale(j, g) * B.middleRows(j * b, b);
      }
    });
  }
}

}  // namespace gpcddp::ddp
