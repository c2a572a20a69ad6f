#include "nbv/core/internal/splitmix64.h"

#include <cstdint>
#include <cmath>
#include <concepts>
#include <random>

#include <gtest/gtest.h>

namespace nbv::internal {
namespace {

static_assert(std::uniform_random_bit_generator<SplitMix64Engine>);

TEST(SplitMix64Engine, IsTheReferenceSplitMix64Sequence) {
  // The first outputs of Vigna's splitmix64.c seeded with 0 (the seeding values of
  // xoshiro's reference code).
  SplitMix64Engine e(0);
  EXPECT_EQ(e(), 0xe220a8397b1dcdafull);
  EXPECT_EQ(e(), 0x6e789e6aa1b965f4ull);
  EXPECT_EQ(e(), 0x06c45d188009454full);
  // A seed is a starting state: seeding with the state after one step continues the stream.
  SplitMix64Engine a(12345), b(12345 + 0x9e3779b97f4a7c15ull);
  a();
  for (int k = 0; k < 5; ++k) EXPECT_EQ(a(), b());
}

TEST(SplitMix64Engine, DrawsBernoulliTrialsAtTheirProbability) {
  // A draw below P_d * 2^64 is a detection (as F2 draws them): over 200000 draws the
  // frequency is P_d within 5 standard deviations.
  SplitMix64Engine e(7);
  for (const double p : {0.05, 0.5, 0.875}) {
    const auto threshold = static_cast<std::uint64_t>(std::ldexp(p, 64));
    const int n = 200000;
    int hits = 0;
    for (int k = 0; k < n; ++k) hits += e() < threshold ? 1 : 0;
    EXPECT_NEAR(static_cast<double>(hits) / n, p, 5.0 * std::sqrt(p * (1 - p) / n)) << p;
  }
}

}  // namespace
}  // namespace nbv::internal
