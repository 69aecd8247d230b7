#include "gpcddp/ddp/phr_penalty.hpp"

#include <algorithm>

namespace gpcddp::ddp {

double PhrPenalty::value(double lambda, double mu, double g) {
  const double s = std::max(0.0, lambda + mu * g);
  return (s * s - lambda * lambda) / (2.0 * mu);
}

double PhrPenalty::gradient(double lambda, double mu, double g) {
  return std::max(0.0, lambda + mu * g);
}

double PhrPenalty::curvature(double lambda, double mu, double g) {
  return lambda + mu * g > 0.0 ? mu : 0.0;
}

}  // namespace gpcddp::ddp
