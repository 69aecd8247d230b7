#include "transcribed_ocp.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace gpcddp::bench {

namespace {
constexpr double kInfinity = 2e19;  // IPOPT's default nlp_upper_bound_inf is 1e19

// Adds the lifetime of the object to a seconds counter.
class ScopedTimer {
 public:
  explicit ScopedTimer(double& total) : total_(total), start_(Clock::now()) {}
  ~ScopedTimer() { total_ += std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  using Clock = std::chrono::steady_clock;
  double& total_;
  Clock::time_point start_;
};
}  // namespace

TranscribedOcp::TranscribedOcp(const ddp::OptimalControlProblem& problem, const Eigen::VectorXd& x0,
                               const Eigen::MatrixXd& initialControls)
    : problem_(problem),
      n_(problem.stateSize()),
      m_(problem.controlSize()),
      N_(problem.horizon),
      x0_(x0),
      costData_(problem.cost->createData(problem.stateSize(), problem.controlSize())) {
  problem_.validate();
  for (const auto& c : problem_.constraints) {
    (c->dependsOnControl() ? controlRows_ : stateRows_) += c->count();
    constraintData_.push_back(c->createData(n_, m_));
  }
  variables_ = N_ * stageSize();
  rows_ = N_ * (n_ + controlRows_ + stateRows_);
  for (int k = 0; k < N_; ++k) {
    const int xk = k >= 1 ? n_ : 0;  // x_0 is not a variable
    jacobianEntries_ += n_ + n_ * m_ + n_ * xk + controlRows_ * (m_ + xk) + stateRows_ * n_;
  }
  for (int k = 0; k < N_; ++k) data_.push_back(problem_.dynamics->createData());

  // The initial guess: the controls clamped into the box and the states they produce.
  guessControls_ = initialControls;
  for (int k = 0; k < N_; ++k)
    guessControls_.col(k) =
        guessControls_.col(k).cwiseMax(problem_.controlLower).cwiseMin(problem_.controlUpper);
  guessStates_.resize(n_, N_ + 1);
  guessStates_.col(0) = x0_;
  for (int k = 0; k < N_; ++k) {
    problem_.dynamics->calc(*data_[k], guessStates_.col(k), guessControls_.col(k));
    guessStates_.col(k + 1) = data_[k]->xNext;
  }
  for (const auto& c : problem_.constraints) c->onNominalTrajectory(guessStates_, guessControls_);
  states_ = guessStates_;
  controls_ = guessControls_;
}

bool TranscribedOcp::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                                  Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) {
  n = variables_;
  m = rows_;
  nnz_jac_g = jacobianEntries_;
  nnz_h_lag = 0;  // limited-memory Hessian
  index_style = C_STYLE;
  return true;
}

bool TranscribedOcp::get_bounds_info(Ipopt::Index, Ipopt::Number* x_l, Ipopt::Number* x_u,
                                     Ipopt::Index, Ipopt::Number* g_l, Ipopt::Number* g_u) {
  for (int k = 0; k < N_; ++k) {
    for (int j = 0; j < m_; ++j) {
      x_l[controlOffset(k) + j] = std::max(problem_.controlLower[j], -kInfinity);
      x_u[controlOffset(k) + j] = std::min(problem_.controlUpper[j], kInfinity);
    }
    for (int i = 0; i < n_; ++i) {
      x_l[stateOffset(k + 1) + i] = -kInfinity;
      x_u[stateOffset(k + 1) + i] = kInfinity;
    }
  }
  int row = 0;
  for (int k = 0; k < N_; ++k) {
    for (int i = 0; i < n_; ++i, ++row) g_l[row] = g_u[row] = 0.0;
    for (int i = 0; i < controlRows_ + stateRows_; ++i, ++row) {
      g_l[row] = -kInfinity;
      g_u[row] = 0.0;
    }
  }
  return true;
}

