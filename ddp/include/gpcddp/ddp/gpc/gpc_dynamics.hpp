#pragma once
// The gPC-expanded dynamics X_{k+1} = F(X_k, u_k) by Galerkin projection with Gauss quadrature:
//   X_{k+1,ij} = sum_q P_qj f_i(x(xi_q), u, zeta(xi_q)),   P_qj = w_q Phi_j(xi_q) / gamma_j,
// and its Jacobians (paper, Section II-A.2):
//   dX_{k+1,ij}/dX_{gh} = sum_q P_qj df_i/dx_g(xi_q) Phi_h(xi_q),
//   dX_{k+1,ij}/du_l    = sum_q P_qj df_i/du_l(xi_q).
// Block (i, g) of dX'/dX is exactly zero when df_i/dx_g vanishes at every node, and c I when
// df_i/dx_g = c at every node and the quadrature integrates the basis products exactly (the
// discrete Gram matrix sum_q P_qj Phi_qh is the identity to 1e-12); calcDiff detects both from
// the node values, computes only the other blocks, and records the structure in data.fxBlocks.
// The node evaluations are independent; with parallelNodes they run under oneTBB, each into its
// own slot, and the sums over nodes are then formed serially (as matrix products), so the result
// is bitwise identical for any thread count.

#include <memory>

#include "gpcddp/ddp/dynamics_model.hpp"
#include "gpcddp/ddp/gpc/gpc_system.hpp"

namespace gpcddp::ddp {

class GpcDynamics final : public DynamicsModel {
 public:
  explicit GpcDynamics(std::shared_ptr<const GpcSystem> system, bool parallelNodes = false);

  int stateSize() const override { return system_->expandedSize(); }
  int controlSize() const override { return system_->controlSize(); }
  std::unique_ptr<DynamicsData> createData() const override;
  void calc(DynamicsData& data, const ConstVectorRef& X, const ConstVectorRef& u) const override;
  void calcDiff(DynamicsData& data, const ConstVectorRef& X,
                const ConstVectorRef& u) const override;
  /// The model's second derivatives through the same quadrature: with weights W_iq =
  /// sum_j w_ij P_qj and H_q the model's Hessian product at node q with weights W_.q,
  ///   Hxx(gh, g'h') = sum_q H_q,xx(g, g') Phi_h(xi_q) Phi_h'(xi_q),
  ///   Hux(l, gh) = sum_q H_q,ux(l, g) Phi_h(xi_q),  Huu = sum_q H_q,uu
  /// (only the (g, g') pairs that are non-zero at some node are formed).
  bool hasHessianProduct() const override { return system_->model().hasHessianProduct(); }
  void calcHessianProduct(DynamicsData& data, const ConstVectorRef& X, const ConstVectorRef& u,
                          const ConstVectorRef& w, MatrixRef Hxx, MatrixRef Hux,
                          MatrixRef Huu) const override;

  const GpcSystem& system() const { return *system_; }
  bool parallelNodes() const { return parallel_; }

 private:
  struct Data;
  void projectNext(Data& d) const;  // xNext from the node values
  void evaluateNodes(Data& d, const ConstVectorRef& X, const ConstVectorRef& u,
                     bool jacobians) const;
  std::shared_ptr<const GpcSystem> system_;
  bool parallel_;
  Eigen::MatrixXd phiT_;        // (K+1) x Q
  Eigen::MatrixXd projectorT_;  // (K+1) x Q: the projector's transpose, stored for the products
  Eigen::MatrixXd outerFlat_;   // (K+1)^2 x Q: column q is vec(P_q Phi_q^T)
  Eigen::MatrixXd phiOuter_;    // (K+1)^2 x Q: column q is vec(Phi_q Phi_q^T)
  bool gramIsIdentity_;         // sum_q P_qj Phi_qh = delta_jh to 1e-12
};

}  // namespace gpcddp::ddp
