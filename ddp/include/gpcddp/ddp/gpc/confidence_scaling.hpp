#pragma once
// Sources of the confidence-region scaling s(p) of the chance constraints: the region
// {z : (z - zbar)^T Sigma^{-1} (z - zbar) <= s(p)} holds the position with probability p.

#include <string>
#include <vector>

#include "gpcddp/ddp/gpc/gpc_system.hpp"

namespace gpcddp::ddp {

class ConfidenceScaling {
 public:
  virtual ~ConfidenceScaling() = default;
  /// Fills s (one entry per column of states, i.e. per knot) for the gPC trajectory `states`
  /// (n(K+1) x (N+1)) and the constrained coordinates `positions` (2 or 3 state indices).
  virtual void compute(const GpcSystem& system, const std::vector<int>& positions,
                       const ConstMatrixRef& states, double probability, VectorRef s) = 0;
  virtual std::string name() const = 0;
};

/// s(p) = chi2inv(p, dim): exact when the position is Gaussian (Boost.Math quantile).
class GaussianScaling final : public ConfidenceScaling {
 public:
  void compute(const GpcSystem& system, const std::vector<int>& positions,
               const ConstMatrixRef& states, double probability, VectorRef s) override;
  std::string name() const override { return "gaussian_chi2"; }
  /// chi2inv(p, dim); throws std::invalid_argument unless 0 < p < 1 and dim >= 1.
  static double chiSquareQuantile(double probability, int dim);
};

}  // namespace gpcddp::ddp
