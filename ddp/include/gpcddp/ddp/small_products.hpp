#pragma once
// Dense kernels for the backward pass's small products, where Eigen's general routines spend
// most of their time on set-up: a transpose (a strided scalar loop in Eigen) and products of
// small depth (Eigen packs both operands of such a product for its blocked kernel).
//
// Rounding: transposeInto only moves numbers. multiplyShallow sums each entry's terms in the
// order of the depth index: the first product rounded, then one fused multiply-add per term (a
// multiply and an add, each rounded, where the build has no FMA instructions). That is what the
// blocked kernel of Eigen 3.4's matrix product (used once rows + columns + depth >= 20) does at
// depths below 8 for an even number of rows (tested), so that in the backward pass (rows m and
// n(K+1), both even in the experiments) replacing `out.noalias() = A * B` leaves every result
// as it was. For an odd number of rows Eigen sums the last row differently: the two then differ
// in rounding only.

#include <Eigen/Core>

namespace gpcddp::ddp {

/// dst = src^T (dst sized src.cols() x src.rows(), not aliasing src).
void transposeInto(const Eigen::MatrixXd& src, Eigen::MatrixXd& dst);

/// out = A B for a small inner dimension A.cols() = B.rows() >= 1 (out sized A.rows() x
/// B.cols(), not aliasing A or B). Meant for depths of a few (the control dimension).
void multiplyShallow(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, Eigen::MatrixXd& out);

}  // namespace gpcddp::ddp
