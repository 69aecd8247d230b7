#include "gpcddp/ddp/gpc/gpc_cost.hpp"

#include <stdexcept>

namespace gpcddp::ddp {

Eigen::MatrixXd expandDesiredTrajectory(const GpcSystem& system, const Eigen::MatrixXd& desired) {
  if (desired.rows() != system.stateSize())
    throw std::invalid_argument("gPC cost: desired trajectory needs one row per state");
  Eigen::MatrixXd expanded = Eigen::MatrixXd::Zero(system.expandedSize(), desired.cols());
  for (Eigen::Index k = 0; k < desired.cols(); ++k)
    for (int i = 0; i < system.stateSize(); ++i) expanded(system.index(i, 0), k) = desired(i, k);
  return expanded;
}

namespace {
Eigen::MatrixXd kroneckerWithNorms(const GpcSystem& system, const Eigen::MatrixXd& a) {
  const int n = system.stateSize(), K1 = system.terms();
  if (a.rows() != n || a.cols() != n) throw std::invalid_argument("gPC cost: A must be n x n");
  Eigen::MatrixXd ax = Eigen::MatrixXd::Zero(n * K1, n * K1);
  for (int i = 0; i < n; ++i)
    for (int g = 0; g < n; ++g)
      for (int j = 0; j < K1; ++j)
        ax(system.index(i, j), system.index(g, j)) = a(i, g) * system.basis().norms()[j];
  return ax;
}

Eigen::MatrixXd momentWeights(const GpcSystem& system, const Eigen::MatrixXd& w) {
  const int n = system.stateSize(), K1 = system.terms();
  if (w.rows() != n || w.cols() != K1)
    throw std::invalid_argument("gPC cost: per-moment weights must be n x (K+1)");
  Eigen::VectorXd diag(n * K1);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < K1; ++j) diag[system.index(i, j)] = w(i, j) * system.basis().norms()[j];
  return diag.asDiagonal();
}
}  // namespace

std::shared_ptr<QuadraticTrackingCost> makeExpectedCost(const GpcSystem& system,
                                                        const Eigen::MatrixXd& a,
                                                        const Eigen::MatrixXd& aFinal,
                                                        const Eigen::MatrixXd& r,
                                                        const Eigen::MatrixXd& desired) {
  return std::make_shared<QuadraticTrackingCost>(kroneckerWithNorms(system, a),
                                                 kroneckerWithNorms(system, aFinal), r,
                                                 expandDesiredTrajectory(system, desired));
}

std::shared_ptr<QuadraticTrackingCost> makeMomentWeightedCost(const GpcSystem& system,
                                                              const Eigen::MatrixXd& weights,
                                                              const Eigen::MatrixXd& finalWeights,
                                                              const Eigen::MatrixXd& r,
                                                              const Eigen::MatrixXd& desired) {
  return std::make_shared<QuadraticTrackingCost>(momentWeights(system, weights),
                                                 momentWeights(system, finalWeights), r,
                                                 expandDesiredTrajectory(system, desired));
}

}  // namespace gpcddp::ddp
