// Prints E[exp(xi)] for xi ~ N(0,1) by a 20-point Gauss-Hermite rule; exact value e^{1/2}.
#include <cmath>
#include <cstdio>
#include <gpcddp/uq/gauss_quadrature.hpp>

int main() {
  const auto rule = gpcddp::uq::gaussQuadrature(gpcddp::uq::PolynomialFamily::hermite(), 20);
  const double value = rule.weights.dot(rule.nodes.array().exp().matrix());
  std::printf("%.15f\n", value);
  return std::abs(value - std::exp(0.5)) < 1e-12 ? 0 : 1;
}
