#include "gpcddp/ddp/small_products.hpp"

#include <cassert>
#include <cmath>

#ifdef __AVX__
#include <immintrin.h>
#endif

namespace gpcddp::ddp {
namespace {

// One off-diagonal entry pair (i, j), (j, i) of symmetricUpdate.
inline void symmetricPair(const double* q, const double* s, double* v, Eigen::Index ld,
                          Eigen::Index i, Eigen::Index j) {
  const double vij = (q[j * ld + i] + s[j * ld + i]) + s[i * ld + j];
  const double vji = (q[i * ld + j] + s[i * ld + j]) + s[j * ld + i];
  v[j * ld + i] = v[i * ld + j] = 0.5 * (vij + vji);
}

#ifdef __AVX__
// A 4 x 4 tile (four columns from p, leading dimension ld) and its transpose in registers.
struct Tile {
  __m256d c[4];
};
inline Tile loadTile(const double* p, Eigen::Index ld) {
  return {{_mm256_loadu_pd(p), _mm256_loadu_pd(p + ld), _mm256_loadu_pd(p + 2 * ld),
           _mm256_loadu_pd(p + 3 * ld)}};
}
inline Tile transposed(const Tile& t) {
  const __m256d t0 = _mm256_unpacklo_pd(t.c[0], t.c[1]), t1 = _mm256_unpackhi_pd(t.c[0], t.c[1]);
  const __m256d t2 = _mm256_unpacklo_pd(t.c[2], t.c[3]), t3 = _mm256_unpackhi_pd(t.c[2], t.c[3]);
  return {{_mm256_permute2f128_pd(t0, t2, 0x20), _mm256_permute2f128_pd(t1, t3, 0x20),
           _mm256_permute2f128_pd(t0, t2, 0x31), _mm256_permute2f128_pd(t1, t3, 0x31)}};
}
inline void storeTile(double* p, Eigen::Index ld, const Tile& t) {
  for (int c = 0; c < 4; ++c) _mm256_storeu_pd(p + c * ld, t.c[c]);
}
#endif

}  // namespace

void symmetricUpdate(const Eigen::MatrixXd& Q, const Eigen::MatrixXd& S, Eigen::MatrixXd& V) {
  using Index = Eigen::Index;
  const Index n = Q.rows();
  assert(Q.cols() == n && S.rows() == n && S.cols() == n && V.rows() == n && V.cols() == n);
  assert(V.data() != Q.data() && V.data() != S.data());
  assert(Q.outerStride() == n && S.outerStride() == n && V.outerStride() == n);
  const double* q = Q.data();
  const double* s = S.data();
  double* v = V.data();
  Index tiled = 0;
#ifdef __AVX__
  // Tile (I, J) and its mirror (J, I), I <= J, in registers: the mirror's transposes give v_ji
  // at the positions of v_ij. Diagonal tiles too (their diagonal is rewritten below).
  tiled = n - n % 4;
  const __m256d half = _mm256_set1_pd(0.5);
  for (Index j = 0; j < tiled; j += 4)
    for (Index i = 0; i <= j; i += 4) {
      const Tile qa = loadTile(q + j * n + i, n), sa = loadTile(s + j * n + i, n);
      const Tile qb = transposed(loadTile(q + i * n + j, n));
      const Tile sb = transposed(loadTile(s + i * n + j, n));
      Tile out;
      for (int c = 0; c < 4; ++c) {
        const __m256d vij = _mm256_add_pd(_mm256_add_pd(qa.c[c], sa.c[c]), sb.c[c]);
        const __m256d vji = _mm256_add_pd(_mm256_add_pd(qb.c[c], sb.c[c]), sa.c[c]);
        out.c[c] = _mm256_mul_pd(half, _mm256_add_pd(vij, vji));
      }
      storeTile(v + j * n + i, n, out);
      if (i != j) storeTile(v + i * n + j, n, transposed(out));
    }
#endif
  // The columns right of the tiles (all rows above the diagonal), then the diagonal.
  for (Index j = tiled; j < n; ++j)
    for (Index i = 0; i < j; ++i) symmetricPair(q, s, v, n, i, j);
  for (Index i = 0; i < n; ++i) v[i * n + i] = (q[i * n + i] + s[i * n + i]) + s[i * n + i];
}

#if defined(__AVX__) && defined(__FMA__) && !defined(__AVX512F__)
namespace {

// The micro-kernels of addProduct. a(i, k) = a[i + k la], b(k, j) = b[k bk + j lb],
// o(i, j) = o[i + j lo].
struct ProductOperands {
  const double* a;
  Eigen::Index la;
  const double* b;
  Eigen::Index bk, lb;
  double* o;
  Eigen::Index lo;
  Eigen::Index depth;
  const double* bAt(Eigen::Index k, Eigen::Index j) const { return b + k * bk + j * lb; }
};

// P packets of rows from r, C columns from j: one sum per entry in the order of k.
template <int P, int C>
inline void sequentialTile(const ProductOperands& x, Eigen::Index r, Eigen::Index j) {
  __m256d acc[P][C];
  for (int p = 0; p < P; ++p)
    for (int c = 0; c < C; ++c) acc[p][c] = _mm256_setzero_pd();
  for (Eigen::Index k = 0; k < x.depth; ++k) {
    __m256d ak[P];
    for (int p = 0; p < P; ++p) ak[p] = _mm256_loadu_pd(x.a + k * x.la + r + 4 * p);
    for (int c = 0; c < C; ++c) {
      const __m256d bk = _mm256_broadcast_sd(x.bAt(k, j + c));
      for (int p = 0; p < P; ++p) acc[p][c] = _mm256_fmadd_pd(ak[p], bk, acc[p][c]);
    }
  }
  for (int c = 0; c < C; ++c)
    for (int p = 0; p < P; ++p) {
      double* o = x.o + r + 4 * p + (j + c) * x.lo;
      _mm256_storeu_pd(o, _mm256_add_pd(_mm256_loadu_pd(o), acc[p][c]));
    }
}

// One packet (V = __m256d, 4 rows) or half packet (__m128d, 2 rows) of rows from r, C columns
// from j; split: the even and the odd terms of the first peeledDepth apart, then added.
template <typename V, int C>
inline void splitTile(const ProductOperands& x, Eigen::Index r, Eigen::Index j, bool split,
                      Eigen::Index peeledDepth) {
  constexpr bool wide = sizeof(V) == sizeof(__m256d);
  auto load = [](const double* p) {
    if constexpr (wide)
      return _mm256_loadu_pd(p);
    else
      return _mm_loadu_pd(p);
  };
  auto broadcast = [](const double* p) {
    if constexpr (wide)
      return _mm256_broadcast_sd(p);
    else
      return _mm_set1_pd(*p);
  };
  auto fma = [](V a, V b, V c) {
    if constexpr (wide)
      return _mm256_fmadd_pd(a, b, c);
    else
      return _mm_fmadd_pd(a, b, c);
  };
  auto add = [](V a, V b) {
    if constexpr (wide)
      return _mm256_add_pd(a, b);
    else
      return _mm_add_pd(a, b);
  };
  auto zero = [] {
    if constexpr (wide)
      return _mm256_setzero_pd();
    else
      return _mm_setzero_pd();
  };
  V even[C], odd[C];
  for (int c = 0; c < C; ++c) even[c] = odd[c] = zero();
  Eigen::Index k = 0;
  if (split) {
    for (; k < peeledDepth; k += 2) {
      const V a0 = load(x.a + k * x.la + r), a1 = load(x.a + (k + 1) * x.la + r);
      for (int c = 0; c < C; ++c) {
        even[c] = fma(a0, broadcast(x.bAt(k, j + c)), even[c]);
        odd[c] = fma(a1, broadcast(x.bAt(k + 1, j + c)), odd[c]);
      }
    }
    for (int c = 0; c < C; ++c) even[c] = add(even[c], odd[c]);
  }
  for (; k < x.depth; ++k) {
    const V ak = load(x.a + k * x.la + r);
    for (int c = 0; c < C; ++c) even[c] = fma(ak, broadcast(x.bAt(k, j + c)), even[c]);
  }
  for (int c = 0; c < C; ++c) {
    double* o = x.o + r + (j + c) * x.lo;
    if constexpr (wide)
      _mm256_storeu_pd(o, add(_mm256_loadu_pd(o), even[c]));
    else
      _mm_storeu_pd(o, add(_mm_loadu_pd(o), even[c]));
  }
}

// The single last row of an odd row count (Eigen's "remaining rows" path, vectorized over the
// columns): in a 4-column group the terms of the first depth & ~3 summed apart by k mod 4 and
// combined as (s0 + s1) + (s2 + s3), then the remaining terms; otherwise one sum.
template <int C>
inline void lastRow(const ProductOperands& x, Eigen::Index i, Eigen::Index j) {
  const double* a = x.a + i;
  for (int c = 0; c < C; ++c) {
    double sum = 0.0;
    Eigen::Index k = 0;
    if (C == 4) {
      double s[4] = {0.0, 0.0, 0.0, 0.0};
      for (; k < (x.depth & ~Eigen::Index(3)); k += 4)
        for (int q = 0; q < 4; ++q) s[q] = std::fma(a[(k + q) * x.la], *x.bAt(k + q, j + c), s[q]);
      sum = (s[0] + s[1]) + (s[2] + s[3]);
    }
    for (; k < x.depth; ++k) sum = std::fma(a[k * x.la], *x.bAt(k, j + c), sum);
    x.o[i + (j + c) * x.lo] += sum;
  }
}

// A tile of `packets` < P + 1 packets (a compile-time size for each count).
template <int P, int C>
inline void sequentialRest(const ProductOperands& x, Eigen::Index r, Eigen::Index packets,
                           Eigen::Index j) {
  if constexpr (P > 0) {
    if (packets == P)
      sequentialTile<P, C>(x, r, j);
    else
      sequentialRest<P - 1, C>(x, r, packets, j);
  }
}

// Packets of rows from r, C columns from j, all summed in order: tiles of at most 12
// accumulators (enough independent sums to hide the FMA latency, few enough for registers).
template <int C>
inline void sequentialRows(const ProductOperands& x, Eigen::Index r, Eigen::Index packets,
                           Eigen::Index j) {
  constexpr int kMaxPackets = C == 1 ? 8 : 12 / C;
  for (; packets >= kMaxPackets; packets -= kMaxPackets, r += 4 * kMaxPackets)
    sequentialTile<kMaxPackets, C>(x, r, j);
  sequentialRest<kMaxPackets - 1, C>(x, r, packets, j);  // the rest in one tile
}

// One of Eigen's 4-column groups: its 3- and 2-packet rows summed in order, then the 1-packet
// and half-packet rows with their sums split, then a last odd row.
inline void columnGroup(const ProductOperands& x, Eigen::Index rows,
                        Eigen::Index sequentialRowCount, Eigen::Index j) {
  sequentialRows<4>(x, 0, sequentialRowCount / 4, j);
  Eigen::Index r = sequentialRowCount;
  const Eigen::Index peeledDepth = x.depth & ~Eigen::Index(7);
  if (rows - r >= 4) {
    splitTile<__m256d, 4>(x, r, j, true, peeledDepth);
    r += 4;
  }
  if (rows - r >= 2) {
    splitTile<__m128d, 4>(x, r, j, true, peeledDepth);
    r += 2;
  }
  if (r < rows) lastRow<4>(x, r, j);
}

// The C < 4 columns right of the last group: every entry one sum in order.
template <int C>
inline void remainingColumns(const ProductOperands& x, Eigen::Index rows, Eigen::Index j) {
  sequentialRows<C>(x, 0, rows / 4, j);
  Eigen::Index r = rows - rows % 4;
  if (rows - r >= 2) {
    splitTile<__m128d, C>(x, r, j, false, 0);
    r += 2;
  }
  if (r < rows) lastRow<C>(x, r, j);
}

}  // namespace
#endif

void addProduct(const Eigen::Ref<const Eigen::MatrixXd>& A, const StridedConstMatrixRef& B,
                Eigen::Ref<Eigen::MatrixXd> out) {
  using Index = Eigen::Index;
  const Index rows = A.rows(), depth = A.cols(), cols = B.cols();
  assert(B.rows() == depth && out.rows() == rows && out.cols() == cols);
#if defined(__AVX__) && defined(__FMA__) && !defined(__AVX512F__)
  if (addProductUsesKernel(rows, depth, cols)) {
    // Eigen's row groups: 3 and 2 packets (one sum per entry), then 1 packet and half packets
    // (fewer than 8 rows; even and odd terms apart in the 4-column groups), then one row.
    const Index sequentialRowCount = (rows / 12) * 12 + ((rows % 12) / 8) * 8;
    const ProductOperands x{A.data(),        A.outerStride(), B.data(),          B.innerStride(),
                            B.outerStride(), out.data(),      out.outerStride(), depth};
    Index j = 0;
    for (; j + 4 <= cols; j += 4) columnGroup(x, rows, sequentialRowCount, j);
    switch (cols - j) {
      case 3:
        remainingColumns<3>(x, rows, j);
        break;
      case 2:
        remainingColumns<2>(x, rows, j);
        break;
      case 1:
        remainingColumns<1>(x, rows, j);
        break;
      default:
        break;
    }
    return;
  }
#endif
  out.noalias() += A * B;
}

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
    for (; j + 4 <= cols; j += 4)
      storeTile(d + i * ld + j, ld, transposed(loadTile(s + j * ls + i, ls)));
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

}  // namespace gpcddp::ddp
