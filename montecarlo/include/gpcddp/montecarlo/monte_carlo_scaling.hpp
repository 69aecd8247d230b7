#pragma once
// Monte Carlo estimator of the confidence-region scaling s(p) (paper, Section IV-A): the position
// is not Gaussian, so s(p) is the p-quantile of the Mahalanobis distance
//   D(xi) = (z(xi) - zbar)^T Sigma^+ (z(xi) - zbar)
// of the gPC expansion z(xi) of the constrained coordinates, zbar and Sigma its gPC mean and
// covariance, xi ~ rho. Per knot, M germs; the estimate is the exact order statistic with a
// distribution-free confidence interval.
//
// Germs: M germs are drawn once per estimator (seeded, one RandomStream per sample) and reused at
// every knot and every refresh (common random numbers): each knot's estimate is still the
// quantile of M independent draws, s(p) varies smoothly along the trajectory, and a refresh costs
// only N M small dot products. Basis values Phi(xi_i) are tabulated once.
//
// Singular Sigma: the pseudo-inverse over eigenvalues above relativeRankTolerance * lambda_max
// (directions without spread carry no distance); Sigma = 0 (every sample equals the mean) gives
// s(p) = 0, with the interval [0, 0]. gaussianReference() reports chi2inv(p, rank) beside it.

#include <memory>
#include <vector>

#include "gpcddp/ddp/gpc/confidence_scaling.hpp"
#include "gpcddp/montecarlo/order_statistics.hpp"

namespace gpcddp::montecarlo {

struct ScalingEstimate {
  QuantileEstimate quantile;  ///< s(p) and its confidence interval
  int rank = 0;               ///< rank of Sigma used
  double gaussian = 0.0;      ///< chi2inv(p, rank) (0 when rank = 0)
};

class MonteCarloScaling final : public ddp::ConfidenceScaling {
 public:
  /// samples M >= 10; draws the germs from the system's random variables with `seed`.
  MonteCarloScaling(const ddp::GpcSystem& system, long samples, std::uint64_t seed,
                    bool parallel = true);

  void compute(const ddp::GpcSystem& system, const std::vector<int>& positions,
               const ddp::ConstMatrixRef& states, double probability, ddp::VectorRef s) override;
  std::string name() const override { return "monte_carlo"; }

  /// One knot: the estimate for expanded state X.
  ScalingEstimate estimate(const ddp::GpcSystem& system, const std::vector<int>& positions,
                           const Eigen::Ref<const Eigen::VectorXd>& X, double probability,
                           double confidence = 0.95);
  /// The per-knot estimates of the last compute().
  const std::vector<ScalingEstimate>& lastEstimates() const { return last_; }
  long samples() const { return samples_; }
  double relativeRankTolerance = 1e-10;

 private:
  ScalingEstimate estimateInto(const ddp::GpcSystem& system, const std::vector<int>& positions,
                               const Eigen::Ref<const Eigen::VectorXd>& X, double probability,
                               double confidence, std::vector<double>& distances,
                               bool parallelSamples) const;
  long samples_;
  bool parallel_;
  Eigen::MatrixXd phi_;  // (K+1) x M: Phi(xi_i), column per sample
  std::vector<double> distances_;
  std::vector<ScalingEstimate> last_;
};

}  // namespace gpcddp::montecarlo
