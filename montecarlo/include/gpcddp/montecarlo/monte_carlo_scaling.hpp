#pragma once
// Monte Carlo estimator of the confidence-region scaling s(p) (paper, Section IV-A): the position
// is not Gaussian, so s(p) is the p-quantile of the Mahalanobis distance
//   D(xi) = (z(xi) - zbar)^T Sigma^+ (z(xi) - zbar)
// of the gPC expansion z(xi) of the constrained coordinates, zbar and Sigma its gPC mean and
// covariance, xi ~ rho. Per knot, M germs; the estimate is the order statistic X_(ceil(pM)).
//
// Germs (drawn once per estimator, reused at every knot and refresh: common random numbers, so
// s(p) varies smoothly along the trajectory and between refreshes):
//  * ScrambledSobol (default): R independent randomizations of an m = M/R point scrambled Sobol'
//    net, mapped through the germs' inverse distribution functions. The interval is
//    value +- t_{R-1} sd(q_r) / sqrt(R) over the R per-randomization quantiles q_r. At the same M
//    its error is about a third of plain Monte Carlo's (docs/algorithms.md).
//  * Random: M independent draws (one RandomStream per sample); the interval is the exact
//    distribution-free order-statistic interval.
//
// Reuse: D depends on the knot's coefficients only through the form F = Z_h^T Sigma^+ Z_h
// (Z_h the position's higher coefficients). A refresh keeps a knot's estimate from one of the
// last reuseGenerations refreshes, at that knot or (reuseNeighbours) a neighbour, while
// ||F - F_kept|| <= reuseTolerance ||F_kept|| (Frobenius): in a receding horizon the
// uncertainty's shape changes little from one cycle to the next, and shifts by one knot; a
// cycle whose plan is infeasible evaluates its fallback candidates (each a refresh) and returns
// to one of them, which older generations serve without a new estimate. Each knot reads only
// earlier refreshes and writes its own slot, so results do not depend on the thread count.
//
// Variance floor f (options): the distance weighs the eigen-direction a of Sigma by
// (1 + f) / (lambda_a + f lambda_max) instead of 1 / lambda_a. With f = 0 it is the paper's
// Mahalanobis distance, and a direction whose spread is 1e-9 of the largest counts as a whole
// dimension: s jumps (e.g. from chi2inv(p, 1) to chi2inv(p, 2)) as such a direction appears,
// and the quadrotor's early knots, whose three spreads differ by 1e6, made its plans wander.
// With f > 0, s moves continuously with the spreads' ratios, is never larger than with f = 0,
// and the ball of radius sqrt(s lambda_max) still holds the p-region of the floored distance
// (each (lambda_a + f lambda_max) / (1 + f) <= lambda_max): the chance constraint's guarantee
// is kept. An isotropic Sigma gives the same s for every f.
//
// Singular Sigma: the pseudo-inverse over eigenvalues above relativeRankTolerance * lambda_max
// (directions without spread carry no distance); Sigma = 0 (every sample equals the mean) gives
// s(p) = 0, with the interval [0, 0]. A spread at the rounding level of the mean (largest
// standard deviation <= GpcSystem::kRoundingSpread times the largest |zbar_a|) counts as Sigma = 0:
// a standstill's Galerkin projection of a constant leaves higher coefficients of order 1e-17, and
// the quantile of their random shape is noise (it cost a full estimate per knot of the robot's
// standstill fallback). gaussian reports chi2inv(p, rank) beside it.

#include <algorithm>
#include <memory>
#include <vector>

#include "gpcddp/ddp/gpc/confidence_scaling.hpp"
#include "gpcddp/montecarlo/order_statistics.hpp"

