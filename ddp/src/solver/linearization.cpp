// The derivatives of the merit along the nominal trajectory (dynamics, cost, and the PHR penalty
// of the constraints) and the first-order stationarity measure built from them.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>

#include "gpcddp/ddp/phr_penalty.hpp"
#include "solver_workspace.hpp"

namespace gpcddp::ddp {
namespace {

// A sum is finite only if every entry is (a sum that overflows is reported too): one vectorized
// pass instead of allFinite's per-entry tests.
template <class M>
bool finite(const M& m) {
  return std::isfinite(m.sum());
}

}  // namespace

bool ConstrainedDdpSolver::linearize(bool withDynamics) {
  using Clock = std::chrono::steady_clock;
  Workspace& w = *ws_;
  const OptimalControlProblem& p = problem_;
  const int N = w.horizon, n = w.n, m = w.m;
  const bool hessians = options_.useConstraintHessians;
  const auto t0 = Clock::now();
  ++result_.timing.derivativeEvaluations;

  auto atKnot = [&](int k) {
    CostData& d = *w.derivatives[k];
    if (k < N) {
      if (withDynamics) p.dynamics->calcDiff(*w.dynamics[k], w.X.col(k), w.U.col(k));
      p.cost->calcDiff(d, k, w.X.col(k), w.U.col(k));
    } else {
      p.cost->calcDiffTerminal(d, w.X.col(N));
    }
    if (withDynamics)
      std::fill(w.constraintDerivativesCurrent[k].begin(), w.constraintDerivativesCurrent[k].end(),
                0);
    for (std::size_t c = 0; c < w.constraints.size(); ++c) {
      const int ci = static_cast<int>(c);
      const Constraint& con = *w.constraints[c];
      if (!w.activeAt(ci, k)) continue;
      // Rows where the PHR penalty is flat (g below -lambda / mu) contribute nothing: skip the
      // constraint's derivatives when all of its rows at this knot are such.
      bool anyActive = false;
      for (int i = w.offsets[c]; i < w.offsets[c] + con.count() && !anyActive; ++i)
        anyActive = PhrPenalty::curvature(w.lambda(i, k), w.mu(i, k), w.G(i, k)) != 0.0;
      if (!anyActive) continue;
      ConstraintData& cd = *w.constraintData[k][c];
      // After a multiplier update the nominal is the same: derivatives already evaluated along
      // it are still valid (only the penalty weights below change).
      char& current = w.constraintDerivativesCurrent[k][c];
      if (!current) {
        con.calcDiff(cd, k, w.X.col(k), w.controlFor(ci, k, w.U));
        current = 1;
      }
      const bool withControl = k < N && con.dependsOnControl();
      for (int row = 0; row < con.count(); ++row) {
        const int i = w.offsets[c] + row;
        const double g = w.G(i, k), lam = w.lambda(i, k), mu = w.mu(i, k);
        const double pg = PhrPenalty::gradient(lam, mu, g), pgg = PhrPenalty::curvature(lam, mu, g);
        if (pgg == 0.0) continue;  // flat: gradient 0 too
        const double hw = hessians ? pg : 0.0;
        // d^2 P = pgg g' g'^T + pg g'' (Gauss–Newton in the first term, exact in the second);
        // explicit loops: Eigen would evaluate the scaled outer products into temporaries.
        d.lx.noalias() += pg * cd.gx.row(row).transpose();
        for (int b = 0; b < n; ++b) {
          const double gb = pgg * cd.gx(row, b);
          for (int a = 0; a < n; ++a) d.lxx(a, b) += gb * cd.gx(row, a);
        }
        if (hw != 0.0) d.lxx += hw * cd.gxx[row];
        if (withControl) {
          d.lu.noalias() += pg * cd.gu.row(row).transpose();
          for (int b = 0; b < m; ++b) {
            const double gb = pgg * cd.gu(row, b);
            for (int a = 0; a < m; ++a) d.luu(a, b) += gb * cd.gu(row, a);
          }
          for (int b = 0; b < n; ++b) {
            const double gb = pgg * cd.gx(row, b);
            for (int a = 0; a < m; ++a) d.lux(a, b) += gb * cd.gu(row, a);
          }
          if (hw != 0.0) {
            d.luu += hw * cd.guu[row];
            d.lux += hw * cd.gux[row];
          }
        }
      }
    }
  };
  if (options_.parallelDerivatives) {
    tbb::parallel_for(tbb::blocked_range<int>(0, N + 1), [&](const tbb::blocked_range<int>& r) {
      for (int k = r.begin(); k != r.end(); ++k) atKnot(k);
    });
  } else {
    for (int k = 0; k <= N; ++k) atKnot(k);
  }
  result_.timing.derivatives += std::chrono::duration<double>(Clock::now() - t0).count();

  for (int k = 0; k <= N; ++k) {
    const CostData& d = *w.derivatives[k];
    if (!finite(d.lx) || !finite(d.lxx) || !finite(d.lu) || !finite(d.luu) || !finite(d.lux))
      return false;
    if (k < N && (!finite(w.dynamics[k]->fx) || !finite(w.dynamics[k]->fu))) return false;
  }
  return true;
}

double ConstrainedDdpSolver::stationarity() {
  // The gradient of the merit with respect to the controls by the adjoint recursion along the
  // nominal: p_N = dL/dx_N, p_k = l_x + f_x^T p_{k+1}, dL/du_k = l_u + f_u^T p_{k+1} (l the
  // augmented running cost). Components that push against an active bound are projected out.
  Workspace& w = *ws_;
  const OptimalControlProblem& p = problem_;
  const int N = w.horizon;
  w.costate = w.derivatives[N]->lx;
  double worst = 0.0;
  for (int k = N - 1; k >= 0; --k) {
    const CostData& d = *w.derivatives[k];
    const DynamicsData& f = *w.dynamics[k];
    w.gradientU = d.lu;
    w.gradientU.noalias() += f.fu.transpose() * w.costate;
    for (int i = 0; i < w.m; ++i) {
      const double g = w.gradientU[i], u = w.U(i, k);
      const bool blocked =
          (u <= p.controlLower[i] && g > 0.0) || (u >= p.controlUpper[i] && g < 0.0);
      if (!blocked) worst = std::max(worst, std::abs(g));
    }
    w.costateNext = d.lx;
    w.costateNext.noalias() += f.fx.transpose() * w.costate;
    w.costate.swap(w.costateNext);
  }
  return worst;
}

}  // namespace gpcddp::ddp
