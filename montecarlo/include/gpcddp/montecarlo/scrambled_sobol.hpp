#pragma once
// Randomized quasi-Monte Carlo points: the first m = 2^k points of Sobol's sequence (Boost.Random's
// direction numbers, Joe & Kuo), each coordinate Owen-scrambled (nested uniform scrambling, in
// Burley's hash-based form). Every scrambled point set is again a (t, k, d)-net and each point is
// uniform on [0, 1)^d, so estimates from independent randomizations are independent and unbiased
// (for means), and their spread gives an interval.
//
// Scrambles are drawn from RandomStream(seed, randomization, StreamPurpose::Scrambles): a point set
// is a function of (dimension, m, seed, randomization) only. Coordinates are returned at the
// centre of their 2^-32 cell, inside (0, 1), so inverse distribution functions stay finite.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace gpcddp::montecarlo {

class ScrambledSobol {
 public:
  /// dimension in [1, 1000]; points m a power of two in [1, 2^31]. Throws std::invalid_argument.
  ScrambledSobol(int dimension, long points, std::uint64_t seed, std::uint64_t randomization);

  int dimension() const { return dimension_; }
  long points() const { return points_; }
  /// Point i (0 <= i < points) in (0, 1)^dimension, as column i of the returned d x m matrix.
  const Eigen::MatrixXd& uniforms() const { return uniforms_; }

 private:
  int dimension_;
  long points_;
  Eigen::MatrixXd uniforms_;
};

/// True when m is a power of two >= 1.
bool isPowerOfTwo(long m);

}  // namespace gpcddp::montecarlo
