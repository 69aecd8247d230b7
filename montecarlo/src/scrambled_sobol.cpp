#include "gpcddp/montecarlo/scrambled_sobol.hpp"

#include <boost/random/sobol.hpp>
#include <stdexcept>
#include <string>

#include "gpcddp/montecarlo/random_stream.hpp"

namespace gpcddp::montecarlo {

bool isPowerOfTwo(long m) {
  return m >= 1 && (m & (m - 1)) == 0;
}

namespace {

std::uint32_t reverseBits(std::uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
  x = ((x >> 8) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8);
  return (x >> 16) | (x << 16);
}

// Owen's nested uniform scrambling in the hash-based form of Burley (2020, "Practical hash-based
// Owen scrambling", after Laine & Karras): on the bit-reversed value, x += seed and then
// x ^= x * c for even constants c flips each bit depending only on the bits below it, i.e. on
// the more significant digits of the original value, which is what a nested scramble does. It
// keeps the net property and reaches the error rate of Owen scrambling for non-smooth
// integrands such as the quantile's indicator (about 2.5x smaller than a linear scramble here).
std::uint32_t owenScramble(std::uint32_t x, std::uint32_t seed) {
  x = reverseBits(x);
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return reverseBits(x);
}

}  // namespace

ScrambledSobol::ScrambledSobol(int dimension, long points, std::uint64_t seed,
                               std::uint64_t randomization)
    : dimension_(dimension), points_(points) {
  if (dimension < 1 || dimension > 1000)
    throw std::invalid_argument("ScrambledSobol: dimension " + std::to_string(dimension) +
                                " is out of range [1, 1000]");
  if (!isPowerOfTwo(points) || points > (1L << 31))
    throw std::invalid_argument("ScrambledSobol: points " + std::to_string(points) +
                                " must be a power of two in [1, 2^31]");
  RandomStream stream(seed, randomization, StreamPurpose::Scrambles);
  std::vector<std::uint32_t> scrambles(static_cast<std::size_t>(dimension));
  for (auto& s : scrambles) s = static_cast<std::uint32_t>(stream() >> 32);
  uniforms_.resize(dimension, points);
  // Boost's engine starts at the sequence's second point; the first is the origin.
  boost::random::sobol_engine<std::uint32_t, 32> sobol(static_cast<std::size_t>(dimension));
  constexpr double kCell = 1.0 / 4294967296.0;  // 2^-32
  for (long i = 0; i < points; ++i)
    for (int j = 0; j < dimension; ++j) {
      const std::uint32_t x = i == 0 ? 0u : sobol();
      const std::uint32_t y = owenScramble(x, scrambles[static_cast<std::size_t>(j)]);
      uniforms_(j, i) = (static_cast<double>(y) + 0.5) * kCell;
    }
}

}  // namespace gpcddp::montecarlo
