#include "gpcddp/uq/gauss_quadrature.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

// How the rules are computed (docs/algorithms.md, "Gauss rules at any n").
//
// Only two families are computed: Laguerre(alpha) and Jacobi(alpha, beta). Legendre is
// Jacobi(0, 0); the n-point Hermite rule is folded onto the floor(n/2)-point Laguerre rule of
// alpha = -1/2 (n even) or +1/2 (n odd) by t = x^2 / 2, so its weights in the tails come with the
// same relative accuracy as Laguerre's.
//
// Accuracy near an end of the support. A node x near 1 (Jacobi) or near 0 (Laguerre) is a
// poor variable: the three-term recurrence in x, like any eigensolver of the Jacobi matrix J,
// gets it to an absolute, not relative, error of a few ulps of |J|, and the weight there depends
// on the distance t = 1 - x (or t = x) to the end (at n = 10000 Legendre's t_1 = 2.9e-8, so the
// weight would be wrong in its 9th digit). So every node is computed in its distance t to the
// nearer end sigma: M = sign (sigma I - J) is positive definite, M = L D L^T has a unit lower
// bidiagonal L and pivots D in closed form (the polynomials' values at the end), and the
// shifted factorization M - t I = L+ D+ L+^T by the stationary qd transform (Dhillon & Parlett,
// here in a division-free projective form) gives, in one O(n) sweep and with small relative
// errors: the number of eigenvalues below t (Sturm count), the polynomial, and the Christoffel
// sum S(t) = sum_{k<n} phihat_k(x)^2 = 1 / w, carried with a separate binary exponent so that the
// weights of the far tails (e^-20000 and less) are computed in log scale without overflow.
//
// Initial guesses. For n < kMarchingFrom, and as the fallback, the eigenvalues of J (tridiagonal
// QR, O(n^2) with a large constant: 2.5 s at n = 10000). Otherwise the roots are marched from
// one root found by bisection (Sturm counts) to the next with Taylor series of the polynomial's
// normal-form differential equation P u'' + R u = 0 (u = sqrt(rho pi) p_n; Glaser, Liu &
// Rokhlin 2007), O(n) in all, and the last few roots next to a singular end (where the series'
// radius runs out) by Newton with implicit deflation (Maehly) from the end. Every guess is then
// polished by Newton sweeps in t until the step is below kAcceptStep of the local spacing
// (marched guesses are within ~2e-10 of it: one sweep); the Sturm count at the last sweep
// certifies that guess i converged to root i (a skipped or repeated root is detected, and the
// eigenvalue guesses are tried instead).
//
// Cost: O(n^2), one sweep per node, vectorized over kLanes nodes at a time (about 0.4 ns per
// node and recurrence step on this project's machine); the marching is O(n).

