#include "gpcddp/ddp/gpc/gpc_dynamics.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <stdexcept>

namespace gpcddp::ddp {
namespace {
// Up to this many dense Jacobian blocks are projected one by one (measured on the robot).
constexpr int kMatrixVectorColumns = 4;
}  // namespace

struct GpcDynamics::Data final : DynamicsData {
  Data(const GpcSystem& s)
      : DynamicsData(s.expandedSize(), s.controlSize()),
        coefficients(s.stateSize(), s.terms()),
        nodeStates(s.stateSize(), s.quadrature().size()),
        nodeNext(s.stateSize(), s.quadrature().size()),
        nodeFx(s.stateSize() * s.stateSize(), s.quadrature().size()),
        nodeFu(s.stateSize() * s.controlSize(), s.quadrature().size()),
        nodeFxDense(s.quadrature().size(), s.stateSize() * s.stateSize()),
        blocksX(s.terms() * s.terms(), s.stateSize() * s.stateSize()),
        blocksU(s.terms(), s.stateSize() * s.controlSize()),
        hessianStates(s.stateSize(), s.quadrature().size()),
        hessianWeights(s.stateSize(), s.quadrature().size()),
        nodeHxx(s.stateSize() * s.stateSize(), s.quadrature().size()),
        nodeHux(s.controlSize() * s.stateSize(), s.quadrature().size()),
        nodeHuu(s.controlSize() * s.controlSize(), s.quadrature().size()),
        hessianBlock(s.terms() * s.terms()),
        hessianValues(s.quadrature().size()) {
    fxBlocks = JacobianBlocks(s.terms(), s.stateSize());
  }
  MatrixXd coefficients;          // n x (K+1): X as a column-major matrix
  MatrixXd nodeStates, nodeNext;  // n x Q
  // Column q holds vec(df/dx) (n^2) and vec(df/du) (n m) at node q: the model writes them in
  // place (its own column per node, so parallel nodes never share one).
  MatrixXd nodeFx, nodeFu;
  MatrixXd nodeFxDense;  // Q x (dense blocks): df_i/dx_g over the nodes of each dense block
  MatrixXd blocksX;      // (K+1)^2 x (dense blocks): vec of each dense block
  MatrixXd blocksU;      // (K+1) x n m
  // calcHessianProduct's own scratch (calc overwrites nodeStates during line searches).
  MatrixXd hessianStates, hessianWeights;  // n x Q: x(xi_q), W_iq
  MatrixXd nodeHxx, nodeHux, nodeHuu;      // column q: the model's vec(H) at node q
  VectorXd hessianBlock;                   // (K+1)^2
  VectorXd hessianValues;                  // Q: one entry of H over the nodes, contiguous
};

GpcDynamics::GpcDynamics(std::shared_ptr<const GpcSystem> system, bool parallelNodes)
    : system_(std::move(system)), parallel_(parallelNodes) {
  if (!system_) throw std::invalid_argument("GpcDynamics: null system");
  const auto& phi = system_->projector().phiAtNodes();  // Q x (K+1)
  const auto& proj = system_->projector().projector();  // Q x (K+1)
  const int Q = static_cast<int>(phi.rows()), K1 = system_->terms();
  phiT_ = phi.transpose();
  projectorT_ = proj.transpose();
  outerFlat_.resize(K1 * K1, Q);
  for (int q = 0; q < Q; ++q)
    for (int h = 0; h < K1; ++h)
      for (int j = 0; j < K1; ++j) outerFlat_(j + K1 * h, q) = proj(q, j) * phi(q, h);
  phiOuter_.resize(K1 * K1, Q);
  for (int q = 0; q < Q; ++q)
    for (int h = 0; h < K1; ++h)
      for (int j = 0; j < K1; ++j) phiOuter_(j + K1 * h, q) = phi(q, j) * phi(q, h);
  const MatrixXd gram = proj.transpose() * phi;
  gramIsIdentity_ = (gram - MatrixXd::Identity(K1, K1)).cwiseAbs().maxCoeff() <= 1e-12;
}

std::unique_ptr<DynamicsData> GpcDynamics::createData() const {
  return std::make_unique<Data>(*system_);
}

void GpcDynamics::evaluateNodes(Data& d, const ConstVectorRef& X, const ConstVectorRef& u,
                                bool jacobians) const {
  const GpcSystem& s = *system_;
  const int n = s.stateSize(), m = s.controlSize(), Q = s.quadrature().size();
  d.nodeStates.noalias() = s.coefficients(X) * phiT_;  // x(xi_q) for every node: C Phi^T
  const ParametricModel& model = s.model();
  const MatrixXd& zeta = s.parametersAtNodes();
  auto node = [&](int q) {
    if (!jacobians) {
      model.calc(d.nodeStates.col(q), u, zeta.col(q), d.nodeNext.col(q));
    } else {
      Eigen::Map<MatrixXd> fx(d.nodeFx.col(q).data(), n, n), fu(d.nodeFu.col(q).data(), n, m);
      model.calcWithDiff(d.nodeStates.col(q), u, zeta.col(q), d.nodeNext.col(q), fx, fu);
    }
  };
  if (parallel_) {
    tbb::parallel_for(tbb::blocked_range<int>(0, Q, 8), [&](const tbb::blocked_range<int>& r) {
      for (int q = r.begin(); q != r.end(); ++q) node(q);
    });
  } else {
    for (int q = 0; q < Q; ++q) node(q);
  }
}

void GpcDynamics::projectNext(Data& d) const {
  // The coefficients of the next state, X'(i, j) = sum_q nodeNext(i, q) P(q, j) (row-major
  // n x (K+1) in xNext).
  const int n = system_->stateSize(), K1 = system_->terms();
  GpcSystem::CoefficientMap(d.xNext.data(), n, K1).noalias() =
      d.nodeNext * system_->projector().projector();
}

void GpcDynamics::calc(DynamicsData& data, const ConstVectorRef& X, const ConstVectorRef& u) const {
  auto& d = static_cast<Data&>(data);
  evaluateNodes(d, X, u, false);
  projectNext(d);
}

void GpcDynamics::calcDiff(DynamicsData& data, const ConstVectorRef& X,
                           const ConstVectorRef& u) const {
  auto& d = static_cast<Data&>(data);
  evaluateNodes(d, X, u, true);
  const int n = system_->stateSize(), m = system_->controlSize(), K1 = system_->terms();
  projectNext(d);
  // Classify each df_i/dx_g over the nodes: zero everywhere, one constant c (block c I), or
  // varying (block formed by quadrature). Only the varying ones need the product below.
  JacobianBlocks& blocks = d.fxBlocks;
  // createData sized it; a caller may have replaced it (e.g. to hide the structure).
  if (blocks.blockSize() != K1 || blocks.blocks() != n) blocks = JacobianBlocks(K1, n);
  int dense = 0;
  for (int g = 0; g < n; ++g)
    for (int i = 0; i < n; ++i) {
      const auto values = d.nodeFx.row(i + n * g);
      const double first = values[0];
      const bool constant = (values.array() == first).all();
      if (constant && first == 0.0) {
        blocks.set(i, g, JacobianBlocks::Kind::Zero);
      } else if (constant && gramIsIdentity_) {
        blocks.set(i, g, JacobianBlocks::Kind::ScaledIdentity, first);
      } else {
        blocks.set(i, g, JacobianBlocks::Kind::Dense);
        d.nodeFxDense.col(dense++) = values.transpose();
      }
    }
  // blocksX(j + K1 h, c) = sum_q P_qj Phi_qh df_i/dx_g(q) for the c-th dense entry (i, g)
  // A few columns as matrix-vector products: a matrix product would repack the constant
  // (K+1)^2 x Q outerFlat_ on every call.
  if (dense <= kMatrixVectorColumns) {
    for (int col = 0; col < dense; ++col)
      d.blocksX.col(col).noalias() = outerFlat_ * d.nodeFxDense.col(col);
  } else {
    d.blocksX.leftCols(dense).noalias() = outerFlat_ * d.nodeFxDense.leftCols(dense);
  }
  // Same (g, i) order as the classification: the c-th dense entry is column c of blocksX.
  // One memset for all zero entries (per-block setZero was a memset per block column).
  d.fx.setZero();
  int c = 0;
  for (int g = 0; g < n; ++g)
    for (int i = 0; i < n; ++i) {
      auto target = d.fx.block(i * K1, g * K1, K1, K1);
      switch (blocks.kind(i, g)) {
        case JacobianBlocks::Kind::Zero:
          break;
        case JacobianBlocks::Kind::ScaledIdentity:
          target.diagonal().setConstant(blocks.scale(i, g));
          break;
        case JacobianBlocks::Kind::Dense:
          for (int h = 0; h < K1; ++h)
            for (int j = 0; j < K1; ++j) target(j, h) = d.blocksX(j + K1 * h, c);
          ++c;
          break;
      }
    }
  d.blocksU.noalias() = projectorT_ * d.nodeFu.transpose();
  for (int l = 0; l < m; ++l)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < K1; ++j) d.fu(i * K1 + j, l) = d.blocksU(j, i + n * l);
}

