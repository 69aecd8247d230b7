#pragma once
// Genz-Keister rules: the nested sequence of interpolatory rules for the standard normal density
// (Genz and Keister 1996), of 1, 3, 9, 19 and 35 points, exact to degrees 1, 5, 15, 29 and 51.
// Each rule keeps every node of the one before and adds the Kronrod-Patterson extension: the
// roots of the polynomial q of degree k (k = 2, 6, 10, 16) with E[w(x) q(x) x^j] = 0 for j < k,
// w the previous nodes' polynomial (Patterson 1968). Hermite germs of a sparse grid share their
// nodes across levels through them, as Clenshaw-Curtis rules do for Legendre germs.
//
// Computed once per process, in 100-digit arithmetic (Boost.Multiprecision) from the normal's
// moments (2j - 1)!!, then rounded (about 50 ms at first use). The 19-point rule has one
// negative weight pair (-0.0063 at +-2.861); the others' are positive. The outermost nodes:
// +-4.18 (9 points), +-6.36 (19), +-9.02 (35), whose weights are 9e-5, 9e-10 and 1e-18.

#include "gpcddp/uq/gauss_quadrature.hpp"

namespace gpcddp::uq {

/// The number of Genz-Keister rules: rule i (0-based) has genzKeisterPoints(i) points.
inline constexpr int kGenzKeisterRules = 5;
/// Points of rule i: 1, 3, 9, 19, 35. Throws std::invalid_argument outside 0..4.
int genzKeisterPoints(int i);
/// Polynomial degree rule i integrates exactly: 1, 5, 15, 29, 51.
int genzKeisterDegree(int i);
/// Rule i for the standard normal density (the Hermite family's variable): nodes ascending,
/// weights summing to 1 (rule 3 has a negative pair). Every node of rule i - 1 is a node of rule
/// i with the same bits. Throws std::invalid_argument outside 0..4.
const QuadratureRule& genzKeister(int i);

}  // namespace gpcddp::uq
