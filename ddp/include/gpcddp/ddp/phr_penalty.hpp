#pragma once
// The Powell–Hestenes–Rockafellar penalty of one inequality row g <= 0 with multiplier lambda >= 0
// and penalty mu > 0 (Birgin & Martinez 2014):
//   P(lambda, mu, g) = (max(0, lambda + mu g)^2 - lambda^2) / (2 mu).
// It is once continuously differentiable in g; its gradient max(0, lambda + mu g) is the
// first-order multiplier estimate that the outer loop takes as the next lambda.

namespace gpcddp::ddp {

struct PhrPenalty {
  static double value(double lambda, double mu, double g);
  static double gradient(double lambda, double mu, double g);   ///< dP/dg = max(0, lambda + mu g)
  static double curvature(double lambda, double mu, double g);  ///< d2P/dg2 = mu or 0
};

}  // namespace gpcddp::ddp
