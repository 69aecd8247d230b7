#include "gpcddp/montecarlo/monte_carlo_scaling.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

#include "gpcddp/montecarlo/random_stream.hpp"
#include "gpcddp/montecarlo/scrambled_sobol.hpp"

namespace gpcddp::montecarlo {

struct MonteCarloScaling::Form {
  int rank = 0;
  Eigen::MatrixXd mapT;  // (K1-1) x rank: D = |mapT^T Phi_h|^2
  Eigen::MatrixXd F;     // (K1-1) x (K1-1): mapT mapT^T
};

namespace {

void checkOptions(const MonteCarloScalingOptions& o) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("MonteCarloScaling: " + what);
  };
  if (o.samples < 10) fail("samples " + std::to_string(o.samples) + " must be >= 10");
  if (o.sampling == GermSampling::ScrambledSobol) {
    if (o.randomizations < 2)
      fail("randomizations " + std::to_string(o.randomizations) + " must be >= 2");
    const long m = o.samples / o.randomizations;
    if (o.samples % o.randomizations != 0 || !isPowerOfTwo(m) || m < 16)
      fail("samples / randomizations = " + std::to_string(o.samples) + " / " +
           std::to_string(o.randomizations) + " must be a power of two >= 16");
  }
  if (!(o.reuseTolerance >= 0.0 && o.reuseTolerance < 1.0))
    fail("reuse tolerance must be in [0, 1)");
  if (o.reuseGenerations < 1 || o.reuseGenerations > 16)
    fail("reuse generations " + std::to_string(o.reuseGenerations) + " must be in [1, 16]");
  if (!(o.varianceFloor >= 0.0 && o.varianceFloor <= 1.0)) fail("variance floor must be in [0, 1]");
  if (!(o.confidence > 0.0 && o.confidence < 1.0)) fail("confidence must be in (0, 1)");
}

long pooledRank(long m, double p) {
  return std::clamp(static_cast<long>(std::ceil(p * static_cast<double>(m) - 1e-9)), 1L, m);
}

}  // namespace

MonteCarloScaling::MonteCarloScaling(const ddp::GpcSystem& system,
                                     const MonteCarloScalingOptions& options, std::uint64_t seed)
    : options_(options) {
  checkOptions(options_);
  generations_.resize(static_cast<std::size_t>(options_.reuseGenerations) + 1);
  drawGerms(system, seed);
}

MonteCarloScaling::MonteCarloScaling(const ddp::GpcSystem& system, long samples, std::uint64_t seed,
                                     bool parallel) {
  options_.samples = samples;
  options_.sampling = GermSampling::Random;
  options_.parallel = parallel;
  checkOptions(options_);
  generations_.resize(static_cast<std::size_t>(options_.reuseGenerations) + 1);
  drawGerms(system, seed);
}

MonteCarloScaling::MonteCarloScaling(const MonteCarloScaling& germs,
                                     const MonteCarloScalingOptions& options)
    : options_(options), phiTable_(germs.phiTable_) {
  checkOptions(options_);
  if (!germs.sharesGermsWith(options))
    throw std::invalid_argument(
        "MonteCarloScaling: sharing germs needs the same samples, sampling and randomizations");
  generations_.resize(static_cast<std::size_t>(options_.reuseGenerations) + 1);
  scratch_.distances.resize(static_cast<std::size_t>(options_.samples));
}

bool MonteCarloScaling::sharesGermsWith(const MonteCarloScalingOptions& options) const {
  return options.samples == options_.samples && options.sampling == options_.sampling &&
         (options.sampling != GermSampling::ScrambledSobol ||
          options.randomizations == options_.randomizations);
}

