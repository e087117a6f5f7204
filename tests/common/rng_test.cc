#include "sigel/common/rng.h"

#include <array>
#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

namespace sigel {
namespace {

TEST(SplitMix64, MatchesTheReferenceSequence) {
  // published first outputs of splitmix64.c for seed 0
  std::uint64_t state = 0;
  EXPECT_EQ(SplitMix64(state), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(SplitMix64(state), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(SplitMix64(state), 0x06c45d188009454fULL);
}

TEST(Rng, XoshiroSequenceIsPinned) {
  // values from an independent implementation of xoshiro256** seeded by SplitMix64(42)
  Rng rng(42);
  EXPECT_EQ(rng.Next(), 0x15780b2e0c2ec716ULL);
  EXPECT_EQ(rng.Next(), 0x6104d9866d113a7eULL);
  EXPECT_EQ(rng.Next(), 0xae17533239e499a1ULL);
  EXPECT_EQ(rng.Next(), 0xecb8ad4703b360a1ULL);
  EXPECT_EQ(rng.Next(), 0xfde6dc7fe2ec5e64ULL);
}

TEST(Rng, StateRoundTripContinuesTheStream) {
  Rng a(7);
  for (int i = 0; i < 10; ++i) a.Next();
  Rng b = Rng::FromState(a.state());
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.Next(), b.Next());
  EXPECT_EQ(a, b);
}

TEST(Rng, BelowIsUnbiasedAndInRange) {
  Rng rng(1);
  std::array<int, 3> counts{};
  constexpr int kDraws = 300000;
  for (int i = 0; i < kDraws; ++i) {
    const std::uint64_t v = rng.Below(3);
    ASSERT_LT(v, 3u);
    ++counts[v];
  }
  for (int c : counts) EXPECT_NEAR(c, kDraws / 3, 1500);  // about 5.8 standard deviations
  EXPECT_EQ(rng.Below(1), 0u);
}

TEST(Rng, UniformCoversBothInclusiveBounds) {
  Rng rng(2);
  bool lo = false;
  bool hi = false;
  for (int i = 0; i < 10000; ++i) {
    const std::int64_t v = rng.Uniform(-3, 3);
    ASSERT_GE(v, -3);
    ASSERT_LE(v, 3);
    lo |= v == -3;
    hi |= v == 3;
  }
  EXPECT_TRUE(lo && hi);
  EXPECT_EQ(rng.Uniform(5, 5), 5);
  // the full 64-bit range must not overflow
  const auto min = std::numeric_limits<std::int64_t>::min();
  const auto max = std::numeric_limits<std::int64_t>::max();
  for (int i = 0; i < 100; ++i) {
    const std::int64_t v = rng.Uniform(min, max);
    EXPECT_TRUE(v >= min && v <= max);
  }
}

TEST(Rng, UnitIsInHalfOpenInterval) {
  Rng rng(3);
  double sum = 0;
  for (int i = 0; i < 100000; ++i) {
    const double u = rng.Unit();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 100000, 0.5, 0.01);
}

}  // namespace
}  // namespace sigel
