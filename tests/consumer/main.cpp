// Prints E[exp(xi)] for xi ~ N(0,1) by a 20-point Gauss-Hermite rule; exact value e^{1/2}.
#include <cmath>
#include <cstdio>
#include <gpcddp/uq/gauss_quadrature.hpp>

// The package's Eigen layout, whatever -march this consumer is compiled for.
static_assert(EIGEN_MAX_STATIC_ALIGN_BYTES == 32 && EIGEN_MAX_ALIGN_BYTES == 32,
              "gpcddp exports its Eigen alignment");

int main() {
  const auto rule = gpcddp::uq::gaussQuadrature(gpcddp::uq::PolynomialFamily::hermite(), 20);
  const double value = rule.weights.dot(rule.nodes.array().exp().matrix());
  std::printf("%.15f\n", value);
  return std::abs(value - std::exp(0.5)) < 1e-12 ? 0 : 1;
}
