#pragma once
// A gpcddp OptimalControlProblem transcribed for IPOPT (direct multiple shooting / simultaneous
// transcription, the route of the gPC-MPC literature): benchmark-only, built when
// GPCDDP_BUILD_IPOPT_BASELINE is on, so that the library never depends on IPOPT.
//
// Variables  z = [u_0, x_1, u_1, x_2, ..., u_{N-1}, x_N]   (x_0 is given, not a variable)
// Constraints, stage by stage (k = 0..N-1):
//   defects             x_{k+1} - f(x_k, u_k) = 0            (n rows)
//   control-dependent   g(x_k, u_k) <= 0                      (rows of those constraints)
//   state-only          g(x_{k+1}) <= 0                       (rows of those constraints)
// Bounds: u_min <= u_k <= u_max; states free. First derivatives are the models' own analytic
// Jacobians; the Hessian of the Lagrangian is left to IPOPT's limited-memory quasi-Newton update
// (the models provide no second derivatives of f).
//
// The constraints' trajectory-dependent constants (s(p) of the chance constraints) are refreshed
// once, on the initial guess, and then held fixed: the NLP must not change under IPOPT, so use a
// trajectory-independent scaling (GaussianScaling) when comparing with the DDP solver.
#include <IpTNLP.hpp>
#include <vector>

#include "gpcddp/ddp/problem.hpp"

namespace gpcddp::bench {

class TranscribedOcp final : public Ipopt::TNLP {
 public:
  /// x0: initial state; initialControls: m x N, the initial guess (the states are its rollout).
  TranscribedOcp(const ddp::OptimalControlProblem& problem, const Eigen::VectorXd& x0,
                 const Eigen::MatrixXd& initialControls);

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda,
                          Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
              Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
                   Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
              Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
                  Ipopt::Index nele_jac, Ipopt::Index* iRow, Ipopt::Index* jCol,
                  Ipopt::Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda,
                         Ipopt::Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;

  /// The solution IPOPT reported (valid after finalize_solution).
  const Eigen::MatrixXd& controls() const { return solutionControls_; }  ///< m x N
  const Eigen::MatrixXd& states() const { return solutionStates_; }      ///< n x (N+1)
  double objective() const { return solutionObjective_; }
  /// max over the inequality rows of max(g, 0) and over the defects of |defect|, at the solution.
  double maxViolation() const { return solutionViolation_; }
  Ipopt::SolverReturn status() const { return status_; }
  /// Wall time spent in this class's callbacks (function and derivative evaluations), seconds.
  double evaluationSeconds() const { return evaluationSeconds_; }
  int variableCount() const { return variables_; }
  int constraintCount() const { return rows_; }

 private:
  int stageSize() const { return n_ + m_; }
  int controlOffset(int k) const { return k * stageSize(); }
  int stateOffset(int k) const { return (k - 1) * stageSize() + m_; }  ///< k >= 1
  /// Copies z into the state / control matrices (x_0 fixed).
  void unpack(const Ipopt::Number* z);
  /// Dynamics values (and derivatives if wanted) at every stage for the current z.
  void evaluateStages(bool withDerivatives);
  void refresh(const Ipopt::Number* z, bool newZ);

  ddp::OptimalControlProblem problem_;
  int n_, m_, N_;
  int controlRows_ = 0, stateRows_ = 0;  ///< inequality rows per stage, by kind
  int variables_ = 0, rows_ = 0, jacobianEntries_ = 0;
  Eigen::VectorXd x0_;
  Eigen::MatrixXd guessControls_, guessStates_;
  Eigen::MatrixXd states_, controls_;  ///< the current iterate
  std::vector<std::unique_ptr<ddp::DynamicsData>> data_;
  std::vector<std::unique_ptr<ddp::ConstraintData>> constraintData_;  ///< one per constraint
  std::unique_ptr<ddp::CostData> costData_;
  bool valuesFresh_ = false, derivativesFresh_ = false;
  double evaluationSeconds_ = 0.0;

  Eigen::MatrixXd solutionControls_, solutionStates_;
  double solutionObjective_ = 0.0, solutionViolation_ = 0.0;
  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
};

}  // namespace gpcddp::bench
