#include "gpcddp/ddp/constrained_ddp_solver.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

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

struct ConstrainedDdpSolver::Workspace {
  Workspace(const OptimalControlProblem& p)
      : n(p.stateSize()), m(p.controlSize()), horizon(p.horizon), rows(p.constraintRows()), qp(m) {
    for (int k = 0; k < horizon; ++k) dynamics.push_back(p.dynamics->createData());
    for (int k = 0; k <= horizon; ++k) {
      derivatives.emplace_back(n, m);
      constraintDerivatives.emplace_back();
      for (const auto& c : p.constraints)
        constraintDerivatives.back().emplace_back(c->count(), n, m);
      constraintDerivativesCurrent.emplace_back(p.constraints.size(), 0);
    }
    int offset = 0;
    for (const auto& c : p.constraints) {
      offsets.push_back(offset);
      offset += c->count();
    }
    X = MatrixXd::Zero(n, horizon + 1);
    Xtrial = X;
    U = MatrixXd::Zero(m, horizon);
    Utrial = U;
    G = MatrixXd::Zero(rows, horizon + 1);
    Gtrial = G;
    lambda = MatrixXd::Zero(rows, horizon + 1);
    mu = MatrixXd::Constant(rows, horizon + 1, 1.0);
    gains.assign(horizon, MatrixXd::Zero(m, n));
    feedforward = MatrixXd::Zero(m, horizon);
    Vx = VectorXd::Zero(n);
    Vxx = MatrixXd::Zero(n, n);
    Qx = VectorXd::Zero(n);
    Qu = VectorXd::Zero(m);
    Qxx = MatrixXd::Zero(n, n);
    Quu = MatrixXd::Zero(m, m);
    QuuReg = Quu;
    Qux = MatrixXd::Zero(m, n);
    VxxFx = MatrixXd::Zero(n, n);
    VxxFu = MatrixXd::Zero(n, m);
    KtCoupling = MatrixXd::Zero(n, n);
    coupling = MatrixXd::Zero(m, n);
    deviation = VectorXd::Zero(n);
    tmpM = VectorXd::Zero(m);
    du = VectorXd::Zero(m);
    lowerDu = VectorXd::Zero(m);
    upperDu = VectorXd::Zero(m);
    u = VectorXd::Zero(m);
    zeroControl = VectorXd::Zero(m);
    previousG = MatrixXd::Zero(rows, horizon + 1);
  }

  int n, m, horizon, rows;
  std::vector<std::unique_ptr<DynamicsData>> dynamics;                    // knots 0..N-1
  std::vector<CostDerivatives> derivatives;                               // augmented, knots 0..N
  std::vector<std::vector<ConstraintDerivatives>> constraintDerivatives;  // [knot][constraint]
  std::vector<std::vector<char>> constraintDerivativesCurrent;  // evaluated along the nominal
  std::vector<int> offsets;
  MatrixXd X, Xtrial, U, Utrial, G, Gtrial, lambda, mu;
  std::vector<MatrixXd> gains;
  MatrixXd feedforward;
  VectorXd Vx, Qx, Qu, tmpM, du, lowerDu, upperDu, u, zeroControl;
  VectorXd deviation;  // x_trial - x_nominal at a knot of a rollout
  MatrixXd previousG;  // constraint values at the previous outer iteration
  MatrixXd Vxx, Qxx, Quu, QuuReg, Qux, VxxFx, VxxFu, KtCoupling, coupling;
  BoxQpSolver qp;
  double regularization = 0.0, regularizationStep = 1.0;
  double expected1 = 0.0, expected2 = 0.0;  // expected reduction terms of the backward pass
  bool warmMultipliers = false;
};

