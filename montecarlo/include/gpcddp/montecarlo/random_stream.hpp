#pragma once
// Reproducible parallel random streams.
//
// Scheme: the stream of sample i in a run with seed S is a xoshiro256** generator whose 256-bit
// state is filled by SplitMix64 started at mix(S, i) = splitmix64(S ^ splitmix64(i + c)), c a
// constant. The stream depends only on (S, i, purpose), never on which thread or TBB chunk runs
// sample i, so every result is bitwise identical for any thread count and partitioning.
// xoshiro256** (Blackman & Vigna) passes BigCrush; SplitMix64 decorrelates neighbouring (S, i).
// Distributions are Boost.Random's (platform-independent algorithms).

#include <cstdint>
#include <limits>

namespace gpcddp::montecarlo {

inline std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Distinguishes independent uses of one seed (parameters of realizations, germs of s(p), ...);
/// the stream of (index, purpose) is keyed by index * kStreamPurposes + purpose.
enum class StreamPurpose : std::uint64_t {
  Germs = 1,
  Realizations = 2,
  Noise = 3,
  Perturbations = 4,  ///< of initial controls (apps/tools/solver_convergence)
  Layouts = 5,        ///< of generated scenario layouts (apps layout generator)
  Scrambles = 6,      ///< of randomized quasi-Monte Carlo point sets (ScrambledSobol)
  InitialStates = 7   ///< of realizations' uncertain initial states (sampleInitialState)
};
inline constexpr std::uint64_t kStreamPurposes = 8;

class RandomStream {
 public:
  using result_type = std::uint64_t;

  RandomStream(std::uint64_t seed, std::uint64_t index,
               StreamPurpose purpose = StreamPurpose::Germs) {
    std::uint64_t i =
        index * kStreamPurposes + static_cast<std::uint64_t>(purpose) + 0x632BE59BD9B4E019ull;
    std::uint64_t mix = seed ^ splitmix64(i);
    std::uint64_t sm = splitmix64(mix);
    for (auto& s : s_) s = splitmix64(sm);
  }

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }

  result_type operator()() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

}  // namespace gpcddp::montecarlo
