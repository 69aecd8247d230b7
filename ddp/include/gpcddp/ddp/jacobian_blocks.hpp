#pragma once
// Block structure of a state Jacobian fx (n x n) seen as a grid of b x b blocks (n = blocks * b),
// each of them exactly zero, exactly c I, or general ("dense").
//
// The gPC-expanded dynamics have it: block (i, g) of the Galerkin Jacobian is
// sum_q P_qj df_i/dx_g(xi_q) Phi_h(xi_q), which is zero when df_i/dx_g vanishes at every node and
// c I when df_i/dx_g = c at every node (the quadrature's Gram matrix being the identity). For the
// wheeled robot 7 of the 9 blocks are such, for the quadrotor about 120 of 144. The backward pass
// of the DDP solver uses the structure for its two O(n^3) products V fx and fx^T V fx, which
// then cost O(n b^2) per dense block instead of O(n^3).
//
// A model that does not know its structure leaves blockSize = 0 (every product is then dense).
// The structure never replaces fx: fx is always complete, and it must agree with the structure.

#include <cassert>
#include <vector>

#include <Eigen/Core>

namespace gpcddp::ddp {

class JacobianBlocks {
 public:
  enum class Kind : unsigned char { Zero, ScaledIdentity, Dense };

  JacobianBlocks() = default;
  /// Storage for blocks x blocks blocks of size blockSize, all Dense.
  JacobianBlocks(int blockSize, int blocks);

  /// False when no structure is known (blockSize 0): treat fx as one dense matrix.
  bool known() const { return blockSize_ > 0; }
  int blockSize() const { return blockSize_; }
  int blocks() const { return blocks_; }

  Kind kind(int i, int g) const { return kind_[index(i, g)]; }
  /// c of a ScaledIdentity block (undefined for the other kinds).
  double scale(int i, int g) const { return scale_[index(i, g)]; }
  void set(int i, int g, Kind kind, double scale = 0.0) {
    kind_[index(i, g)] = kind;
    scale_[index(i, g)] = scale;
  }
  /// Number of Dense blocks.
  int denseCount() const;

  /// out = V fx (V: r x n, out: r x n, not aliasing V).
  void multiplyRight(const Eigen::MatrixXd& V, const Eigen::MatrixXd& fx,
                     Eigen::MatrixXd& out) const;
  /// out += A fx on out's lower block triangle, the blocks (i, g) with i >= g (A, out: n x n, not
  /// aliasing). The blocks above it are left as they were, or (structure unknown) also updated.
  /// For a symmetric V, fx^T V fx = (V fx)^T fx: the backward pass forms its lower half as
  /// addProductLower((V fx)^T, fx) and mirrors it, half the work of the full product.
  void addProductLower(const Eigen::MatrixXd& A, const Eigen::MatrixXd& fx,
                       Eigen::MatrixXd& out) const;

 private:
  void addProduct(const Eigen::MatrixXd& A, const Eigen::MatrixXd& fx, Eigen::MatrixXd& out,
                  bool lowerOnly) const;
  template <class Run>
  void forEachRun(int g, Run&& run) const;
  int index(int i, int g) const {
    assert(i >= 0 && i < blocks_ && g >= 0 && g < blocks_);
    return i + blocks_ * g;
  }
  int blockSize_ = 0, blocks_ = 0;
  std::vector<Kind> kind_;     // column-major: block (i, g) at i + blocks * g
  std::vector<double> scale_;  // c of ScaledIdentity blocks
};

}  // namespace gpcddp::ddp
