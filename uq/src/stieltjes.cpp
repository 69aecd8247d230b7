#include "gpcddp/uq/stieltjes.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gpcddp::uq {

MonicRecurrence discretizedRecurrence(const Eigen::VectorXd& x, const Eigen::VectorXd& w, int terms,
                                      double lower, double upper) {
  if (x.size() != w.size() || x.size() == 0)
    throw std::invalid_argument(
        "discretizedRecurrence: nodes and weights differ in size or are empty");
  if (!x.allFinite() || !w.allFinite() || (w.array() < 0.0).any())
    throw std::invalid_argument(
        "discretizedRecurrence: a node or weight is not finite, or a weight < 0");
  const double total = w.sum();
  if (!(total > 0.0)) throw std::invalid_argument("discretizedRecurrence: the weights sum to 0");
  const long positive = (w.array() > 0.0).count();
  if (terms < 1 || terms > positive)
    throw std::invalid_argument("discretizedRecurrence: terms " + std::to_string(terms) +
                                " out of range 1.." + std::to_string(positive) +
                                " (the nodes of positive weight)");
  // Work with v_i = sqrt(w_i) q(x_i): the discrete inner product becomes the Euclidean one.
  const Eigen::VectorXd root = (w / total).cwiseSqrt();
  Eigen::MatrixXd Q(x.size(), terms);  // orthonormal columns: sqrt(w) q_k(x)
  MonicRecurrence r;
  r.lower = lower;
  r.upper = upper;
  r.alpha.assign(static_cast<std::size_t>(terms), 0.0);
  r.beta.assign(static_cast<std::size_t>(terms), 1.0);  // beta_0 = 1: a probability measure
  Q.col(0) = root;
  for (int k = 0; k < terms; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const Eigen::VectorXd xq = x.cwiseProduct(Q.col(k));
    r.alpha[kk] = Q.col(k).dot(xq);
    if (k + 1 == terms) break;
    Eigen::VectorXd next = xq - r.alpha[kk] * Q.col(k);
    if (k > 0) next -= std::sqrt(r.beta[kk]) * Q.col(k - 1);
    // Reorthogonalized twice against every earlier vector ("twice is enough").
    for (int pass = 0; pass < 2; ++pass)
      next -= Q.leftCols(k + 1) * (Q.leftCols(k + 1).transpose() * next);
    const double norm = next.norm();
    if (!(norm > 0.0) || !std::isfinite(norm))
      throw std::invalid_argument("discretizedRecurrence: the measure supports only " +
                                  std::to_string(k + 1) + " terms");
    r.beta[kk + 1] = norm * norm;
    Q.col(k + 1) = next / norm;
  }
  return r;
}

}  // namespace gpcddp::uq
