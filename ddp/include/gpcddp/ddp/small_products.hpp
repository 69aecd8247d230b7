#pragma once
// Dense kernels for the small products of the backward pass and the gPC dynamics, where
// Eigen's general routines spend most of their time on set-up: a transpose (a strided scalar
// loop in Eigen) and products (Eigen packs both operands for its blocked kernel).
//
// Rounding: every kernel here computes the numbers of the Eigen 3.4 expression it replaces,
// to the last bit (each header comment says which, and the tests compare them bit for bit over
// the shapes they apply to), so that swapping one for the other changes no result of the
// experiments. They reproduce the order in which Eigen's kernels sum each entry's terms, which
// depends on the entry's position in the kernel's row and column groups; where a kernel's rule
// is not the whole story (other packet sizes, cache blocking, matrix-vector fallbacks) it calls
// Eigen. transposeInto only moves numbers; symmetricUpdate adds in a fixed, commutative order.

#include <Eigen/Core>

namespace gpcddp::ddp {

/// dst = src^T (dst sized src.cols() x src.rows(), not aliasing src).
void transposeInto(const Eigen::MatrixXd& src, Eigen::MatrixXd& dst);

/// V = sym(Q + S + S^T), the value-function update of the backward pass, in one pass over the
/// upper triangle: off the diagonal V(i, j) = V(j, i) = 0.5 (v_ij + v_ji) with
/// v_ij = (Q(i, j) + S(i, j)) + S(j, i), and V(i, i) = v_ii. These are exactly the numbers of
/// `V = Q + S + S^T; V = 0.5 (V + V^T)` with the diagonal kept (both additions are commutative,
/// so the two entries of a pair round alike). All three n x n; V may alias neither Q nor S.
void symmetricUpdate(const Eigen::MatrixXd& Q, const Eigen::MatrixXd& S, Eigen::MatrixXd& V);

/// A read-only matrix with any strides (e.g. a column-major view of a row-major block).
using StridedConstMatrixRef =
    Eigen::Ref<const Eigen::MatrixXd, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>>;

/// M^T as a strided view of M's numbers (no copy): view(k, j) = M(j, k).
inline StridedConstMatrixRef transposedView(const Eigen::MatrixXd& M) {
  using Strides = Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>;
  return StridedConstMatrixRef(Eigen::Map<const Eigen::MatrixXd, 0, Strides>(
      M.data(), M.cols(), M.rows(), Strides(1, M.outerStride())));
}

/// out += A B, rounded exactly as Eigen 3.4's matrix product rounds `out.noalias() += A * B`
/// (so that replacing one by the other changes no result), without its packing of both
/// operands. Eigen's blocked kernel sums each entry's terms in the order of the depth index,
/// one fused multiply-add each from zero, and adds the sum to out, except in its 4-column
/// groups for the 1-packet and half-packet rows (the even and the odd terms of the first
/// depth & ~7 summed apart, then added, then the remaining terms) and for a last odd row (by
/// k mod 4 over the first depth & ~3). This kernel does the same. It applies where those rules
/// are the whole story: AVX and FMA without AVX-512 (packets of 4 doubles), no cache blocking
/// (every dimension below 48) and the blocked kernel chosen (rows and columns >= 2,
/// rows + columns + depth >= 20); elsewhere it calls Eigen, so that the result is Eigen's for
/// every shape (tested). B may have any strides (Eigen's product would see the same numbers).
void addProduct(const Eigen::Ref<const Eigen::MatrixXd>& A, const StridedConstMatrixRef& B,
                Eigen::Ref<Eigen::MatrixXd> out);

/// Whether addProduct runs its own kernel for a rows x depth x cols product; elsewhere it calls
/// Eigen's product on the operands it is given. Eigen's rounding there (its coefficient-based
/// products of tiny shapes, its matrix-vector kernels) can depend on how the operands are
/// stored, so a caller that hands addProduct other operands than its original expression had
/// (a stored transpose, a strided view) keeps that expression where this is false.
/// (Inline: the backward pass asks it for every product.)
inline bool addProductUsesKernel(Eigen::Index rows, Eigen::Index depth, Eigen::Index cols) {
#if defined(__AVX__) && defined(__FMA__) && !defined(__AVX512F__)
  // Eigen's blocked kernel without cache blocking (every dimension below 48).
  return rows >= 2 && cols >= 2 && rows + cols + depth >= 20 && rows < 48 && cols < 48 &&
         depth < 48;
#else
  (void)rows, (void)depth, (void)cols;
  return false;
#endif
}

}  // namespace gpcddp::ddp