namespace gpcddp::uq {
namespace {

constexpr int kMarchingFrom = 65;     // below: eigenvalue guesses (cheap at that size)
constexpr int kLanes = 16;            // nodes per vectorized sweep
constexpr double kAcceptStep = 1e-8;  // Newton step / local spacing at which a node is final
constexpr int kMaxPolishSweeps = 12;
constexpr double kRescaleAbove = 0x1p600;
constexpr double kRescaleBy = 0x1p-300;
constexpr double kRescaleLog = 600.0 * std::numbers::ln2;

enum class CoreKind { Laguerre, Jacobi };

// The family a rule is computed for, with A = alpha + 1 and B = beta + 1: every sum in the
// closed forms of b_k and of the pivots is then of non-negative terms (1 + alpha is exact for
// alpha near -1), so each has a relative error of a few ulps. (a_k, with its B - A, only feeds
// the eigenvalue guesses.)
struct Core {
  CoreKind kind = CoreKind::Laguerre;
  double A = 1.0, B = 1.0;
  int n = 0;
};

// Monic recurrence p_{k+1} = (x - a_k) p_k - b_k p_{k-1}.
double monicA(const Core& c, int k) {
  const double A = c.A, B = c.B;
  if (c.kind == CoreKind::Laguerre) return 2.0 * k + A;
  if (k == 0) return (B - A) / (A + B);
  return (B - A) * (A + B - 2.0) / ((2.0 * k - 2.0 + A + B) * (2.0 * k + A + B));
}

double monicB(const Core& c, int k) {  // k >= 1
  const double A = c.A, B = c.B;
  if (c.kind == CoreKind::Laguerre) return k * (k - 1.0 + A);
  if (k == 1) return 4.0 * A * B / ((A + B) * (A + B) * (A + B + 1.0));
  const double s = 2.0 * k - 2.0 + A + B;
  return 4.0 * k * (k - 1.0 + A) * (k - 1.0 + B) * (k - 2.0 + A + B) /
         (s * s * (2.0 * k - 1.0 + A + B) * (2.0 * k - 3.0 + A + B));
}

// M = sign (sigma I - J) = L D L^T for the end sigma of the support; x = sigma - sign t.
struct Factor {
  double sigma = 0.0;
  double sign = -1.0;
  double endA = 1.0;          // A of the end sigma (B at sigma = -1), for dLogChristoffel
  double otherB = 1.0;        // the other parameter
  std::vector<double> d;      // pivots d_k, k < n
  std::vector<double> beta;   // 1 / sqrt(b_{k+1}), k < n
  std::vector<double> qBeta;  // sqrt(b_{k+1}) / d_k, k < n
  int size() const { return static_cast<int>(d.size()); }
};

// end: 0 for Laguerre (x = t), +1 or -1 for Jacobi (t = 1 - x or 1 + x). The pivots are
// d_k = sign p_{k+1}(sigma) / p_k(sigma) of the monic polynomials: k + A for Laguerre,
// 2 (k + A)(k - 1 + A + B) / ((2k - 1 + A + B)(2k + A + B)) for Jacobi at 1 (A and B swapped
// at -1).
Factor makeFactor(const Core& c, int end) {
  Factor f;
  const int n = c.n;
  double A = c.A, B = c.B;
  if (c.kind == CoreKind::Jacobi) {
    f.sigma = end;
    f.sign = end;
    if (end < 0) std::swap(A, B);
  }
  f.endA = A;
  f.otherB = B;
  f.d.resize(n);
  f.beta.resize(n);
  f.qBeta.resize(n);
  for (int k = 0; k < n; ++k) {
    if (c.kind == CoreKind::Laguerre)
      f.d[k] = k + A;
    else if (k == 0)
      f.d[k] = 2.0 * A / (A + B);
    else
      f.d[k] = 2.0 * (k + A) * (k - 1.0 + A + B) / ((2.0 * k - 1.0 + A + B) * (2.0 * k + A + B));
    const double b = monicB(c, k + 1);
    f.beta[k] = 1.0 / std::sqrt(b);
    f.qBeta[k] = std::sqrt(b) / f.d[k];
  }
  return f;
}

// d/dt log S at a root, S = sum_{k<n} phihat_k^2: by Christoffel-Darboux S = s_n phihat_n'
// phihat_{n-1} there, so S'/S = phihat_n'' / phihat_n' = -Q / pi from the differential equation
// pi y'' + Q y' + ... = 0 (Laguerre: pi = x, Q = A - x; Jacobi: pi = 1 - x^2,
// Q = B - A - (A + B) x), written in t without cancellation.
double dLogChristoffel(const Core& c, const Factor& f, double t) {
  if (c.kind == CoreKind::Laguerre) return (t - f.endA) / t;
  return -(2.0 * f.endA - (f.endA + f.otherB) * t) / (t * (2.0 - t));
}

// The stationary qd transform M - t I = L+ D+ L+^T (s_0 = -t, D+_k = d_k + s_k,
// s_{k+1} = b_{k+1} s_k / (d_k D+_k) - t) in projective form, without divisions: with
// v_k = sign^k phihat_k(x) = prod_{j<k} D+_j / sqrt(b_{j+1}) and u_k = s_k v_k,
//   v_{k+1} = (d_k v_k + u_k) / sqrt(b_{k+1}),   u_{k+1} = sqrt(b_{k+1}) / d_k u_k - t v_{k+1},
// the same sums of the same terms as the qd transform, so the same small relative errors. The
// sign changes of v are the negative pivots and S = sum_{k<n} v_k^2 is the Christoffel sum. The
// Newton step needs no derivative recurrence: by Christoffel-Darboux
// S = s_n (phihat_n' phihat_{n-1} - phihat_{n-1}' phihat_n), so next to a root
// phihat_n' = S / (s_n phihat_{n-1}) (1 + O(step / spacing)) and the step in t is
// s_n v_n v_{n-1} / S, with a relative error of the order of the step over the spacing
// (quadratic convergence all the same).
struct SweepResult {
  double step = 0.0;    // Newton step in t
  bool atRoot = false;  // v_n exactly 0
  int below = 0;        // eigenvalues of M below t
  double logS = 0.0;    // log sum_{k<n} phihat_k(x)^2 = -log(Christoffel weight)
};

// One sweep for kLanes values of t at once: the lanes are independent, so the compiler
// vectorizes across them and the latency of the recurrence is hidden.
void sweepLanes(const Factor& fac, const double* tIn, SweepResult* out) {
  const int n = fac.size();
  double t[kLanes], v[kLanes], vBefore[kLanes], u[kLanes], sum[kLanes], changes[kLanes],
      scaled[kLanes];
  for (int l = 0; l < kLanes; ++l) {
    t[l] = tIn[l];
    v[l] = 1.0;
    vBefore[l] = 0.0;
    u[l] = -t[l];
    sum[l] = 0.0;
    changes[l] = 0.0;
    scaled[l] = 0.0;
  }
  const double* d = fac.d.data();
  const double* beta = fac.beta.data();
  const double* qBeta = fac.qBeta.data();
  const auto step = [&](int k) {
    const double dk = d[k], bk = beta[k], qk = qBeta[k];
    for (int l = 0; l < kLanes; ++l) {
      sum[l] += v[l] * v[l];
      const double vNext = (dk * v[l] + u[l]) * bk;
      changes[l] += (vNext < 0.0) != (v[l] < 0.0) ? 1.0 : 0.0;
      u[l] = qk * u[l] - t[l] * vNext;
      vBefore[l] = v[l];
      v[l] = vNext;
    }
  };
  // v and u scaled by 2^-300 (the sum by 2^-600) whenever the sum passes 2^600: over four steps
  // they grow by far less than the factor left before overflow.
  const auto rescale = [&] {
    double largest = 0.0;
    for (int l = 0; l < kLanes; ++l) largest = std::max(largest, sum[l]);
    if (largest <= kRescaleAbove) return;
    for (int l = 0; l < kLanes; ++l) {
      if (sum[l] > kRescaleAbove) {
        v[l] *= kRescaleBy;
        u[l] *= kRescaleBy;
        sum[l] *= kRescaleBy * kRescaleBy;
        scaled[l] += 1.0;
      }
    }
  };
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    step(k);
    step(k + 1);
    step(k + 2);
    step(k + 3);
    rescale();
  }
  for (; k < n; ++k) step(k);
  const double sqrtBn = 1.0 / beta[n - 1];
  for (int l = 0; l < kLanes; ++l) {
    out[l].step = sqrtBn * v[l] * (vBefore[l] / sum[l]);
    out[l].atRoot = v[l] == 0.0;
    out[l].below = static_cast<int>(changes[l]);
    out[l].logS = std::log(sum[l]) + scaled[l] * kRescaleLog;
  }
}

void sweep(const Factor& fac, const std::vector<double>& t, std::vector<SweepResult>& out) {
  out.resize(t.size());
  double lanes[kLanes];
  SweepResult results[kLanes];
  for (std::size_t i0 = 0; i0 < t.size(); i0 += kLanes) {
    const std::size_t count = std::min<std::size_t>(kLanes, t.size() - i0);
    for (int l = 0; l < kLanes; ++l) lanes[l] = t[i0 + std::min<std::size_t>(l, count - 1)];
    sweepLanes(fac, lanes, results);
    for (std::size_t l = 0; l < count; ++l) out[i0 + l] = results[l];
  }
}

// Scalar sweep: the Sturm count and d/dt log|det(M - t I)| = v_n' / v_n.
struct DeterminantAt {
  int below = 0;
  double dlogDet = 0.0;
};

DeterminantAt determinantAt(const Factor& fac, double t) {
  double v = 1.0, u = -t, dv = 0.0, du = -1.0;
  DeterminantAt r;
  for (int k = 0; k < fac.size(); ++k) {
    const double vNext = (fac.d[k] * v + u) * fac.beta[k];
    const double dvNext = (fac.d[k] * dv + du) * fac.beta[k];
    r.below += (vNext < 0.0) != (v < 0.0);
    u = fac.qBeta[k] * u - t * vNext;
    du = fac.qBeta[k] * du - vNext - t * dvNext;
    v = vNext;
    dv = dvNext;
    const double size = std::abs(v) + std::abs(dv);
    if (size > kRescaleAbove) {
      v *= kRescaleBy;
      u *= kRescaleBy;
      dv *= kRescaleBy;
      du *= kRescaleBy;
    }
  }
  r.dlogDet = dv / v;
  return r;
}

int eigenvaluesBelow(const Factor& fac, double t) {
  double v = 1.0, u = -t;
  int below = 0;
  for (int k = 0; k < fac.size(); ++k) {
    const double vNext = (fac.d[k] * v + u) * fac.beta[k];
    below += (vNext < 0.0) != (v < 0.0);
    u = fac.qBeta[k] * u - t * vNext;
    v = vNext;
    if (std::abs(v) > kRescaleAbove) {
      v *= kRescaleBy;
      u *= kRescaleBy;
    }
  }
  return below;
}

// The j-th smallest eigenvalue of M (j = 0, 1, ...) in [0, upper]: bisection on Sturm counts
// until [lo, hi] holds it alone, then Newton safeguarded by the bracket.
double bisectEigenvalue(const Factor& fac, int j, double upper) {
  double lo = 0.0, hi = upper;
  int belowLo = 0, belowHi = fac.size();
  for (int it = 0; it < 200 && !(belowLo == j && belowHi == j + 1); ++it) {
    const double mid = 0.5 * (lo + hi);
    const int below = eigenvaluesBelow(fac, mid);
    if (below <= j) {
      lo = mid;
      belowLo = below;
    } else {
      hi = mid;
      belowHi = below;
    }
  }
  double t = 0.5 * (lo + hi);
  for (int it = 0; it < 100; ++it) {
    const DeterminantAt at = determinantAt(fac, t);
    if (at.below <= j)
      lo = t;
    else
      hi = t;
    const double step = -1.0 / at.dlogDet;
    double next = t + step;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double change = std::abs(next - t);
    t = next;
    if (change <= 1e-15 * t || hi - lo <= 4.0 * std::numeric_limits<double>::epsilon() * hi) break;
  }
  return t;
}

// The `count` smallest eigenvalues of M (the nodes nearest the factor's end), by Newton with
// implicit deflation (Maehly) from t = 0: from the left of all the remaining roots of a
// real-rooted polynomial Newton increases monotonically to the smallest one. Each found root is
// appended to `roots` (ascending t); false if an iteration does not settle.
bool rootsFromTheEnd(const Factor& fac, int count, std::vector<double>& roots) {
  roots.clear();
  for (int j = 0; j < count; ++j) {
    // Not just above the last root found: there v_n(t) ~ 0 has a large relative error and
    // its log-derivative minus the deflation term would cancel. These roots lie next to a
    // singular end, where each is more than 1.5 times the previous one (Bessel zeros).
    double t = j == 0 ? 0.0 : roots.back() * 1.05;
    bool settled = false;
    for (int it = 0; it < 200; ++it) {
      double slope = determinantAt(fac, t).dlogDet;
      for (double found : roots) slope -= 1.0 / (t - found);
      // Monotone from the left; at the root, rounding gives steps of either sign.
      const double step = -1.0 / slope;
      if (!std::isfinite(step)) break;
      t += step;
      if (std::abs(step) <= 1e-12 * t) {  // a guess: the polish takes it to the last digits
        settled = true;
        break;
      }
    }
    // The Sturm counts on either side confirm that it is the j-th root.
    if (!settled || eigenvaluesBelow(fac, t * (1.0 - 1e-9)) != j ||
        eigenvaluesBelow(fac, t * (1.0 + 1e-9)) != j + 1)
      return false;
    roots.push_back(t);
  }
  return true;
}

// ---- Marching: Taylor series of the normal form P(x) u'' + R(x) u = 0 ----------------------
//
// Laguerre: u = x^(A/2) e^(-x/2) L_n, P = x^2, R = -x^2/4 + (n + A/2) x + A (2 - A) / 4.
// Jacobi:   u = (1-x)^(A/2) (1+x)^(B/2) P_n, P = ((1-x)(1+x))^2,
//           R = A(2-A)/4 (1+x)^2 + B(2-B)/4 (1-x)^2 + (n(n-1+A+B) + AB/2) (1-x)(1+x).
// u has the roots of p_n and (unlike p_n itself) a slowly varying amplitude, so the series
// between neighbouring roots neither grows nor cancels much.
class NormalForm {
 public:
  explicit NormalForm(const Core& c) : c_(c) {}

