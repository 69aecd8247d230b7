#include "gpcddp/montecarlo/monte_carlo_scaling.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <stdexcept>

#include "gpcddp/montecarlo/random_stream.hpp"

namespace gpcddp::montecarlo {

MonteCarloScaling::MonteCarloScaling(const ddp::GpcSystem& system, long samples, std::uint64_t seed,
                                     bool parallel)
    : samples_(samples), parallel_(parallel) {
  if (samples < 10) throw std::invalid_argument("MonteCarloScaling: need at least 10 samples");
  const int d = system.germDimension(), k1 = system.terms();
  std::vector<uq::RandomVariable> germs;
  for (const auto& p : system.parameters()) germs.push_back(p);
  for (const auto& s : system.initialStates()) germs.push_back(s.variable);
  phi_.resize(k1, samples);
  auto fill = [&](long begin, long end) {
    Eigen::VectorXd xi(d), column(k1);
    for (long i = begin; i < end; ++i) {
      RandomStream stream(seed, static_cast<std::uint64_t>(i), StreamPurpose::Germs);
      for (int j = 0; j < d; ++j) xi[j] = germs[j].sampleGerm(stream);
      system.basis().evaluate(xi, column);
      phi_.col(i) = column;
    }
  };
  if (parallel_)
    tbb::parallel_for(tbb::blocked_range<long>(0, samples, 4096),
                      [&](const tbb::blocked_range<long>& r) { fill(r.begin(), r.end()); });
  else
    fill(0, samples);
  distances_.resize(static_cast<std::size_t>(samples));
}

ScalingEstimate MonteCarloScaling::estimate(const ddp::GpcSystem& system,
                                            const std::vector<int>& positions,
                                            const Eigen::Ref<const Eigen::VectorXd>& X,
                                            double probability, double confidence) {
  return estimateInto(system, positions, X, probability, confidence, distances_, parallel_);
}

ScalingEstimate MonteCarloScaling::estimateInto(const ddp::GpcSystem& system,
                                                const std::vector<int>& positions,
                                                const Eigen::Ref<const Eigen::VectorXd>& X,
                                                double probability, double confidence,
                                                std::vector<double>& distances,
                                                bool parallelSamples) const {
  const int dim = static_cast<int>(positions.size()), k1 = system.terms();
  if (dim < 1 || dim > 3) throw std::invalid_argument("MonteCarloScaling: need 1 to 3 positions");
  if (phi_.rows() != k1)
    throw std::invalid_argument("MonteCarloScaling: system differs from construction");
  // Position coefficients Z (dim x K1), covariance, whitening W (rank x dim) from the
  // pseudo-inverse: D = |W (z - zbar)|^2 with z - zbar = Z_{:,1:} Phi_{1:}.
  Eigen::MatrixXd z(dim, k1);
  for (int a = 0; a < dim; ++a)
    for (int j = 0; j < k1; ++j) z(a, j) = X[system.index(positions[a], j)];
  const Eigen::MatrixXd higher = z.rightCols(k1 - 1);
  const Eigen::MatrixXd sigma =
      higher * system.basis().norms().tail(k1 - 1).asDiagonal() * higher.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(sigma);
  const double lambdaMax = std::max(0.0, eig.eigenvalues()[dim - 1]);
  ScalingEstimate out;
  std::vector<int> kept;
  for (int a = 0; a < dim; ++a)
    if (lambdaMax > 0.0 && eig.eigenvalues()[a] > relativeRankTolerance * lambdaMax)
      kept.push_back(a);
  out.rank = static_cast<int>(kept.size());
  if (out.rank == 0) return out;  // Sigma = 0: every sample sits at the mean, s(p) = 0
  out.gaussian = ddp::GaussianScaling::chiSquareQuantile(probability, out.rank);
  Eigen::MatrixXd w(out.rank, dim);
  for (int r = 0; r < out.rank; ++r)
    w.row(r) = eig.eigenvectors().col(kept[r]).transpose() / std::sqrt(eig.eigenvalues()[kept[r]]);
  const Eigen::MatrixXd mapT = (w * higher).transpose();  // (K1-1) x rank, contiguous columns
  const int rank = out.rank;
  if (distances.size() != static_cast<std::size_t>(samples_))
    distances.resize(static_cast<std::size_t>(samples_));
  auto fill = [&](long begin, long end) {
    for (long i = begin; i < end; ++i) {
      const double* phi = phi_.data() + i * k1 + 1;
      double d2 = 0.0;
      for (int r = 0; r < rank; ++r) {
        const double* m = mapT.data() + r * (k1 - 1);
        double e = 0.0;
        for (int j = 0; j < k1 - 1; ++j) e += m[j] * phi[j];
        d2 += e * e;
      }
      distances[static_cast<std::size_t>(i)] = d2;
    }
  };
  if (parallelSamples)
    tbb::parallel_for(tbb::blocked_range<long>(0, samples_, 8192),
                      [&](const tbb::blocked_range<long>& r) { fill(r.begin(), r.end()); });
  else
    fill(0, samples_);
  out.quantile = sampleQuantile(distances, probability, confidence);
  return out;
}

void MonteCarloScaling::compute(const ddp::GpcSystem& system, const std::vector<int>& positions,
                                const ddp::ConstMatrixRef& states, double probability,
                                ddp::VectorRef s) {
  const auto knots = static_cast<std::size_t>(states.cols());
  last_.resize(knots);
  if (parallel_) {
    // Knots in parallel, each with a thread's own distance buffer: every knot's result depends
    // on its own data only, so the outcome is the same for any thread count.
    tbb::enumerable_thread_specific<std::vector<double>> buffers;
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, knots), [&](const tbb::blocked_range<std::size_t>& r) {
          auto& buffer = buffers.local();
          for (std::size_t k = r.begin(); k != r.end(); ++k)
            last_[k] = estimateInto(system, positions, states.col(static_cast<Eigen::Index>(k)),
                                    probability, 0.95, buffer, false);
        });
  } else {
    for (std::size_t k = 0; k < knots; ++k)
      last_[k] = estimateInto(system, positions, states.col(static_cast<Eigen::Index>(k)),
                              probability, 0.95, distances_, false);
  }
  for (std::size_t k = 0; k < knots; ++k) s[static_cast<Eigen::Index>(k)] = last_[k].quantile.value;
}

}  // namespace gpcddp::montecarlo
