// The outer loop's update of the augmented Lagrangian (PHR, Birgin & Martinez 2014, Alg. 4.1):
// lambda <- max(0, lambda + mu g) on every row; mu raised only on the rows whose violation did
// not shrink enough since the last update, so that well-behaved rows keep a moderate penalty.
#include "gpcddp/ddp/phr_penalty.hpp"
#include "solver_workspace.hpp"

namespace gpcddp::ddp {

bool ConstrainedDdpSolver::updateMultipliers(int outer) {
  Workspace& w = *ws_;
  const SolverOptions& o = options_;
  bool anyViolated = false, allMaxed = true;
  for (std::size_t c = 0; c < w.constraints.size(); ++c)
    for (int k = 0; k <= w.horizon; ++k) {
      if (!w.activeAt(static_cast<int>(c), k)) continue;
      for (int i = w.offsets[c]; i < w.offsets[c] + w.constraints[c]->count(); ++i) {
        const double g = w.G(i, k);
        w.lambda(i, k) = PhrPenalty::gradient(w.lambda(i, k), w.mu(i, k), g);
        if (g > o.constraintTolerance) {
          anyViolated = true;
          if (outer == 0 || g > o.violationDecrease * w.previousG(i, k))
            w.mu(i, k) = std::min(o.penaltyMax, w.mu(i, k) * o.penaltyScale);
          if (w.mu(i, k) < o.penaltyMax) allMaxed = false;
        }
      }
    }
  w.previousG = w.G;
  return !(anyViolated && allMaxed);
}

}  // namespace gpcddp::ddp