bool TranscribedOcp::get_starting_point(Ipopt::Index, bool init_x, Ipopt::Number* z, bool,
                                        Ipopt::Number*, Ipopt::Number*, Ipopt::Index, bool,
                                        Ipopt::Number*) {
  if (!init_x) return false;
  for (int k = 0; k < N_; ++k) {
    for (int j = 0; j < m_; ++j) z[controlOffset(k) + j] = guessControls_(j, k);
    for (int i = 0; i < n_; ++i) z[stateOffset(k + 1) + i] = guessStates_(i, k + 1);
  }
  return true;
}

void TranscribedOcp::unpack(const Ipopt::Number* z) {
  states_.col(0) = x0_;
  for (int k = 0; k < N_; ++k) {
    for (int j = 0; j < m_; ++j) controls_(j, k) = z[controlOffset(k) + j];
    for (int i = 0; i < n_; ++i) states_(i, k + 1) = z[stateOffset(k + 1) + i];
  }
}

void TranscribedOcp::refresh(const Ipopt::Number* z, bool newZ) {
  if (!newZ) return;
  unpack(z);
  valuesFresh_ = derivativesFresh_ = false;
}

void TranscribedOcp::evaluateStages(bool withDerivatives) {
  if (derivativesFresh_ || (valuesFresh_ && !withDerivatives)) return;
  for (int k = 0; k < N_; ++k) {
    if (withDerivatives)
      problem_.dynamics->calcDiff(*data_[k], states_.col(k), controls_.col(k));
    else
      problem_.dynamics->calc(*data_[k], states_.col(k), controls_.col(k));
  }
  valuesFresh_ = true;
  derivativesFresh_ = withDerivatives;
}

bool TranscribedOcp::eval_f(Ipopt::Index, const Ipopt::Number* z, bool new_x,
                            Ipopt::Number& obj_value) {
  const ScopedTimer timer(evaluationSeconds_);
  refresh(z, new_x);
  double f = 0.0;
  ddp::CostData& d = *costData_;
  for (int k = 0; k < N_; ++k) {
    problem_.cost->calc(d, k, states_.col(k), controls_.col(k));
    f += d.value;
  }
  problem_.cost->calcTerminal(d, states_.col(N_));
  f += d.value;
  obj_value = f;
  return std::isfinite(f);
}

bool TranscribedOcp::eval_grad_f(Ipopt::Index, const Ipopt::Number* z, bool new_x,
                                 Ipopt::Number* grad_f) {
  const ScopedTimer timer(evaluationSeconds_);
  refresh(z, new_x);
  ddp::CostData& d = *costData_;
  for (int k = 0; k < N_; ++k) {
    problem_.cost->calcDiff(d, k, states_.col(k), controls_.col(k));
    for (int j = 0; j < m_; ++j) grad_f[controlOffset(k) + j] = d.lu[j];
    // The running cost at k >= 1 acts on x_k; at k = 0 on the fixed x_0.
    if (k >= 1)
      for (int i = 0; i < n_; ++i) grad_f[stateOffset(k) + i] = d.lx[i];
  }
  problem_.cost->calcDiffTerminal(d, states_.col(N_));
  for (int i = 0; i < n_; ++i) grad_f[stateOffset(N_) + i] = d.lx[i];
  return true;
}

bool TranscribedOcp::eval_g(Ipopt::Index, const Ipopt::Number* z, bool new_x, Ipopt::Index,
                            Ipopt::Number* g) {
  const ScopedTimer timer(evaluationSeconds_);
  refresh(z, new_x);
  evaluateStages(false);
  const Eigen::VectorXd zeroControl = Eigen::VectorXd::Zero(m_);
  int row = 0;
  for (int k = 0; k < N_; ++k) {
    for (int i = 0; i < n_; ++i, ++row) g[row] = states_(i, k + 1) - data_[k]->xNext[i];
    for (std::size_t c = 0; c < problem_.constraints.size(); ++c) {
      const auto& con = problem_.constraints[c];
      if (!con->dependsOnControl()) continue;
      ddp::ConstraintData& d = *constraintData_[c];
      con->calc(d, k, states_.col(k), controls_.col(k));
      for (int i = 0; i < con->count(); ++i, ++row) g[row] = d.g[i];
    }
    for (std::size_t c = 0; c < problem_.constraints.size(); ++c) {
      const auto& con = problem_.constraints[c];
      if (con->dependsOnControl()) continue;
      ddp::ConstraintData& d = *constraintData_[c];
      con->calc(d, k + 1, states_.col(k + 1), zeroControl);
      for (int i = 0; i < con->count(); ++i, ++row) g[row] = d.g[i];
    }
  }
  for (int r = 0; r < row; ++r)
    if (!std::isfinite(g[r])) return false;
  return true;
}