  // Coefficients of P(x0 + H tau) and H^2 R(x0 + H tau) in powers of tau.
  void at(double x0, double H, double P[5], double R[3]) const {
    const double A = c_.A, B = c_.B, n = c_.n;
    if (c_.kind == CoreKind::Laguerre) {
      const double kappa = n + 0.5 * A;
      P[0] = x0 * x0;
      P[1] = 2.0 * x0 * H;
      P[2] = H * H;
      P[3] = P[4] = 0.0;
      R[0] = (0.25 * A * (2.0 - A) + x0 * (kappa - 0.25 * x0)) * H * H;
      R[1] = (kappa - 0.5 * x0) * H * H * H;
      R[2] = -0.25 * H * H * H * H;
      return;
    }
    const double t0 = 1.0 - x0, s0 = 1.0 + x0;
    const double g0 = t0 * s0, g1 = (t0 - s0) * H, g2 = -H * H;  // (1-x)(1+x)
    P[0] = g0 * g0;
    P[1] = 2.0 * g0 * g1;
    P[2] = g1 * g1 + 2.0 * g0 * g2;
    P[3] = 2.0 * g1 * g2;
    P[4] = g2 * g2;
    const double a4 = 0.25 * A * (2.0 - A), b4 = 0.25 * B * (2.0 - B);
    const double c2 = n * (n - 1.0 + A + B) + 0.5 * A * B;
    R[0] = (a4 * s0 * s0 + b4 * t0 * t0 + c2 * g0) * H * H;
    R[1] = (2.0 * (a4 * s0 - b4 * t0) * H + c2 * g1) * H * H;
    R[2] = ((a4 + b4) * H * H + c2 * g2) * H * H;
  }

