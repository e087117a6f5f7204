// Random streams: one documented generator and our own distributions, so that the same seed
// gives the same numbers on every compiler, library and machine (std::*_distribution does not).
#pragma once

#include <array>
#include <cstdint>

namespace sigel {

// --- seeding ----------------------------------------------------------------

// SplitMix64 (Steele, Lea, Flood 2014): advances `state` by the golden gamma and returns the
// mixed value; used to expand one 64-bit seed into a generator state
std::uint64_t SplitMix64(std::uint64_t& state);

// --- the generator ----------------------------------------------------------

// xoshiro256** 1.0 (Blackman, Vigna 2018), state seeded by four SplitMix64 outputs of the seed.
// Distributions:
//  - Below(n): uniform in [0, n) by Lemire's multiply-shift with rejection (exact, unbiased);
//  - Uniform(lo, hi): lo + Below(hi - lo + 1), inclusive bounds;
//  - Unit(): the top 53 bits as a double in [0, 1).
class Rng {
 public:
  using State = std::array<std::uint64_t, 4>;

  explicit Rng(std::uint64_t seed);
  static Rng FromState(const State& state);

  std::uint64_t Next();
  std::uint64_t Below(std::uint64_t n);
  std::int64_t Uniform(std::int64_t lo, std::int64_t hi);
  double Unit();

  const State& state() const { return s_; }
  bool operator==(const Rng&) const = default;

 private:
  Rng() = default;
  State s_{};
};

}  // namespace sigel