bool TranscribedOcp::eval_jac_g(Ipopt::Index, const Ipopt::Number* z, bool new_x, Ipopt::Index,
                                Ipopt::Index, Ipopt::Index* iRow, Ipopt::Index* jCol,
                                Ipopt::Number* values) {
  const ScopedTimer timer(evaluationSeconds_);
  const bool structure = values == nullptr;
  if (!structure) {
    refresh(z, new_x);
    evaluateStages(true);
  }
  const Eigen::VectorXd zeroControl = Eigen::VectorXd::Zero(m_);
  int entry = 0;
  // Appends one entry: its position (structure pass) or its value (value pass).
  auto put = [&](int row, int col, double value) {
    if (structure) {
      iRow[entry] = row;
      jCol[entry] = col;
    } else {
      values[entry] = value;
    }
    ++entry;
  };
  int row = 0;
  for (int k = 0; k < N_; ++k) {
    const ddp::DynamicsData& dk = *data_[k];
    for (int i = 0; i < n_; ++i, ++row) {
      put(row, stateOffset(k + 1) + i, 1.0);
      for (int j = 0; j < m_; ++j) put(row, controlOffset(k) + j, structure ? 0.0 : -dk.fu(i, j));
      if (k >= 1)
        for (int j = 0; j < n_; ++j) put(row, stateOffset(k) + j, structure ? 0.0 : -dk.fx(i, j));
    }
    for (std::size_t c = 0; c < problem_.constraints.size(); ++c) {
      const auto& con = problem_.constraints[c];
      if (!con->dependsOnControl()) continue;
      ddp::ConstraintData& d = *constraintData_[c];
      if (!structure) con->calcDiff(d, k, states_.col(k), controls_.col(k));
      for (int r = 0; r < con->count(); ++r, ++row) {
        for (int j = 0; j < m_; ++j) put(row, controlOffset(k) + j, structure ? 0.0 : d.gu(r, j));
        if (k >= 1)
          for (int j = 0; j < n_; ++j) put(row, stateOffset(k) + j, structure ? 0.0 : d.gx(r, j));
      }
    }
    for (std::size_t c = 0; c < problem_.constraints.size(); ++c) {
      const auto& con = problem_.constraints[c];
      if (con->dependsOnControl()) continue;
      ddp::ConstraintData& d = *constraintData_[c];
      if (!structure) con->calcDiff(d, k + 1, states_.col(k + 1), zeroControl);
      for (int r = 0; r < con->count(); ++r, ++row)
        for (int j = 0; j < n_; ++j) put(row, stateOffset(k + 1) + j, structure ? 0.0 : d.gx(r, j));
    }
  }
  return entry == jacobianEntries_;
}

void TranscribedOcp::finalize_solution(Ipopt::SolverReturn status, Ipopt::Index,
                                       const Ipopt::Number* z, const Ipopt::Number*,
                                       const Ipopt::Number*, Ipopt::Index m, const Ipopt::Number* g,
                                       const Ipopt::Number*, Ipopt::Number obj_value,
                                       const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) {
  status_ = status;
  unpack(z);
  solutionControls_ = controls_;
  solutionStates_ = states_;
  solutionObjective_ = obj_value;
  double violation = 0.0;
  int row = 0;
  for (int k = 0; k < N_ && row < m; ++k) {
    for (int i = 0; i < n_; ++i, ++row) violation = std::max(violation, std::abs(g[row]));
    for (int i = 0; i < controlRows_ + stateRows_; ++i, ++row)
      violation = std::max(violation, g[row]);
  }
  solutionViolation_ = violation;
}

}  // namespace gpcddp::bench