void MonteCarloScaling::drawGerms(const ddp::GpcSystem& system, std::uint64_t seed) {
  const int d = system.germDimension(), k1 = system.terms();
  const long samples = options_.samples;
  auto table = std::make_shared<Eigen::MatrixXd>(samples, k1 - 1);
  Eigen::MatrixXd& phi = *table;
  phiTable_ = table;
  std::vector<uq::RandomVariable> germs;
  for (const auto& p : system.parameters()) germs.push_back(p);
  for (const auto& s : system.initialStates()) germs.push_back(s.variable);
  scratch_.distances.resize(static_cast<std::size_t>(samples));
  auto tabulate = [&](long i, const Eigen::VectorXd& xi, Eigen::VectorXd& column) {
    system.basis().evaluate(xi, column);
    phi.row(i) = column.tail(k1 - 1).transpose();
  };
  if (options_.sampling == GermSampling::ScrambledSobol) {
    const long m = samples / options_.randomizations;
    auto fill = [&](int begin, int end) {
      Eigen::VectorXd xi(d), column(k1);
      for (int r = begin; r < end; ++r) {
        const ScrambledSobol net(d, m, seed, static_cast<std::uint64_t>(r));
        for (long t = 0; t < m; ++t) {
          for (int j = 0; j < d; ++j) xi[j] = germs[j].germQuantile(net.uniforms()(j, t));
          tabulate(r * m + t, xi, column);
        }
      }
    };
    if (options_.parallel)
      tbb::parallel_for(tbb::blocked_range<int>(0, options_.randomizations),
                        [&](const tbb::blocked_range<int>& r) { fill(r.begin(), r.end()); });
    else
      fill(0, options_.randomizations);
    return;
  }
  auto fill = [&](long begin, long end) {
    Eigen::VectorXd xi(d), column(k1);
    for (long i = begin; i < end; ++i) {
      RandomStream stream(seed, static_cast<std::uint64_t>(i), StreamPurpose::Germs);
      for (int j = 0; j < d; ++j) xi[j] = germs[j].sampleGerm(stream);
      tabulate(i, xi, column);
    }
  };
  if (options_.parallel)
    tbb::parallel_for(tbb::blocked_range<long>(0, samples, 4096),
                      [&](const tbb::blocked_range<long>& r) { fill(r.begin(), r.end()); });
  else
    fill(0, samples);
}

MonteCarloScaling::Form MonteCarloScaling::formOf(
    const ddp::GpcSystem& system, const std::vector<int>& positions,
    const Eigen::Ref<const Eigen::VectorXd>& X) const {
  const int dim = static_cast<int>(positions.size()), k1 = system.terms();
  if (dim < 1 || dim > 3) throw std::invalid_argument("MonteCarloScaling: need 1 to 3 positions");
  if (phiTable_->cols() != k1 - 1)
    throw std::invalid_argument("MonteCarloScaling: system differs from construction");
  // Position coefficients Z (dim x K1), covariance, whitening W (rank x dim) from the
  // pseudo-inverse: D = |W (z - zbar)|^2 with z - zbar = Z_{:,1:} Phi_{1:}.
  Eigen::MatrixXd higher(dim, k1 - 1);
  for (int a = 0; a < dim; ++a)
    for (int j = 1; j < k1; ++j) higher(a, j - 1) = X[system.index(positions[a], j)];
  const Eigen::MatrixXd sigma =
      higher * system.basis().norms().tail(k1 - 1).asDiagonal() * higher.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(sigma);
  double lambdaMax = std::max(0.0, eig.eigenvalues()[dim - 1]);
  double magnitude = 0.0;
  for (int a = 0; a < dim; ++a)
    magnitude = std::max(magnitude, std::abs(X[system.index(positions[a], 0)]));
  // A spread at the rounding level of the mean is no uncertainty (header: singular Sigma).
  if (ddp::GpcSystem::isRoundingSpread(lambdaMax, magnitude)) lambdaMax = 0.0;
  std::vector<int> kept;
  for (int a = 0; a < dim; ++a)
    if (lambdaMax > 0.0 && eig.eigenvalues()[a] > relativeRankTolerance * lambdaMax)
      kept.push_back(a);
  Form form;
  form.rank = static_cast<int>(kept.size());
  if (form.rank == 0) {
    form.F = Eigen::MatrixXd::Zero(k1 - 1, k1 - 1);
    return form;
  }
  // Floored whitening (header: variance floor).
  const double floor = options_.varianceFloor;
  Eigen::MatrixXd w(form.rank, dim);
  for (int r = 0; r < form.rank; ++r)
    w.row(r) = eig.eigenvectors().col(kept[r]).transpose() *
               std::sqrt(flooredWeight(eig.eigenvalues()[kept[r]], lambdaMax, floor));
  form.mapT = (w * higher).transpose();  // contiguous columns
  form.F = form.mapT * form.mapT.transpose();
  return form;
}