  // The local spacing of the roots, pi / sqrt(R / P), where the solutions oscillate.
  double wkbSpacing(double x0) const {
    double P[5], R[3];
    at(x0, 1.0, P, R);
    return R[0] > 0.0 && P[0] > 0.0 ? std::numbers::pi / std::sqrt(R[0] / P[0]) : 0.0;
  }

  // Distance from x0 to the singular point of the equation in direction dir.
  double reach(double x0, int dir) const {
    if (c_.kind == CoreKind::Laguerre)
      return dir < 0 ? x0 : std::numeric_limits<double>::infinity();
    return dir < 0 ? 1.0 + x0 : 1.0 - x0;
  }

 private:
  Core c_;
};

// Taylor coefficients C_j of u(x0 + H tau) / (H u'(x0)) at a root x0 (C_0 = 0, C_1 = 1), enough
// of them for |tau| <= tauMax; false if the series has not converged by kMaxTerms terms.
constexpr int kMaxTerms = 160;

bool seriesAtRoot(const NormalForm& form, double x0, double H, double tauMax,
                  std::vector<double>& C) {
  double P[5], R[3];
  form.at(x0, H, P, R);
  const double invP0 = 1.0 / P[0];
  C.assign(2, 0.0);
  C[1] = 1.0;
  double largest = tauMax, power = tauMax;
  for (int m = 0; m + 2 < kMaxTerms; ++m) {
    // Coefficient of tau^m of P u'' + R u = 0, solved for C_{m+2}.
    double acc = 0.0;
    for (int i = 1; i <= 4 && i <= m; ++i)
      acc += P[i] * ((m - i + 2.0) * (m - i + 1.0)) * C[m - i + 2];
    for (int i = 0; i <= 2 && i <= m; ++i) acc += R[i] * C[m - i];
    C.push_back(-acc * invP0 / ((m + 2.0) * (m + 1.0)));
    power *= tauMax;
    const double term = std::abs(C.back()) * power;
    largest = std::max(largest, term);
    const double previous = std::abs(C[m + 1]) * power / tauMax;
    if (m >= 6 && term <= 1e-16 * largest && previous <= 1e-16 * largest) return true;
  }
  return false;
}

// g(tau) = u / (H u'(x0) tau) = sum_{j>=1} C_j tau^(j-1) and its derivative, by Horner in
// tau^2 on the even and odd terms separately (two independent chains: half the latency).
void deflated(const std::vector<double>& C, double tau, double& g, double& dg) {
  // g = E(tau^2) + tau O(tau^2) with E = sum C_{2i+1} y^i, O = sum C_{2i+2} y^i, y = tau^2;
  // dg = 2 tau E'(y) + O(y) + 2 y O'(y).
  const double y = tau * tau;
  const std::size_t top = C.size() - 1;
  double e = 0.0, de = 0.0, o = 0.0, dO = 0.0;
  for (std::size_t j = top; j >= 1; --j) {
    if (j % 2 == 1) {
      de = de * y + e;
      e = e * y + C[j];
    } else {
      dO = dO * y + o;
      o = o * y + C[j];
    }
  }
  g = e + tau * o;
  dg = 2.0 * tau * de + o + 2.0 * y * dO;
}

// Marches from the root x0 in direction dir, appending up to `count` further roots to `out`.
// Returns how many were found: fewer than `count` where the series' radius runs out next to a
// singular end (the rest are found from the end), -1 where a step fails.
int march(const NormalForm& form, double x0, int dir, int count, std::vector<double>& out) {
  std::vector<double> C;
  double x = x0, gap = 0.0, gapBefore = 0.0;
  for (int found = 0; found < count; ++found) {
    double h0 = gap > 0.0 ? (gapBefore > 0.0 ? gap * std::clamp(gap / gapBefore, 0.5, 2.0) : gap)
                          : form.wkbSpacing(x);
    if (!(h0 > 0.0) || !std::isfinite(h0)) return -1;
    const double reach = form.reach(x, dir);
    bool stepped = false;
    for (int attempt = 0; attempt < 4 && !stepped; ++attempt, h0 *= 2.0) {
      const double reachTau = 0.7 * reach / h0;
      if (reachTau < 1.25) return found;  // the next root may lie beyond the series' radius
      const double H = dir * h0;
      double a = 0.0, b = 0.0, g = 0.0, dg = 0.0;
      // Usually the next root is near the predicted tau = 1: g > 0 at 3/8 and 3/4 and g <= 0 at
      // 3/2 bracket it (a root before 3/4 with g > 0 again at 3/4 would need the spacing to
      // shrink below 3/8 of the last one). Else the first sign change of g on a grid of 1/4
      // up to tau = 3 (two roots within h0 / 4 would need it to shrink fourfold in one step).
      const double quickMax = std::min(1.5, reachTau);
      if (seriesAtRoot(form, x, H, quickMax, C)) {
        double g1 = 0.0, g2 = 0.0;
        deflated(C, 0.375, g1, dg);
        deflated(C, 0.75, g2, dg);
        deflated(C, quickMax, g, dg);
        if (g1 > 0.0 && g2 > 0.0 && g <= 0.0) {
          a = 0.75;
          b = quickMax;
        }
      }
      if (b == 0.0) {
        const double tauMax = std::min(3.0, reachTau);
        if (!seriesAtRoot(form, x, H, tauMax, C)) return std::isfinite(reach) ? found : -1;
        for (double tau = 0.25; tau <= tauMax + 1e-12; tau += 0.25) {
          deflated(C, tau, g, dg);
          if (g <= 0.0) {
            a = tau - 0.25;
            b = tau;
            break;
          }
        }
        if (b == 0.0) {
          if (tauMax < 3.0) return found;  // beyond the reach: next to the singular end
          continue;                        // spacing underestimated: a longer step
        }
      }
      double tau = a < 1.0 && b > 1.0 ? 1.0 : 0.5 * (a + b);
      for (int it = 0; it < 60; ++it) {
        deflated(C, tau, g, dg);
        if (g > 0.0)
          a = tau;
        else
          b = tau;
        double next = tau - g / dg;
        if (!(next > a && next < b)) next = 0.5 * (a + b);
        const double change = std::abs(next - tau);
        tau = next;
        if (change <= 1e-15 * tau || b - a <= 1e-15 * b) break;
      }
      const double xNext = x + H * tau;
      gapBefore = gap;
      gap = std::abs(xNext - x);
      x = xNext;
      out.push_back(x);
      stepped = true;
    }
    if (!stepped) return -1;
  }
  return count;
}

// ---- Guesses, polish, assembly --------------------------------------------------------------

struct Guesses {
  std::vector<double> x;  // ascending
  std::vector<double> t;  // distance to the end where computed from it, else NaN
};

bool eigenvalueGuesses(const Core& c, Guesses& g) {
  const int n = c.n;
  g.t.assign(n, std::numeric_limits<double>::quiet_NaN());
  if (n == 1) {
    g.x.assign(1, monicA(c, 0));
    return true;
  }
  Eigen::VectorXd diag(n), sub(n - 1);
  for (int k = 0; k < n; ++k) diag[k] = monicA(c, k);
  for (int k = 1; k < n; ++k) sub[k - 1] = std::sqrt(monicB(c, k));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver;
  solver.computeFromTridiagonal(diag, sub, Eigen::EigenvaluesOnly);
  if (solver.info() != Eigen::Success) return false;
  g.x.assign(solver.eigenvalues().data(), solver.eigenvalues().data() + n);
  return true;
}

bool marchingGuesses(const Core& c, const Factor& upper, const Factor& lower, bool symmetric,
                     Guesses& g) {
  const int n = c.n;
  const int start = n / 2;  // x-index of the root the marching starts from
  const bool laguerre = c.kind == CoreKind::Laguerre;
  // Sturm bisection in the upper factor's t (Laguerre: t = x, Jacobi: t = 1 - x).
  double upperBound = 2.0;
  if (laguerre) {
    upperBound = 0.0;  // Gershgorin
    for (int k = 0; k < n; ++k)
      upperBound = std::max(upperBound, monicA(c, k) + (k > 0 ? std::sqrt(monicB(c, k)) : 0.0) +
                                            (k + 1 < n ? std::sqrt(monicB(c, k + 1)) : 0.0));
  }
  const int tIndex = laguerre ? start : n - 1 - start;
  const double t0 = bisectEigenvalue(upper, tIndex, upperBound);
  const double x0 = upper.sigma - upper.sign * t0;
  if (symmetric && n % 2 == 1 && std::abs(x0) > 1e-8) return false;

  const NormalForm form(c);
  g.x.assign(n, std::numeric_limits<double>::quiet_NaN());
  g.t.assign(n, std::numeric_limits<double>::quiet_NaN());
  g.x[start] = symmetric && n % 2 == 1 ? 0.0 : x0;
  if (laguerre || x0 >= 0.0) g.t[start] = t0;  // a distance to the end the node is polished from
  std::vector<double> roots, fromEnd;
  // Upward: roots start+1 .. n-1.
  const int up = n - 1 - start;
  const int upFound = march(form, g.x[start], +1, up, roots);
  if (upFound < 0) return false;
  for (int j = 0; j < upFound; ++j) g.x[start + 1 + j] = roots[j];
  if (upFound < up) {  // Jacobi only: the roots next to x = 1
    if (laguerre || !rootsFromTheEnd(upper, up - upFound, fromEnd)) return false;
    for (int j = 0; j < up - upFound; ++j) {
      g.t[n - 1 - j] = fromEnd[j];
      g.x[n - 1 - j] = 1.0 - fromEnd[j];
    }
  }
  if (symmetric) {
    for (int i = 0; i < start; ++i) g.x[i] = -g.x[n - 1 - i];
    return true;
  }
  // Downward: roots start-1 .. 0.
  roots.clear();
  const int downFound = march(form, g.x[start], -1, start, roots);
  if (downFound < 0) return false;
  for (int j = 0; j < downFound; ++j) g.x[start - 1 - j] = roots[j];
  if (downFound < start) {
    const Factor& end = laguerre ? upper : lower;
    if (!rootsFromTheEnd(end, start - downFound, fromEnd)) return false;
    for (int j = 0; j < start - downFound; ++j) {
      g.t[j] = fromEnd[j];
      g.x[j] = end.sigma - end.sign * fromEnd[j];
    }
  }
  return true;
}

// sum_{k<n} phihat_k(0)^2 of a symmetric family (a_k = 0): phihat_{k+1}(0) = -sqrt(b_k / b_{k+1})
// phihat_{k-1}(0), so only even k contribute, each a product of positive ratios.
double christoffelSumAtZero(const Core& c) {
  double term = 1.0, sum = 1.0;
  for (int k = 2; k < c.n; k += 2) {
    term *= monicB(c, k - 1) / monicB(c, k);
    sum += term;
  }
  return sum;
}

struct PolishNode {
  int i = 0;           // x-index
  int tIndex = 0;      // index among the factor's eigenvalues, ascending t
  double t = 0.0;      // iterate
  double scale = 0.0;  // local spacing (t units)
  double logW = 0.0;   // result: log of the weight
};

// Newton sweeps until every step is below kAcceptStep of the node's spacing; then the weight
// 1 / S(t + step) to first order, and the Sturm count certifies the root's index.
bool polish(const Core& c, const Factor& fac, std::vector<PolishNode>& nodes) {
  std::vector<std::size_t> active(nodes.size());
  for (std::size_t a = 0; a < nodes.size(); ++a) active[a] = a;
  std::vector<double> t;
  std::vector<SweepResult> results;
  for (int iter = 0; iter < kMaxPolishSweeps && !active.empty(); ++iter) {
    t.resize(active.size());
    for (std::size_t a = 0; a < active.size(); ++a) t[a] = nodes[active[a]].t;
    sweep(fac, t, results);
    std::vector<std::size_t> next;
    for (std::size_t a = 0; a < active.size(); ++a) {
      PolishNode& node = nodes[active[a]];
      const SweepResult& r = results[a];
      const double step = r.step;
      if (!std::isfinite(step) || !std::isfinite(r.logS)) return false;
      if (std::abs(step) <= kAcceptStep * node.scale) {
        // At t exactly a root (v_n = 0), the count may include it or not.
        const int expected = node.tIndex + (step < 0.0 ? 1 : 0);
        if (r.below != expected && !(r.atRoot && r.below == node.tIndex + 1)) return false;
        node.t += step;
        // log S(t + step) = log S(t) + step (log S)'(t + step) + O(step^2 / spacing^2).
        node.logW = -(r.logS + step * dLogChristoffel(c, fac, node.t));
      } else {
        const double bounded = std::clamp(step, -0.5 * node.scale, 0.5 * node.scale);
        node.t = node.t + bounded > 0.0 ? node.t + bounded : 0.5 * node.t;
        next.push_back(active[a]);
      }
    }
    active.swap(next);
  }
  return active.empty();
}

// Nodes (ascending) and log-weights of the core family; false where a guess did not converge
// to its root.
bool coreRule(const Core& c, bool useMarching, std::vector<double>& x, std::vector<double>& logW) {
  const int n = c.n;
  const bool laguerre = c.kind == CoreKind::Laguerre;
  const bool symmetric = !laguerre && c.A == c.B;
  const Factor upper = makeFactor(c, laguerre ? 0 : 1);
  const Factor lower = laguerre || symmetric ? Factor{} : makeFactor(c, -1);
  Guesses g;
  if (!(useMarching ? marchingGuesses(c, upper, lower, symmetric, g) : eigenvalueGuesses(c, g)))
    return false;
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(g.x[i]) || (i > 0 && !(g.x[i] > g.x[i - 1]))) return false;
  // A guess within rounding of the end (eigenvalues of J have absolute errors of a few ulps of
  // |J|: a node at t = 1e-17 can come back as x = 1 or beyond) does not say which side of the
  // root it is: those nodes are found from the end instead.
  const double nearEnd =
      64.0 * std::numeric_limits<double>::epsilon() * (laguerre ? 4.0 * n + c.A : 1.0);
  const auto fromEnd = [&](const Factor& fac, bool ascending) {
    int r = 0;
    for (int j = 0; j < n; ++j) {
      const int i = ascending ? j : n - 1 - j;
      const double t = std::isnan(g.t[i]) ? fac.sign * (fac.sigma - g.x[i]) : g.t[i];
      if (!(t < nearEnd)) break;
      ++r;
    }
    std::vector<double> roots;
    if (r == 0) return true;
    if (!rootsFromTheEnd(fac, r, roots)) return false;
    for (int j = 0; j < r; ++j) {
      const int i = ascending ? j : n - 1 - j;
      g.t[i] = roots[j];
      g.x[i] = fac.sigma - fac.sign * roots[j];
    }
    return true;
  };
  if (!fromEnd(upper, laguerre) || (!laguerre && !symmetric && !fromEnd(lower, true))) return false;
  for (int i = 1; i < n; ++i)
    if (!(g.x[i] > g.x[i - 1])) return false;

