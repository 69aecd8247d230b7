#pragma once
// Nested interpolatory rules: each rule keeps every node of the one before and adds the
// Kronrod-Patterson extension, the k roots of the polynomial q with E[w(x) q(x) x^j] = 0 for
// j < k, w the previous nodes' polynomial (Patterson 1968). A sparse grid over such rules shares
// its nodes across levels.
//
// Genz-Keister (Genz and Keister 1996), for the standard normal density (Hermite germs): 1, 3, 9,
// 19, 35 points, exact to degrees 1, 5, 15, 29, 51. The 19-point rule has one negative weight
// pair (-0.0063 at +-2.861); the others' are positive. Outermost nodes +-4.18 (9 points), +-6.36
// (19), +-9.02 (35), with weights 9e-5, 9e-10, 1e-18.
//
// Gauss-Patterson (Patterson 1968), for the uniform density on [-1, 1] (Legendre germs): 1, 3, 7,
// 15, 31 points, exact to degrees 1, 5, 11, 23, 47; weights positive, nodes inside (-1, 1).
//
// Both computed once per process, at first use, in 150-digit arithmetic (Boost.Multiprecision)
// from the densities' moments ((2j - 1)!! and 1 / (2j + 1)), then rounded to double: about
// 0.1 s for both sequences.

#include "gpcddp/uq/gauss_quadrature.hpp"

namespace gpcddp::uq {

/// The number of rules of each nested sequence: rule i is 0-based.
inline constexpr int kNestedRules = 5;

/// Points of Genz-Keister rule i: 1, 3, 9, 19, 35. Throws std::invalid_argument outside 0..4.
int genzKeisterPoints(int i);
/// Polynomial degree Genz-Keister rule i integrates exactly: 1, 5, 15, 29, 51.
int genzKeisterDegree(int i);
/// Genz-Keister rule i for the standard normal density (the Hermite family's variable): nodes
/// ascending, weights summing to 1. Every node of rule i - 1 is a node of rule i with the same
/// bits. Throws std::invalid_argument outside 0..4.
const QuadratureRule& genzKeister(int i);

/// Points of Gauss-Patterson rule i: 1, 3, 7, 15, 31. Throws std::invalid_argument outside 0..4.
int gaussPattersonPoints(int i);
/// Polynomial degree Gauss-Patterson rule i integrates exactly: 1, 5, 11, 23, 47.
int gaussPattersonDegree(int i);
/// Gauss-Patterson rule i for the uniform density on [-1, 1] (the Legendre family's variable):
/// nodes ascending, positive weights summing to 1, nested as above. Throws std::invalid_argument
/// outside 0..4.
const QuadratureRule& gaussPatterson(int i);

}  // namespace gpcddp::uq