namespace {

// D_i = sum_r (sum_j mapT(j, r) Phi_j(xi_i))^2 for samples [begin, end), in blocks whose partial
// sums stay in L1: each basis column is one contiguous axpy that vectorizes across samples.
void distances(const Eigen::MatrixXd& phi, const Eigen::MatrixXd& mapT, long begin, long end,
               double* d) {
  constexpr long kBlock = 256;
  const long samples = phi.rows();
  const int terms = static_cast<int>(phi.cols()), rank = static_cast<int>(mapT.cols());
  double e[kBlock];
  for (long b0 = begin; b0 < end; b0 += kBlock) {
    const long len = std::min(kBlock, end - b0);
    double* out = d + b0;
    for (long i = 0; i < len; ++i) out[i] = 0.0;
    for (int r = 0; r < rank; ++r) {
      for (long i = 0; i < len; ++i) e[i] = 0.0;
      for (int j = 0; j < terms; ++j) {
        const double m = mapT(j, r);
        const double* column = phi.data() + static_cast<long>(j) * samples + b0;
        for (long i = 0; i < len; ++i) e[i] += m * column[i];
      }
      for (long i = 0; i < len; ++i) out[i] += e[i] * e[i];
    }
  }
}

// The k-th smallest (1-based) of values. A guess g > 0 of it (the knot's previous estimate)
// brackets it in [g (1 - w), g (1 + w)]: one pass counts the values below and above, and only
// the few inside are gathered and selected from. A bracket that misses moves to the side the
// counts point to, four times as wide, up to three times (a neighbour's shape or a new plan's
// moves s by more than w); then the full selection. The result is the exact order statistic
// either way.
double select(std::vector<double>& values, long k, double guess, std::vector<double>& inside) {
  constexpr double kBracket = 0.05;
  if (guess > 0.0) {
    double lo = guess * (1.0 - kBracket), hi = guess * (1.0 + kBracket), width = hi - lo;
    for (int attempt = 0; attempt < 3; ++attempt) {
      long below = 0, above = 0;
      for (double v : values) {  // counts only: vectorizes
        below += v < lo;
        above += v > hi;
      }
      const long n = static_cast<long>(values.size()) - below - above, rank = k - below;
      if (rank >= 1 && rank <= n) {  // the k-th lies inside: gather the few there, select
        inside.clear();
        for (double v : values)
          if (v >= lo && v <= hi) inside.push_back(v);
        std::nth_element(inside.begin(), inside.begin() + (rank - 1), inside.end());
        return inside[static_cast<std::size_t>(rank - 1)];
      }
      width *= 4.0;
      if (rank < 1) {
        hi = lo;
        lo = std::max(0.0, lo - width);
      } else {
        lo = hi;
        hi += width;
      }
    }
  }
  std::nth_element(values.begin(), values.begin() + (k - 1), values.end());
  return values[static_cast<std::size_t>(k - 1)];
}

}  // namespace

ScalingEstimate MonteCarloScaling::estimateForm(const Form& form, double probability,
                                                bool withInterval, Scratch& scratch,
                                                bool parallelSamples, double guess) const {
  std::vector<double>& distances = scratch.distances;
  ScalingEstimate out;
  out.rank = form.rank;
  if (form.rank == 0) return out;  // Sigma = 0: every sample sits at the mean, s(p) = 0
  out.gaussian = ddp::GaussianScaling::chiSquareQuantile(probability, form.rank);
  const long samples = options_.samples;
  if (distances.size() != static_cast<std::size_t>(samples))
    distances.resize(static_cast<std::size_t>(samples));
  // The whitened map's gamma-weighted row norms are at most 1, so with finite germs every D is
  // finite when the map is.
  if (!form.mapT.allFinite())
    throw std::invalid_argument("MonteCarloScaling: non-finite coefficients");
  auto fill = [&](long begin, long end) {
    montecarlo::distances(*phiTable_, form.mapT, begin, end, distances.data());
  };
  if (parallelSamples)
    tbb::parallel_for(tbb::blocked_range<long>(0, samples, 8192),
                      [&](const tbb::blocked_range<long>& r) { fill(r.begin(), r.end()); });
  else
    fill(0, samples);

  const long k = pooledRank(samples, probability);
  if (!withInterval) {
    out.quantile.value = out.quantile.lower = out.quantile.upper =
        select(distances, k, guess, scratch.inside);
    return out;
  }
  if (options_.sampling == GermSampling::Random) {
    out.quantile = sampleQuantile(distances, probability, options_.confidence);
    return out;
  }
  // Randomized QMC: the quantile of each randomization's block (selections inside a block keep
  // the pooled multiset), then the pooled one; the interval from the blocks' spread.
  const int R = options_.randomizations;
  const long m = samples / R, km = pooledRank(m, probability);
  double qsum = 0.0, qsum2 = 0.0;
  for (int r = 0; r < R; ++r) {
    const auto first = distances.begin() + r * m;
    std::nth_element(first, first + (km - 1), first + m);
    const double q = *(first + (km - 1));
    qsum += q;
    qsum2 += q * q;
  }
  std::nth_element(distances.begin(), distances.begin() + (k - 1), distances.end());
  out.quantile.value = distances[static_cast<std::size_t>(k - 1)];
  const double mean = qsum / R, var = std::max(0.0, (qsum2 - R * mean * mean) / (R - 1));
  const boost::math::students_t t(R - 1);
  const double half =
      boost::math::quantile(t, 0.5 * (1.0 + options_.confidence)) * std::sqrt(var / R);
  out.quantile.lower = std::max(0.0, out.quantile.value - half);
  out.quantile.upper = out.quantile.value + half;
  return out;
}