  // Symmetric: the half x > 0, mirrored below. The middle node of an odd rule, x = 0, is also
  // a root of every odd p_k (pivots exactly 0 at t = 1): its weight from the closed form
  // phihat_2j(0)^2 = prod_{i<=j} b_{2i-1} / b_{2i} instead.
  std::vector<PolishNode> toUpper, toLower;
  const int first = symmetric ? (n + 1) / 2 : 0;
  for (int i = first; i < n; ++i) {
    const bool onUpper = laguerre || symmetric || g.x[i] >= 0.0;
    const Factor& fac = onUpper ? upper : lower;
    PolishNode node;
    node.i = i;
    node.tIndex = laguerre ? i : (onUpper ? n - 1 - i : i);
    node.t = std::isnan(g.t[i]) ? fac.sign * (fac.sigma - g.x[i]) : g.t[i];
    double scale = std::numeric_limits<double>::infinity();
    if (i > 0) scale = std::min(scale, g.x[i] - g.x[i - 1]);
    if (i + 1 < n) scale = std::min(scale, g.x[i + 1] - g.x[i]);
    if (node.t > 0.0) scale = std::min(scale, node.t);
    if (!(node.t > 0.0)) node.t = 0.5 * scale;
    node.scale = scale;
    (onUpper ? toUpper : toLower).push_back(node);
  }
  if (!polish(c, upper, toUpper) || !polish(c, lower, toLower)) return false;

