#include "gpcddp/uq/moments.hpp"

#include <stdexcept>

namespace gpcddp::uq {
namespace {
void checkSizes(const Eigen::Ref<const Eigen::MatrixXd>& c,
                const Eigen::Ref<const Eigen::VectorXd>& g) {
  if (c.cols() != g.size() || c.cols() < 1)
    throw std::invalid_argument("expansion moments: coefficient columns != number of norms");
}
}  // namespace

Eigen::VectorXd expansionMean(const Eigen::Ref<const Eigen::MatrixXd>& coefficients) {
  if (coefficients.cols() < 1) throw std::invalid_argument("expansionMean: no coefficients");
  return coefficients.col(0);
}

Eigen::VectorXd expansionVariance(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                                  const Eigen::Ref<const Eigen::VectorXd>& norms) {
  checkSizes(coefficients, norms);
  const Eigen::Index k = norms.size() - 1;
  return coefficients.rightCols(k).array().square().matrix() * norms.tail(k);
}

Eigen::MatrixXd expansionCovariance(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                                    const Eigen::Ref<const Eigen::VectorXd>& norms) {
  checkSizes(coefficients, norms);
  const Eigen::Index k = norms.size() - 1;
  const auto higher = coefficients.rightCols(k);
  Eigen::MatrixXd cov = higher * norms.tail(k).asDiagonal() * higher.transpose();
  // Exactly symmetric (fused multiply-adds can make the two triangles differ in the last bit).
  cov.triangularView<Eigen::StrictlyUpper>() =
      cov.transpose().triangularView<Eigen::StrictlyUpper>();
  return cov;
}

}  // namespace gpcddp::uq
