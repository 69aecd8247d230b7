#include "gpcddp/ddp/jacobian_blocks.hpp"

#include <algorithm>
#include <stdexcept>

#include "gpcddp/ddp/small_products.hpp"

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

void JacobianBlocks::multiplyRight(const Eigen::MatrixXd& V, const Eigen::MatrixXd& fx,
                                   Eigen::MatrixXd& out) const {
  if (!known()) {
    out.noalias() = V * fx;
    return;
  }
  const int b = blockSize_;
  // Column block g of V fx is the sum over i of V's column block i times block (i, g). A run of
  // consecutive non-zero blocks that holds a dense one is one product with the run's rows of fx
  // (its c I blocks are stored in fx too); a run of c I blocks only is a sum of scaled columns.
  for (int g = 0; g < blocks_; ++g) {
    auto target = out.middleCols(g * b, b);
    // The column block starts at zero; a c I block that comes first is written in the same pass
    // as its (exact) sum with that zero, s v + 0 (which turns -0 into +0 as 0 + s v does).
    bool zeroed = false;
    auto ensureZeroed = [&] {
      if (!zeroed) target.setZero();
      zeroed = true;
    };
    int i = 0;
    while (i < blocks_) {
      if (kind(i, g) == Kind::Zero) {
        ++i;
        continue;
      }
      int end = i;
      bool anyDense = false;
      while (end < blocks_ && kind(end, g) != Kind::Zero) anyDense |= kind(end++, g) == Kind::Dense;
      if (anyDense) {
        ensureZeroed();
        const int rows = (end - i) * b;
        if (addProductUsesKernel(V.rows(), rows, b))
          addProduct(V.middleCols(i * b, rows), fx.block(i * b, g * b, rows, b), target);
        else
          target.noalias() += V.middleCols(i * b, rows) * fx.block(i * b, g * b, rows, b);
      } else {
        for (int j = i; j < end; ++j) {
          if (zeroed) {
            target += scale(j, g) * V.middleCols(j * b, b);
          } else {
            target = (scale(j, g) * V.middleCols(j * b, b)).array() + 0.0;
            zeroed = true;
          }
        }
      }
      i = end;
    }
    ensureZeroed();  // a column block of zero blocks only
  }
}

}  // namespace gpcddp::ddp