  x.assign(n, 0.0);
  logW.assign(n, 0.0);
  for (const auto* part : {&toUpper, &toLower}) {
    const Factor& fac = part == &toUpper ? upper : lower;
    for (const PolishNode& node : *part) {
      x[node.i] = fac.sigma - fac.sign * node.t;
      logW[node.i] = node.logW;
    }
  }
  if (symmetric) {
    if (n % 2 == 1) {
      x[n / 2] = 0.0;
      logW[n / 2] = -std::log(christoffelSumAtZero(c));
    }
    for (int i = 0; i < n / 2; ++i) {
      x[i] = -x[n - 1 - i];
      logW[i] = logW[n - 1 - i];
    }
  }
  for (int i = 1; i < n; ++i)
    if (!(x[i] > x[i - 1])) return false;
  return true;
}

bool coreRuleWithFallback(const Core& c, std::vector<double>& x, std::vector<double>& logW) {
  if (c.n >= kMarchingFrom && coreRule(c, true, x, logW)) return true;
  return coreRule(c, false, x, logW);
}

std::string shortest(double value) {  // the shortest text that reads back as value
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  return std::string(text, end);
}

[[noreturn]] void notComputable(const PolynomialFamily& family, int n, const std::string& why) {
  std::string name = family.name();
  if (family.kind() == FamilyKind::Laguerre) name += " (alpha " + shortest(family.alpha()) + ")";
  if (family.kind() == FamilyKind::Jacobi)
    name += " (alpha " + shortest(family.alpha()) + ", beta " + shortest(family.beta()) + ")";
  throw std::runtime_error("gaussQuadrature: the " + std::to_string(n) + "-point " + name +
                           " rule cannot be computed in double precision: " + why);
}

}  // namespace

