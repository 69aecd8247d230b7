#pragma once
// Streaming sample validation: realizations are folded in one at a time, so a campaign of any
// size runs in memory bounded by one realization (plus per-knot moments), not by R. Means and
// covariances use Welford's update; feed the realizations in a fixed order (realization index)
// and the statistics are bitwise reproducible, whatever produced them in parallel.
#include <Eigen/Eigenvalues>
#include <vector>

#include "gpcddp/montecarlo/sample_validation.hpp"

namespace gpcddp::montecarlo {

class ValidationAccumulator {
 public:
  /// knots: N + 1. prediction (optional, copied): the gPC moments and s(p) the realizations are
  /// compared with (mean/std errors, and the coverage of the confidence ellipsoid when s(p) is
  /// given).
  ValidationAccumulator(int stateSize, int knots, ObstacleSet obstacles,
                        const Prediction* prediction = nullptr);

  /// Folds in one realization; writes its per-knot collision indicators (1 inside an obstacle)
  /// into `collisions` (size knots). Non-finite realizations are counted but enter no statistic
  /// (their indicators are still written, from the last finite state).
  void add(const Realization& r, Eigen::Ref<Eigen::VectorXd> collisions);

  /// The statistics so far. The R-sized fields (collisions, trajectoryCollided) stay empty: the
  /// caller streams the indicators add() returns (validate() fills them).
  ValidationStatistics statistics() const;

  int realizations() const { return realizations_; }

 private:
  bool insideConfidenceRegion(int k, const Realization& r) const;

  int n_, knots_;
  ObstacleSet obstacles_;
  bool hasPrediction_ = false, hasCoverage_ = false;
  Prediction prediction_;
  std::vector<Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>> predictedPosition_;  // per knot
  int realizations_ = 0, finite_ = 0;
  long collided_ = 0;
  std::vector<VectorXd> mean_;
  std::vector<MatrixXd> m2_;  // sums of outer products of deviations (Welford)
  VectorXd knotCollisions_, inside_;
  VectorXd delta_;
};

}  // namespace gpcddp::montecarlo