ConstrainedDdpSolver::ConstrainedDdpSolver(OptimalControlProblem problem, SolverOptions options)
    : problem_(std::move(problem)), options_(options) {
  problem_.validate();
  ws_ = std::make_unique<Workspace>(problem_);
  const int n = ws_->n, m = ws_->m, N = ws_->horizon, rows = ws_->rows;
  result_.states = MatrixXd::Zero(n, N + 1);
  result_.controls = MatrixXd::Zero(m, N);
  result_.gains.assign(N, MatrixXd::Zero(m, n));
  result_.feedforward = MatrixXd::Zero(m, N);
  result_.multipliers = MatrixXd::Zero(rows, N + 1);
  result_.penalties = MatrixXd::Zero(rows, N + 1);
  result_.costHistory.reserve(options_.maxIterations + 2);
}

ConstrainedDdpSolver::~ConstrainedDdpSolver() = default;

void ConstrainedDdpSolver::warmStartMultipliers(const ConstMatrixRef& multipliers,
                                                const ConstMatrixRef& penalties) {
  if (multipliers.rows() != ws_->rows || multipliers.cols() != ws_->horizon + 1 ||
      penalties.rows() != ws_->rows || penalties.cols() != ws_->horizon + 1)
    throw std::invalid_argument("warmStartMultipliers: expected rows x (N+1) matrices");
  ws_->lambda = multipliers.cwiseMax(0.0);
  ws_->mu = penalties.cwiseMax(std::numeric_limits<double>::min());
  ws_->warmMultipliers = true;
}

namespace {

bool activeAt(const Constraint& c, int k, int horizon) {
  return c.dependsOnControl() ? k < horizon : k >= 1;
}

// A = (A + A^T) / 2 in place (rounding makes the value-function update slightly asymmetric).
void symmetrize(MatrixXd& a) {
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = 0; i < j; ++i) a(i, j) = a(j, i) = 0.5 * (a(i, j) + a(j, i));
}

struct MeritValue {
  double cost = 0.0;
  double penalty = 0.0;
  double total() const { return cost + penalty; }
};

}  // namespace