namespace gpcddp::montecarlo {

struct ScalingEstimate {
  QuantileEstimate quantile;  ///< s(p) and its confidence interval
  int rank = 0;               ///< rank of Sigma used
  double gaussian = 0.0;      ///< chi2inv(p, rank) (0 when rank = 0)
  bool reused = false;        ///< kept from an earlier refresh of this knot (compute() only)
};

/// The weight of an eigen-direction of Sigma (eigenvalue lambda, largest lambdaMax) in the
/// floored distance: (1 + f) / (lambda + f lambdaMax), 1 / lambda for f = 0 (header comment).
inline double flooredWeight(double lambda, double lambdaMax, double floor) {
  return (1.0 + floor) / (std::max(lambda, 0.0) + floor * lambdaMax);
}

enum class GermSampling { Random, ScrambledSobol };

struct MonteCarloScalingOptions {
  long samples = 16384;  ///< M in total, >= 10 (ScrambledSobol: M / R a power of two >= 16)
  GermSampling sampling = GermSampling::ScrambledSobol;
  int randomizations = 16;      ///< R >= 2 (ScrambledSobol only)
  double reuseTolerance = 0.0;  ///< relative change of F below which compute() keeps a knot's s
  /// Reuse a neighbour knot's estimate too: for receding-horizon solves, whose trajectory shifts
  /// by one knot between refreshes. Off where one solve refreshes repeatedly: there a
  /// neighbour's value makes s depend on the path of the iterates, and the open-loop plans
  /// stopped converging at some seeds (docs/algorithms.md).
  bool reuseNeighbours = true;
  /// How many earlier refreshes (>= 1) serve as references for reuse, newest first.
  int reuseGenerations = 1;
  /// f >= 0: the distance's whitening is floored at f lambda_max (see formOf); 0 is the
  /// paper's Mahalanobis distance.
  double varianceFloor = 0.0;
  double confidence = 0.95;  ///< of the intervals
  bool parallel = true;      ///< TBB over samples (estimate) or knots (compute)
};

class MonteCarloScaling final : public ddp::ConfidenceScaling {
 public:
  /// Throws std::invalid_argument for options out of range; draws the germs with `seed`.
  MonteCarloScaling(const ddp::GpcSystem& system, const MonteCarloScalingOptions& options,
                    std::uint64_t seed);
  /// The germ table of `germs` (drawn for the same system and seed), shared, with these options
  /// for everything else and a history of its own: what a receding horizon's realizations use,
  /// instead of drawing the same table once per realization. Throws std::invalid_argument unless
  /// samples, sampling and randomizations are those of `germs`.
  MonteCarloScaling(const MonteCarloScaling& germs, const MonteCarloScalingOptions& options);
  /// Whether an estimator with these options can share this one's germ table (same samples,
  /// sampling and, for scrambled Sobol', randomizations).
  bool sharesGermsWith(const MonteCarloScalingOptions& options) const;
  /// Plain Monte Carlo with M = samples independent germs, no reuse.
  MonteCarloScaling(const ddp::GpcSystem& system, long samples, std::uint64_t seed,
                    bool parallel = true);

  /// s per knot; with intervals in lastEstimates() only where computeIntervals is set.
  void compute(const ddp::GpcSystem& system, const std::vector<int>& positions,
               const ddp::ConstMatrixRef& states, double probability, ddp::VectorRef s) override;
  std::string name() const override { return "monte_carlo"; }

  /// One knot, with its interval (never reused).
  ScalingEstimate estimate(const ddp::GpcSystem& system, const std::vector<int>& positions,
                           const Eigen::Ref<const Eigen::VectorXd>& X, double probability);
  /// The per-knot estimates of the last compute().
  const std::vector<ScalingEstimate>& lastEstimates() const {
    return generations_[newest_].estimates;
  }
  long samples() const { return options_.samples; }
  const MonteCarloScalingOptions& options() const { return options_; }
  /// Knots estimated and knots reused by compute() since construction.
  long estimatedKnots() const { return estimated_; }
  long reusedKnots() const { return reused_; }
  /// Intervals in compute() too (they cost a second selection per knot); off by default.
  bool computeIntervals = false;
  double relativeRankTolerance = 1e-10;

 private:
  struct Form;  // the whitened map of one knot
  struct Scratch {
    std::vector<double> distances, inside;  // D of every sample; those near a guess
  };
  Form formOf(const ddp::GpcSystem& system, const std::vector<int>& positions,
              const Eigen::Ref<const Eigen::VectorXd>& X) const;
  /// guess > 0: a previous estimate of this knot, which narrows the selection.
  ScalingEstimate estimateForm(const Form& form, double probability, bool withInterval,
                               Scratch& scratch, bool parallelSamples, double guess = 0.0) const;
  void drawGerms(const ddp::GpcSystem& system, std::uint64_t seed);

  MonteCarloScalingOptions options_;
  // M x K: Phi_1..Phi_K at the germs (the constant Phi_0 dropped), one column per basis
  // function so that the distances vectorize across samples; rows randomization-major. Shared,
  // read-only, by the estimators made from this one.
  std::shared_ptr<const Eigen::MatrixXd> phiTable_;
  Scratch scratch_;
  // One refresh's per-knot estimates and the forms F they were estimated for.
  struct Generation {
    std::vector<ScalingEstimate> estimates;
    std::vector<Eigen::MatrixXd> forms;
  };
  std::vector<Generation> generations_;  // a ring: reuseGenerations + 1 slots
  std::size_t newest_ = 0;               // the last refresh's slot
  long estimated_ = 0, reused_ = 0;
};

}  // namespace gpcddp::montecarlo