void GpcDynamics::calcHessianProduct(DynamicsData& data, const ConstVectorRef& X,
                                     const ConstVectorRef& u, const ConstVectorRef& w,
                                     MatrixRef Hxx, MatrixRef Hux, MatrixRef Huu) const {
  auto& d = static_cast<Data&>(data);
  const GpcSystem& s = *system_;
  const int n = s.stateSize(), m = s.controlSize(), K1 = s.terms(), Q = s.quadrature().size();
  d.hessianStates.noalias() = s.coefficients(X) * phiT_;
  d.hessianWeights.noalias() = s.coefficients(w) * projectorT_;  // W_iq = sum_j w_ij P_qj
  const ParametricModel& model = s.model();
  const MatrixXd& zeta = s.parametersAtNodes();
  for (int q = 0; q < Q; ++q) {
    Eigen::Map<MatrixXd> hxx(d.nodeHxx.col(q).data(), n, n), hux(d.nodeHux.col(q).data(), m, n),
        huu(d.nodeHuu.col(q).data(), m, m);
    model.calcHessianProduct(d.hessianStates.col(q), u, zeta.col(q), d.hessianWeights.col(q), hxx,
                             hux, huu);
  }
  // H_xx is symmetric block by block (block (g2, g) is block (g, g2) transposed): form the blocks
  // on and below the diagonal, mirror the rest.
  Hxx.setZero();
  for (int g2 = 0; g2 < n; ++g2)
    for (int g = g2; g < n; ++g) {
      d.hessianValues = d.nodeHxx.row(g + n * g2).transpose();
      if ((d.hessianValues.array() == 0.0).all()) continue;
      d.hessianBlock.noalias() = phiOuter_ * d.hessianValues;
      const Eigen::Map<const MatrixXd> block(d.hessianBlock.data(), K1, K1);
      Hxx.block(g * K1, g2 * K1, K1, K1) = block;
      if (g != g2) Hxx.block(g2 * K1, g * K1, K1, K1) = block.transpose();
    }
  Hux.setZero();
  for (int g = 0; g < n; ++g)
    for (int l = 0; l < m; ++l) {
      d.hessianValues = d.nodeHux.row(l + m * g).transpose();
      if ((d.hessianValues.array() == 0.0).all()) continue;
      d.hessianBlock.head(K1).noalias() = phiT_ * d.hessianValues;
      Hux.row(l).segment(g * K1, K1) = d.hessianBlock.head(K1).transpose();
    }
  for (int l2 = 0; l2 < m; ++l2)
    for (int l = 0; l < m; ++l) Huu(l, l2) = d.nodeHuu.row(l + m * l2).sum();
}

}  // namespace gpcddp::ddp