ScalingEstimate MonteCarloScaling::estimate(const ddp::GpcSystem& system,
                                            const std::vector<int>& positions,
                                            const Eigen::Ref<const Eigen::VectorXd>& X,
                                            double probability) {
  return estimateForm(formOf(system, positions, X), probability, true, scratch_, options_.parallel);
}

void MonteCarloScaling::compute(const ddp::GpcSystem& system, const std::vector<int>& positions,
                                const ddp::ConstMatrixRef& states, double probability,
                                ddp::VectorRef s) {
  const auto knots = static_cast<std::size_t>(states.cols());
  // This refresh overwrites the oldest slot; the others, newest first, are the references.
  const std::size_t slots = generations_.size(), write = (newest_ + 1) % slots;
  std::vector<const Generation*> references;
  for (std::size_t g = 0; g + 1 < slots; ++g) {
    const Generation& ref = generations_[(newest_ + slots - g) % slots];
    if (ref.estimates.size() == knots) references.push_back(&ref);
  }
  Generation& out = generations_[write];
  out.estimates.resize(knots);
  out.forms.resize(knots);
  const double tol = options_.reuseTolerance;
  auto atKnot = [&](std::size_t k, Scratch& buffer) {
    const Form form = formOf(system, positions, states.col(static_cast<Eigen::Index>(k)));
    // Candidates: this knot's earlier estimates, and its neighbours' (a receding horizon shifts
    // the trajectory by one knot per cycle; F, being whitened, depends on the shape of the
    // spread, not on its size).
    if (tol > 0.0)
      for (const Generation* ref : references)
        for (const std::size_t c : {k, k + 1, k - 1}) {
          if (c >= knots) continue;  // k - 1 wraps for k = 0
          if (c != k && !options_.reuseNeighbours) continue;
          const Eigen::MatrixXd& cached = ref->forms[c];
          if (cached.size() == form.F.size() && ref->estimates[c].rank == form.rank &&
              (form.F - cached).norm() <= tol * cached.norm()) {
            out.estimates[k] = ref->estimates[c];
            out.estimates[k].reused = true;
            out.forms[k] = cached;  // the reference stays the estimated form: no drift
            return;
          }
        }
    const ScalingEstimate* last = references.empty() ? nullptr : &references.front()->estimates[k];
    const double guess = last && last->rank == form.rank ? last->quantile.value : 0.0;
    out.estimates[k] = estimateForm(form, probability, computeIntervals, buffer, false, guess);
    out.forms[k] = form.F;
  };
  if (options_.parallel) {
    // Knots in parallel, each with a thread's own distance buffer: every knot reads earlier
    // refreshes only and writes its own slot, so the outcome is the same for any thread count.
    tbb::enumerable_thread_specific<Scratch> buffers;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, knots),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        auto& buffer = buffers.local();
                        for (std::size_t k = r.begin(); k != r.end(); ++k) atKnot(k, buffer);
                      });
  } else {
    for (std::size_t k = 0; k < knots; ++k) atKnot(k, scratch_);
  }
  newest_ = write;
  for (std::size_t k = 0; k < knots; ++k) {
    s[static_cast<Eigen::Index>(k)] = out.estimates[k].quantile.value;
    if (out.estimates[k].reused)
      ++reused_;
    else
      ++estimated_;
  }
}

}  // namespace gpcddp::montecarlo