const SolverResult& ConstrainedDdpSolver::solve(const ConstVectorRef& x0,
                                                const ConstMatrixRef& initialControls) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  Workspace& w = *ws_;
  const OptimalControlProblem& p = problem_;
  const SolverOptions& o = options_;
  const int N = w.horizon, n = w.n, m = w.m;
  if (x0.size() != n) throw std::invalid_argument("solve: x0 has the wrong size");
  if (initialControls.rows() != m || initialControls.cols() != N)
    throw std::invalid_argument("solve: initial controls must be m x N");

  SolverResult& r = result_;
  r.costHistory.clear();
  r.iterations = 0;
  r.outerIterations = 0;
  r.timing = SolverTiming{};
  if (!w.warmMultipliers) {
    w.lambda.setZero();
    w.mu.setConstant(o.penaltyInit);
  }
  w.warmMultipliers = false;
  w.regularization = o.regularizationInit;
  w.regularizationStep = 1.0;
  w.feedforward.setZero();

  // --- building blocks -------------------------------------------------------------------
  auto constraintsAt = [&](int k, const ConstVectorRef& x, const ConstVectorRef& u, MatrixXd& Gm) {
    for (std::size_t c = 0; c < p.constraints.size(); ++c) {
      const Constraint& con = *p.constraints[c];
      auto block = Gm.col(k).segment(w.offsets[c], con.count());
      if (activeAt(con, k, N))
        con.evaluate(k, x, con.dependsOnControl() ? u : ConstVectorRef(w.zeroControl), block);
      else
        block.setZero();
    }
  };
  auto penaltyAt = [&](int k, const MatrixXd& Gm) {
    double sum = 0.0;
    for (std::size_t c = 0; c < p.constraints.size(); ++c) {
      if (!activeAt(*p.constraints[c], k, N)) continue;
      for (int i = w.offsets[c]; i < w.offsets[c] + p.constraints[c]->count(); ++i)
        sum += PhrPenalty::value(w.lambda(i, k), w.mu(i, k), Gm(i, k));
    }
    return sum;
  };
  // Merit of a trajectory already stored in (Xm, Um), constraint values into Gm.
  auto evaluateMerit = [&](const MatrixXd& Xm, const MatrixXd& Um, MatrixXd& Gm) {
    MeritValue v;
    for (int k = 0; k <= N; ++k) {
      if (k < N) {
        v.cost += p.cost->running(k, Xm.col(k), Um.col(k));
        constraintsAt(k, Xm.col(k), Um.col(k), Gm);
      } else {
        v.cost += p.cost->terminal(Xm.col(N));
        constraintsAt(k, Xm.col(N), w.zeroControl, Gm);
      }
      v.penalty += penaltyAt(k, Gm);
    }
    return v;
  };
  auto maxViolation = [&](const MatrixXd& Gm) {
    double v = 0.0;
    for (std::size_t c = 0; c < p.constraints.size(); ++c)
      for (int k = 0; k <= N; ++k) {
        if (!activeAt(*p.constraints[c], k, N)) continue;
        for (int i = w.offsets[c]; i < w.offsets[c] + p.constraints[c]->count(); ++i)
          v = std::max(v, Gm(i, k));
      }
    return v;
  };
  // Derivatives of dynamics, cost and penalty at knot k of the nominal trajectory.
  // withDynamics false: the nominal is unchanged (multiplier update), keep the dynamics Jacobians.
  auto derivativesAt = [&](int k, bool withDynamics) {
    CostDerivatives& d = w.derivatives[k];
    if (k < N) {
      if (withDynamics) p.dynamics->calcDiff(*w.dynamics[k], w.X.col(k), w.U.col(k));
      p.cost->runningDerivatives(k, w.X.col(k), w.U.col(k), d);
    } else {
      p.cost->terminalDerivatives(w.X.col(N), d);
    }
    if (withDynamics)
      std::fill(w.constraintDerivativesCurrent[k].begin(), w.constraintDerivativesCurrent[k].end(),
                0);
    for (std::size_t c = 0; c < p.constraints.size(); ++c) {
      const Constraint& con = *p.constraints[c];
      if (!activeAt(con, k, N)) continue;
      // Rows where the PHR penalty is flat (inactive, zero multiplier) contribute nothing:
      // skip the constraint's derivatives when all of its rows at this knot are such.
      bool anyActive = false;
      for (int row = 0; row < con.count() && !anyActive; ++row) {
        const int i = w.offsets[c] + row;
        anyActive = PhrPenalty::gradient(w.lambda(i, k), w.mu(i, k), w.G(i, k)) != 0.0 ||
                    PhrPenalty::curvature(w.lambda(i, k), w.mu(i, k), w.G(i, k)) != 0.0;
      }
      if (!anyActive) continue;
      ConstraintDerivatives& cd = w.constraintDerivatives[k][c];
      // After a multiplier update the nominal is the same: derivatives already evaluated along
      // it are still valid (only the penalty weights below change).
      char& current = w.constraintDerivativesCurrent[k][c];
      if (!current) {
        con.derivatives(
            k, w.X.col(k),
            con.dependsOnControl() ? ConstVectorRef(w.U.col(k)) : ConstVectorRef(w.zeroControl),
            cd);
        current = 1;
      }
      for (int row = 0; row < con.count(); ++row) {
        const int i = w.offsets[c] + row;
        const double g = w.G(i, k), lam = w.lambda(i, k), mu = w.mu(i, k);
        const double pg = PhrPenalty::gradient(lam, mu, g), pgg = PhrPenalty::curvature(lam, mu, g);
        if (pg == 0.0 && pgg == 0.0) continue;
        const double hessianWeight = o.useConstraintHessians ? pg : 0.0;
        // Each entry's expression is fixed (the open-loop robot plan is sensitive to its
        // rounding); the loops run down the columns so that the compiler can vectorize them.
        for (int a = 0; a < n; ++a) d.lx[a] += pg * cd.gx(row, a);
        for (int b = 0; b < n; ++b)
          for (int a = 0; a < n; ++a)
            d.lxx(a, b) += pgg * cd.gx(row, a) * cd.gx(row, b) + hessianWeight * cd.gxx[row](a, b);
        if (k < N && con.dependsOnControl()) {
          for (int a = 0; a < m; ++a) {
            d.lu[a] += pg * cd.gu(row, a);
            for (int b = 0; b < m; ++b)
              d.luu(a, b) +=
                  pgg * cd.gu(row, a) * cd.gu(row, b) + hessianWeight * cd.guu[row](a, b);
          }
          for (int b = 0; b < n; ++b)
            for (int a = 0; a < m; ++a)
              d.lux(a, b) +=
                  pgg * cd.gu(row, a) * cd.gx(row, b) + hessianWeight * cd.gux[row](a, b);
        }
      }
    }
  };
  auto secondsSince = [](Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  };
  auto computeDerivatives = [&](bool withDynamics) {
    const auto t0 = Clock::now();
    ++r.timing.derivativeEvaluations;
    if (o.parallelDerivatives) {
      tbb::parallel_for(tbb::blocked_range<int>(0, N + 1),
                        [&](const tbb::blocked_range<int>& range) {
                          for (int k = range.begin(); k != range.end(); ++k)
                            derivativesAt(k, withDynamics);
                        });
    } else {
      for (int k = 0; k <= N; ++k) derivativesAt(k, withDynamics);
    }
    r.timing.derivatives += secondsSince(t0);
  };
  // A sum is finite only if every entry is (a sum that overflows is reported too): one
  // vectorized pass instead of allFinite's per-entry tests, which cost 7 % of an MPC solve.
  auto finite = [](const auto& m) { return std::isfinite(m.sum()); };
  auto finiteDerivatives = [&] {
    for (int k = 0; k <= N; ++k) {
      const CostDerivatives& d = w.derivatives[k];
      if (!finite(d.lx) || !finite(d.lxx) || !finite(d.lu) || !finite(d.luu)) return false;
      if (k < N && (!finite(w.dynamics[k]->fx) || !finite(w.dynamics[k]->fu))) return false;
    }
    return true;
  };
  // Rolls the trial trajectory out from the nominal with step alpha (alpha = 0: plain rollout of
  // Utrial already set). Returns false on a non-finite state.
  auto rollout = [&](double alpha, bool useNominal) {
    w.Xtrial.col(0) = x0;
    for (int k = 0; k < N; ++k) {
      if (useNominal) {
        w.u = w.U.col(k);
        w.u.noalias() += alpha * w.feedforward.col(k);
        w.deviation = w.Xtrial.col(k) - w.X.col(k);  // evaluated here: Eigen would allocate it
        w.tmpM.noalias() = w.gains[k] * w.deviation;
        w.u += w.tmpM;
        w.Utrial.col(k) = w.u.cwiseMax(p.controlLower).cwiseMin(p.controlUpper);
      }
      p.dynamics->calc(*w.dynamics[k], w.Xtrial.col(k), w.Utrial.col(k));
      w.Xtrial.col(k + 1) = w.dynamics[k]->xNext;
      if (!w.Xtrial.col(k + 1).allFinite()) return false;
    }
    return true;
  };
  auto increaseRegularization = [&] {
    w.regularizationStep =
        std::max(o.regularizationFactor, w.regularizationStep * o.regularizationFactor);
    w.regularization = std::max(o.regularizationMin, w.regularization * w.regularizationStep);
  };
  auto decreaseRegularization = [&] {
    w.regularizationStep =
        std::min(1.0 / o.regularizationFactor, w.regularizationStep / o.regularizationFactor);
    w.regularization *= w.regularizationStep;
    if (w.regularization < o.regularizationMin) w.regularization = 0.0;
  };
  // Backward pass with the box QP; false if Q_uu (regularized) is not positive definite.
  auto backwardPassUntimed = [&] {
    w.expected1 = w.expected2 = 0.0;
    w.Vx = w.derivatives[N].lx;
    w.Vxx = w.derivatives[N].lxx;
    for (int k = N - 1; k >= 0; --k) {
      const CostDerivatives& d = w.derivatives[k];
      const MatrixXd& fx = w.dynamics[k]->fx;
      const MatrixXd& fu = w.dynamics[k]->fu;
      const JacobianBlocks& blocks = w.dynamics[k]->fxBlocks;
      w.Qx = d.lx;
      w.Qx.noalias() += fx.transpose() * w.Vx;
      w.Qu = d.lu;
      w.Qu.noalias() += fu.transpose() * w.Vx;
      blocks.multiplyRight(w.Vxx, fx, w.VxxFx);  // skips zero blocks of fx, scales c I ones
      w.VxxFu.noalias() = w.Vxx * fu;
      w.Qxx = d.lxx;
      blocks.addTransposeProduct(fx, w.VxxFx, w.Qxx);  // fx^T (Vxx fx), same block structure
      w.Quu = d.luu;
      w.Quu.noalias() += fu.transpose() * w.VxxFu;
      w.Qux = d.lux;
      w.Qux.noalias() += fu.transpose() * w.VxxFx;
      w.QuuReg = w.Quu;
      w.QuuReg.diagonal().array() += w.regularization;

      w.lowerDu = p.controlLower - w.U.col(k);
      w.upperDu = p.controlUpper - w.U.col(k);
      w.du = w.feedforward.col(k);
      const BoxQpResult qp = w.qp.solve(w.QuuReg, w.Qu, w.lowerDu, w.upperDu, w.du);
      if (qp.status == BoxQpResult::Status::HessianNotPositiveDefinite || !w.du.allFinite())
        return false;
      w.feedforward.col(k) = w.du;
      MatrixXd& K = w.gains[k];
      K = -w.Qux;
      w.qp.solveFree(K);

      w.expected1 += w.du.dot(w.Qu);
      w.tmpM.noalias() = w.Quu * w.du;  // not inside dot(), where Eigen would allocate it
      w.expected2 += 0.5 * w.du.dot(w.tmpM);
      // Value function (Tassa 2012 form, valid for any K, k).
      w.tmpM = w.Qu;
      w.tmpM.noalias() += w.Quu * w.du;
      w.Vx = w.Qx;
      w.Vx.noalias() += K.transpose() * w.tmpM;
      w.Vx.noalias() += w.Qux.transpose() * w.du;
      // K^T Quu K + K^T Qux + Qux^T K = S + S^T with S = K^T (Quu K / 2 + Qux): one product of
      // depth m instead of two.
      w.coupling = w.Qux;
      w.coupling.noalias() += 0.5 * w.Quu * K;
      w.KtCoupling.noalias() = K.transpose() * w.coupling;
      w.Vxx = w.Qxx;
      w.Vxx += w.KtCoupling;
      w.Vxx += w.KtCoupling.transpose();
      symmetrize(w.Vxx);
    }
    return true;
  };
  auto backwardPass = [&] {
    const auto t0 = Clock::now();
    ++r.timing.backwardPasses;
    const bool ok = backwardPassUntimed();
    r.timing.backwardPass += secondsSince(t0);
    return ok;
  };
  auto notifyNominal = [&] {
    for (const auto& c : p.constraints) c->onNominalTrajectory(w.X, w.U);
  };
  auto finish = [&](SolverStatus status, const MeritValue& merit) -> const SolverResult& {
    r.status = status;
    r.states = w.X;
    r.controls = w.U;
    for (int k = 0; k < N; ++k) r.gains[k] = w.gains[k];
    r.feedforward = w.feedforward;
    r.multipliers = w.lambda;
    r.penalties = w.mu;
    r.cost = merit.cost;
    r.maxViolation = maxViolation(w.G);
    r.wallTime = std::chrono::duration<double>(Clock::now() - start).count();
    return r;
  };

  // --- initial nominal trajectory ----------------------------------------------------------
  w.Utrial = initialControls.cwiseMax(p.controlLower.replicate(1, N))
                 .cwiseMin(p.controlUpper.replicate(1, N));
  const bool finiteStart = rollout(0.0, false) && w.Utrial.allFinite();
  w.X.swap(w.Xtrial);
  w.U.swap(w.Utrial);
  if (!finiteStart) return finish(SolverStatus::NumericalError, MeritValue{NAN, 0});
  notifyNominal();
  MeritValue merit = evaluateMerit(w.X, w.U, w.G);
  if (!std::isfinite(merit.total())) return finish(SolverStatus::NumericalError, merit);
  computeDerivatives(true);
  if (!finiteDerivatives()) return finish(SolverStatus::NumericalError, merit);
  r.costHistory.push_back(merit.cost);

  SolverStatus status = SolverStatus::MaxIterations;
  double previousViolation = std::numeric_limits<double>::infinity();
  double innerTolerance = std::max(o.costTolerance, o.innerToleranceInit);
  for (int outer = 0; outer < o.maxOuterIterations; ++outer) {
    r.outerIterations = outer + 1;
    bool innerConverged = false, noDescent = false;
    // Early outer iterations solve the inner problem loosely (the multipliers are still wrong);
    // the tolerance tightens to costTolerance as the outer loop proceeds.
    const double gradientTolerance = o.gradientTolerance * innerTolerance / o.costTolerance;
    for (int inner = 0; inner < o.maxInnerIterations && r.iterations < o.maxIterations; ++inner) {
      // Backward pass, raising the regularization until Q_uu is positive definite.
      bool backwardOk = backwardPass();
      while (!backwardOk && w.regularization < o.regularizationMax) {
        increaseRegularization();
        backwardOk = backwardPass();
      }
      if (!backwardOk) {
        noDescent = true;
        break;
      }
      // Tassa's gradient test: feedforward small relative to the controls.
      double gradientNorm = 0.0;
      for (int k = 0; k < N; ++k) {
        double worst = 0.0;
        for (int i = 0; i < m; ++i)
          worst = std::max(worst, std::abs(w.feedforward(i, k)) / (std::abs(w.U(i, k)) + 1.0));
        gradientNorm += worst / N;
      }
      // Converged when the step is negligible, or when the model predicts no worthwhile
      // reduction (both only trusted while the regularization is small).
      const double predicted = -(w.expected1 + w.expected2);
      if (w.regularization < 1e-3 &&
          (gradientNorm < gradientTolerance ||
           predicted < 0.1 * innerTolerance * (1.0 + std::abs(merit.total())))) {
        innerConverged = true;
        decreaseRegularization();
        break;
      }
      ++r.iterations;  // a backward pass that only detects convergence is not counted
      // Line search on the expected reduction.
      double alpha = 1.0, accepted = 0.0, expected = 0.0;
      MeritValue trialMerit;
      for (int s = 0; s < o.lineSearchSteps; ++s, alpha *= o.lineSearchDecrease) {
        const auto t0 = Clock::now();
        ++r.timing.rollouts;
        const bool finite = rollout(alpha, true);
        if (finite) trialMerit = evaluateMerit(w.Xtrial, w.Utrial, w.Gtrial);
        r.timing.forwardPass += secondsSince(t0);
        if (!finite || !std::isfinite(trialMerit.total())) continue;
        expected = -(alpha * w.expected1 + alpha * alpha * w.expected2);
        const double actual = merit.total() - trialMerit.total();
        const bool ok = expected > 0.0 ? actual / expected > o.acceptanceRatio : actual > 0.0;
        if (ok) {
          accepted = alpha;
          break;
        }
      }
      IterationInfo info;
      info.iteration = r.iterations;
      info.outerIteration = outer;
      info.regularization = w.regularization;
      info.expectedReduction = expected;
      if (accepted > 0.0) {
        const double change = merit.total() - trialMerit.total();
        w.X.swap(w.Xtrial);
        w.U.swap(w.Utrial);
        w.G.swap(w.Gtrial);
        notifyNominal();
        merit = evaluateMerit(w.X, w.U, w.G);  // constants of the constraints may have changed
        computeDerivatives(true);
        if (!finiteDerivatives()) return finish(SolverStatus::NumericalError, merit);
        // A short accepted step means the quadratic model overreaches: damp the next one.
        if (accepted < o.shortStep)
          increaseRegularization();
        else
          decreaseRegularization();
        r.costHistory.push_back(merit.cost);
        info.stepSize = accepted;
        info.cost = merit.cost;
        info.merit = merit.total();
        info.maxViolation = maxViolation(w.G);
        if (callback_) callback_(info);
        if (change < innerTolerance * (1.0 + std::abs(merit.total()))) {
          innerConverged = true;
          break;
        }
      } else {
        info.cost = merit.cost;
        info.merit = merit.total();
        info.maxViolation = maxViolation(w.G);
        if (callback_) callback_(info);
        increaseRegularization();
        if (w.regularization >= o.regularizationMax) {
          noDescent = true;
          break;
        }
      }
    }

    const double violation = maxViolation(w.G);
    const bool anyProgress = r.costHistory.size() > 1;
    const bool tight = innerTolerance <= o.costTolerance;
    innerTolerance = std::max(o.costTolerance, innerTolerance * o.innerToleranceDecrease);
    if (violation <= o.constraintTolerance && !tight && innerConverged) continue;  // tighten
    if (violation <= o.constraintTolerance && (innerConverged || (noDescent && anyProgress))) {
      // A line search that can make no further progress after accepted steps means the
      // trajectory is stationary to numerical precision.
      status = SolverStatus::Converged;
      break;
    }
    if (noDescent && !anyProgress && violation <= o.constraintTolerance) {
      status = SolverStatus::NoDescent;
      break;
    }
    if (r.iterations >= o.maxIterations) {
      status = SolverStatus::MaxIterations;
      break;
    }
    if (p.constraints.empty()) {
      status = SolverStatus::MaxIterations;  // inner budget spent without convergence
      break;
    }
    // Multiplier and penalty update (PHR, Birgin & Martinez): lambda <- max(0, lambda + mu g);
    // raise mu only on the rows whose own violation did not shrink enough since the last outer
    // iteration. Infeasible: violated rows all at the maximum penalty and no progress overall.
    bool penaltyMaxed = true;
    for (std::size_t c = 0; c < p.constraints.size(); ++c)
      for (int k = 0; k <= N; ++k) {
        if (!activeAt(*p.constraints[c], k, N)) continue;
        for (int i = w.offsets[c]; i < w.offsets[c] + p.constraints[c]->count(); ++i) {
          const double g = w.G(i, k);
          w.lambda(i, k) = PhrPenalty::gradient(w.lambda(i, k), w.mu(i, k), g);
          if (g > o.constraintTolerance) {
            if (outer == 0 || g > o.violationDecrease * w.previousG(i, k))
              w.mu(i, k) = std::min(o.penaltyMax, w.mu(i, k) * o.penaltyScale);
            if (w.mu(i, k) < o.penaltyMax) penaltyMaxed = false;
          }
        }
      }
    w.previousG = w.G;
    if (violation > o.constraintTolerance && penaltyMaxed && violation >= previousViolation) {
      status = SolverStatus::Infeasible;
      break;
    }
    previousViolation = violation;
    merit = evaluateMerit(w.X, w.U, w.G);
    computeDerivatives(false);  // same nominal: only the penalty terms changed
    w.regularization = o.regularizationInit;
    w.regularizationStep = 1.0;
    if (outer + 1 == o.maxOuterIterations)
      status = violation > o.constraintTolerance ? SolverStatus::Infeasible
                                                 : SolverStatus::MaxIterations;
  }
  return finish(status, merit);
}

}  // namespace gpcddp::ddp
