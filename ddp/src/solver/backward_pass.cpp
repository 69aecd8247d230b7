// The backward pass of control-limited DDP (Tassa, Mansard & Todorov 2014): the Gauss–Newton
// expansion of Q at every knot, the box QP for the feedforward, the feedback gain on the free
// subspace, and the value function's update (Tassa 2012 form, valid for any gains).
#include <limits>

#include "solver_workspace.hpp"

namespace gpcddp::ddp {
namespace {

// V = Q + S + S^T from the lower triangle of Q (the backward pass forms only that half of the
// symmetric f_x^T V_xx f_x), exactly symmetric: one pass instead of a copy, two sums and a mirror.
void symmetricUpdate(const MatrixXd& Q, const MatrixXd& S, MatrixXd& V) {
  for (Eigen::Index j = 0; j < Q.cols(); ++j)
    for (Eigen::Index i = j; i < Q.rows(); ++i) V(i, j) = V(j, i) = Q(i, j) + S(i, j) + S(j, i);
}

}  // namespace

bool ConstrainedDdpSolver::backwardPass(bool secondOrder) {
  using Clock = std::chrono::steady_clock;
  Workspace& w = *ws_;
  const OptimalControlProblem& p = problem_;
  const int N = w.horizon;
  const auto t0 = Clock::now();
  ++result_.timing.backwardPasses;
  w.expected1 = w.expected2 = 0.0;
  w.Vx = w.derivatives[N]->lx;
  w.Vxx = w.derivatives[N]->lxx;
  bool ok = true;
  for (int k = N - 1; k >= 0 && ok; --k) {
    const CostData& d = *w.derivatives[k];
    const DynamicsData& f = *w.dynamics[k];
    const JacobianBlocks& blocks = f.fxBlocks;
    // Q expansion: Q_x = l_x + f_x^T V_x, Q_xx = l_xx + f_x^T V_xx f_x, ... (V_xx symmetric).
    w.Qx = d.lx;
    w.Qx.noalias() += f.fx.transpose() * w.Vx;
    w.Qu = d.lu;
    w.Qu.noalias() += f.fu.transpose() * w.Vx;
    blocks.multiplyRight(w.Vxx, f.fx, w.VxxFx);  // skips zero blocks of fx, scales c I ones
    w.VxxFu.noalias() = w.Vxx * f.fu;
    // Q_xx's lower block triangle only (f_x^T V_xx f_x = (V_xx f_x)^T f_x): V_xx below is formed
    // from it and mirrored.
    w.VxxFxT = w.VxxFx.transpose();
    w.Qxx = d.lxx;
    blocks.addProductLower(w.VxxFxT, f.fx, w.Qxx);
    w.Quu = d.luu;
    w.Quu.noalias() += f.fu.transpose() * w.VxxFu;
    w.Qux = d.lux;
    w.Qux.noalias() += f.fu.transpose() * w.VxxFx;
    if (secondOrder) {
      // Full DDP: the dynamics' curvature weighted by V_x of knot k + 1.
      p.dynamics->calcHessianProduct(*w.dynamics[k], w.X.col(k), w.U.col(k), w.Vx, w.Hxx, w.Hux,
                                     w.Huu);
      w.Qxx += w.Hxx;
      w.Qux += w.Hux;
      w.Quu += w.Huu;
    }
    w.QuuReg = w.Quu;
    w.QuuReg.diagonal().array() += w.regularization;

    // Feedforward: the box QP on the control's deviation, warm-started from the last one.
    w.lowerDu = p.controlLower - w.U.col(k);
    w.upperDu = p.controlUpper - w.U.col(k);
    if (w.tangentCone)  // only the bounds a control sits on hold, and only from it outwards
      for (int i = 0; i < w.m; ++i) {
        w.lowerDu[i] = w.lowerDu[i] >= 0.0 ? 0.0 : -std::numeric_limits<double>::infinity();
        w.upperDu[i] = w.upperDu[i] <= 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
      }
    w.du = w.feedforward.col(k);
    const BoxQpResult qp = w.qp.solve(w.QuuReg, w.Qu, w.lowerDu, w.upperDu, w.du);
    if (qp.status == BoxQpResult::Status::HessianNotPositiveDefinite || !w.du.allFinite()) {
      ok = false;
      break;
    }
    w.feedforward.col(k) = w.du;
    // Feedback on the free controls only (zero rows where clamped).
    MatrixXd& K = w.gains[k];
    K = -w.Qux;
    w.qp.solveFree(K);

    w.expected1 += w.du.dot(w.Qu);
    w.u.noalias() = w.Quu * w.du;  // not inside dot(), where Eigen would allocate it
    w.expected2 += 0.5 * w.du.dot(w.u);
    // V_x = Q_x + K^T (Q_u + Q_uu k) + Q_ux^T k.
    w.u += w.Qu;
    w.Vx = w.Qx;
    w.Vx.noalias() += K.transpose() * w.u;
    w.Vx.noalias() += w.Qux.transpose() * w.du;
    // V_xx = Q_xx + K^T Q_uu K + K^T Q_ux + Q_ux^T K = Q_xx + S + S^T, S = K^T (Q_uu K / 2 + Q_ux).
    w.coupling = w.Qux;
    w.coupling.noalias() += 0.5 * w.Quu * K;
    w.KtCoupling.noalias() = K.transpose() * w.coupling;
    symmetricUpdate(w.Qxx, w.KtCoupling, w.Vxx);
  }
  result_.timing.backwardPass += std::chrono::duration<double>(Clock::now() - t0).count();
  return ok;
}

}  // namespace gpcddp::ddp
