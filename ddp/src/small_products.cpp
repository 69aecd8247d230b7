#include "gpcddp/ddp/small_products.hpp"

#include <cassert>
#include <cmath>

#ifdef __AVX__
#include <immintrin.h>
#endif

namespace gpcddp::ddp {
namespace {

// a * b + c as Eigen's kernels form it: fused where the hardware fuses.
inline double multiplyAdd(double a, double b, double c) {
#ifdef __FMA__
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}

}  // namespace

void transposeInto(const Eigen::MatrixXd& src, Eigen::MatrixXd& dst) {
  using Index = Eigen::Index;
  assert(dst.rows() == src.cols() && dst.cols() == src.rows() && dst.data() != src.data());
  const Index rows = src.rows(), cols = src.cols();
  const Index ls = src.outerStride(), ld = dst.outerStride();
  const double* s = src.data();
  double* d = dst.data();
  Index i = 0;
#ifdef __AVX__
  // 4 x 4 tiles: four source columns in registers, transposed by unpacks and lane swaps; the
  // ragged edges in 2 x 4 and 4 x 2 tiles (the m x n gains, n(K+1) = 30) where they fit.
  for (; i + 4 <= rows; i += 4) {
    Index j = 0;
    for (; j + 4 <= cols; j += 4) {
      const __m256d r0 = _mm256_loadu_pd(s + (j + 0) * ls + i);
      const __m256d r1 = _mm256_loadu_pd(s + (j + 1) * ls + i);
      const __m256d r2 = _mm256_loadu_pd(s + (j + 2) * ls + i);
      const __m256d r3 = _mm256_loadu_pd(s + (j + 3) * ls + i);
      const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
      const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
      _mm256_storeu_pd(d + (i + 0) * ld + j, _mm256_permute2f128_pd(t0, t2, 0x20));
      _mm256_storeu_pd(d + (i + 1) * ld + j, _mm256_permute2f128_pd(t1, t3, 0x20));
      _mm256_storeu_pd(d + (i + 2) * ld + j, _mm256_permute2f128_pd(t0, t2, 0x31));
      _mm256_storeu_pd(d + (i + 3) * ld + j, _mm256_permute2f128_pd(t1, t3, 0x31));
    }
    for (; j + 2 <= cols; j += 2) {  // 4 rows x 2 columns
      const __m256d r0 = _mm256_loadu_pd(s + (j + 0) * ls + i);
      const __m256d r1 = _mm256_loadu_pd(s + (j + 1) * ls + i);
      const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
      _mm_storeu_pd(d + (i + 0) * ld + j, _mm256_castpd256_pd128(t0));
      _mm_storeu_pd(d + (i + 1) * ld + j, _mm256_castpd256_pd128(t1));
      _mm_storeu_pd(d + (i + 2) * ld + j, _mm256_extractf128_pd(t0, 1));
      _mm_storeu_pd(d + (i + 3) * ld + j, _mm256_extractf128_pd(t1, 1));
    }
    for (; j < cols; ++j)
      for (Index q = 0; q < 4; ++q) d[(i + q) * ld + j] = s[j * ls + i + q];
  }
  for (; i + 2 <= rows; i += 2) {  // 2 rows x 4 columns
    Index j = 0;
    for (; j + 4 <= cols; j += 4) {
      const __m128d r0 = _mm_loadu_pd(s + (j + 0) * ls + i);
      const __m128d r1 = _mm_loadu_pd(s + (j + 1) * ls + i);
      const __m128d r2 = _mm_loadu_pd(s + (j + 2) * ls + i);
      const __m128d r3 = _mm_loadu_pd(s + (j + 3) * ls + i);
      _mm256_storeu_pd(d + (i + 0) * ld + j,
                       _mm256_set_m128d(_mm_unpacklo_pd(r2, r3), _mm_unpacklo_pd(r0, r1)));
      _mm256_storeu_pd(d + (i + 1) * ld + j,
                       _mm256_set_m128d(_mm_unpackhi_pd(r2, r3), _mm_unpackhi_pd(r0, r1)));
    }
    for (; j < cols; ++j) {
      d[i * ld + j] = s[j * ls + i];
      d[(i + 1) * ld + j] = s[j * ls + i + 1];
    }
  }
#endif
  for (; i < rows; ++i)
    for (Index j = 0; j < cols; ++j) d[i * ld + j] = s[j * ls + i];
}

void multiplyShallow(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, Eigen::MatrixXd& out) {
  using Index = Eigen::Index;
  const Index rows = A.rows(), cols = B.cols(), depth = A.cols();
  assert(depth >= 1 && B.rows() == depth && out.rows() == rows && out.cols() == cols);
  assert(out.data() != A.data() && out.data() != B.data());
  const double* a = A.data();
  // Column by column, each term a pass down the column (contiguous, vectorizable); the order
  // of the terms per entry is that of the depth index, as in Eigen's kernel, which also adds
  // the sum to its zeroed destination (+ 0.0: an exact zero comes out as +0).
  for (Index c = 0; c < cols; ++c) {
    double* __restrict o = out.data() + c * out.outerStride();
    const double* b = B.data() + c * B.outerStride();
    const double b0 = b[0];
    const double* __restrict a0 = a;
    if (depth == 2) {  // the robot's m: one pass
      const double b1 = b[1];
      const double* __restrict a1 = a + A.outerStride();
      for (Index r = 0; r < rows; ++r) o[r] = multiplyAdd(a1[r], b1, a0[r] * b0) + 0.0;
      continue;
    }
    for (Index r = 0; r < rows; ++r) o[r] = a0[r] * b0;
    for (Index i = 1; i < depth; ++i) {
      const double bi = b[i];
      const double* __restrict ai = a + i * A.outerStride();
      for (Index r = 0; r < rows; ++r) o[r] = multiplyAdd(ai[r], bi, o[r]);
    }
    for (Index r = 0; r < rows; ++r) o[r] += 0.0;  // a zero is +0, as in Eigen's result
  }
}

}  // namespace gpcddp::ddp