QuadratureRule gaussQuadrature(const PolynomialFamily& family, int n) {
  if (n < 1)
    throw std::invalid_argument("gaussQuadrature: order " + std::to_string(n) +
                                " is out of range: must be >= 1");
  QuadratureRule rule;
  if (n == 1) {
    rule.nodes = Eigen::VectorXd::Constant(1, family.monicDiagonal(0));
    rule.weights = Eigen::VectorXd::Ones(1);
    return rule;
  }
  if (family.kind() == FamilyKind::Discretized) {
    // Golub-Welsch on the tabulated Jacobi matrix: nodes its eigenvalues, weights the squared
    // first components of its eigenvectors (the table is short: n <= maxDegree() + 1).
    if (n > family.maxDegree() + 1)
      throw std::invalid_argument("gaussQuadrature: order " + std::to_string(n) +
                                  " beyond the discretized family's table (at most " +
                                  std::to_string(family.maxDegree() + 1) + " points)");
    Eigen::VectorXd diag(n), sub(n - 1);
    for (int k = 0; k < n; ++k) diag[k] = family.monicDiagonal(k);
    for (int k = 1; k < n; ++k) sub[k - 1] = std::sqrt(family.monicOffDiagonalSquared(k));
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig;
    eig.computeFromTridiagonal(diag, sub, Eigen::ComputeEigenvectors);
    if (eig.info() != Eigen::Success) notComputable(family, n, "the eigen-solver did not converge");
    rule.nodes = eig.eigenvalues();
    // Christoffel numbers 1 / sum_k q_k(x)^2 of the orthonormal polynomials at each node: each
    // weight to its own relative accuracy (the squared eigenvector components carry the
    // solver's absolute error, which a tail weight amplified into E[x^19] by 1e-11).
    rule.weights.resize(n);
    for (int i = 0; i < n; ++i) {
      const double x = rule.nodes[i];
      double previous = 0.0, current = 1.0, sum = 1.0;
      for (int k = 0; k + 1 < n; ++k) {
        const double next =
            ((x - diag[k]) * current - (k > 0 ? sub[k - 1] : 0.0) * previous) / sub[k];
        previous = current;
        current = next;
        sum += current * current;
      }
      rule.weights[i] = 1.0 / sum;
    }
    rule.weights /= rule.weights.sum();
    if (!rule.nodes.allFinite() || !rule.weights.allFinite())
      notComputable(family, n, "a node or weight is not finite");
    return rule;
  }

  std::vector<double> x, logW;  // ascending nodes and log-weights of the whole rule
  const auto compute = [&](const Core& c, std::vector<double>& cx, std::vector<double>& cw) {
    if (!coreRuleWithFallback(c, cx, cw))
      notComputable(family, n, "a node did not converge (Newton on the recurrence)");
  };
  switch (family.kind()) {
    case FamilyKind::Discretized:
      break;  // returned above
    case FamilyKind::Hermite: {
      // x = +-sqrt(2 t), t the nodes of the m-point Laguerre rule of alpha = -1/2 (n = 2m) or
      // +1/2 (n = 2m + 1). Even g(x) = h(x^2 / 2): E[g] = E_Gamma(1/2)[h], so w(+-x) = W / 2;
      // for odd n, h(t) = h(0) + t k(t) and E_Gamma(1/2)[t k] = E_Gamma(3/2)[k] / 2 give
      // w(+-x) = W / (4 t) and the node 0, whose weight is its Christoffel number.
      const int m = n / 2;
      const bool odd = n % 2 == 1;
      Core c{CoreKind::Laguerre, odd ? 1.5 : 0.5, 1.0, m};
      std::vector<double> t, logWt;
      compute(c, t, logWt);
      x.assign(n, 0.0);
      logW.assign(n, 0.0);
      for (int j = 0; j < m; ++j) {
        const double node = std::sqrt(2.0 * t[j]);
        const double lw = odd ? logWt[j] - std::log(4.0 * t[j]) : logWt[j] - std::numbers::ln2;
        x[n - m + j] = node;
        x[m - 1 - j] = -node;
        logW[n - m + j] = lw;
        logW[m - 1 - j] = lw;
      }
      if (odd) {  // 1 / sum_{k<n} phihat_k(0)^2, phihat_2j(0)^2 = (2j-1)!! / (2j)!!
        double term = 1.0, sum = 1.0;
        for (int j = 1; 2 * j < n; ++j) {
          term *= (2.0 * j - 1.0) / (2.0 * j);
          sum += term;
        }
        logW[m] = -std::log(sum);
      }
      break;
    }
    case FamilyKind::Legendre:
      compute({CoreKind::Jacobi, 1.0, 1.0, n}, x, logW);
      break;
    case FamilyKind::Laguerre:
      compute({CoreKind::Laguerre, 1.0 + family.alpha(), 1.0, n}, x, logW);
      break;
    case FamilyKind::Jacobi:
      compute({CoreKind::Jacobi, 1.0 + family.alpha(), 1.0 + family.beta(), n}, x, logW);
      break;
  }

  // The Christoffel weights sum to 1; their computed sum is 1 within a few ulps per node (a
  // larger deviation would mean a missing or repeated node). Weights whose value is below the
  // smallest normal double (the far tails of the Hermite and Laguerre rules) are returned as 0.
  const double largest = *std::max_element(logW.begin(), logW.end());
  double sum = 0.0;
  for (double lw : logW) sum += std::exp(lw - largest);
  const double logSum = largest + std::log(sum);
  if (!std::isfinite(logSum) || std::abs(logSum) > 1e-10)
    notComputable(family, n, "the weights sum to exp(" + std::to_string(logSum) + ")");
  const double logSmallest = std::log(std::numeric_limits<double>::min());
  rule.nodes.resize(n);
  rule.weights.resize(n);
  for (int i = 0; i < n; ++i) {
    const double lw = logW[i] - logSum;
    rule.nodes[i] = x[i];
    rule.weights[i] = lw < logSmallest ? 0.0 : std::exp(lw);
  }
  // Remove the rounding drift so that E[1] = 1 to the last bit: a compensated (Neumaier) sum,
  // whose error does not grow with n as a plain one does (2e-15 at n = 2000).
  double total = 0.0, compensation = 0.0;
  for (double w : rule.weights) {
    const double next = total + w;
    compensation += std::abs(total) >= std::abs(w) ? (total - next) + w : (w - next) + total;
    total = next;
  }
  rule.weights /= total + compensation;
  if (!rule.nodes.allFinite() || !rule.weights.allFinite())
    notComputable(family, n, "a node or weight is not finite");
  return rule;
}

}  // namespace gpcddp::uq
