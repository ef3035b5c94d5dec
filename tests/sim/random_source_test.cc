#include "sim/random_source.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace skyshield::sim {
namespace {

TEST(SplitMix64Test, MatchesTheReferenceSequenceForSeedZero) {
  // The first outputs of Vigna's reference splitmix64.c started at state 0.
  EXPECT_EQ(SplitMix64(0, 0), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(SplitMix64(0, 1), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(SplitMix64(0, 2), 0x06C45D188009454FULL);
}

TEST(SplitMix64Test, StreamsDiffer) {
  EXPECT_NE(SplitMix64(7, 0), SplitMix64(7, 1));
  EXPECT_NE(SplitMix64(7, 0), SplitMix64(8, 0));
}

TEST(GaussianSourceTest, SameSeedSameSequenceOtherSeedOther) {
  GaussianSource a(42), b(42), c(43);
  int differ = 0;
  for (int i = 0; i < 1000; ++i) {
    const double x = a.Next();
    EXPECT_EQ(x, b.Next());
    if (x != c.Next()) ++differ;
  }
  EXPECT_EQ(differ, 1000);
}

TEST(GaussianSourceTest, MomentsAndOneSigmaMassOfAStandardNormal) {
  GaussianSource g(2024);
  const int n = 400000;
  double sum = 0.0, sum2 = 0.0, sum4 = 0.0;
  int within_one = 0;
  for (int i = 0; i < n; ++i) {
    const double x = g.Next();
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    if (std::abs(x) <= 1.0) ++within_one;
  }
  // Standard errors: mean 1/√n = 0.0016, variance √(2/n) = 0.0022, kurtosis ≈ √(96/n) = 0.015.
  EXPECT_NEAR(sum / n, 0.0, 0.008);
  EXPECT_NEAR(sum2 / n, 1.0, 0.011);
  EXPECT_NEAR(sum4 / n, 3.0, 0.08);
  EXPECT_NEAR(static_cast<double>(within_one) / n, 0.682689, 0.004);
}

}  // namespace
}  // namespace skyshield::sim
