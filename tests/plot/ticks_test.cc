#include "plot/ticks.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace skyshield::plot {
namespace {

using ::testing::ElementsAre;

TEST(NiceNumber, RoundsToNearestOneTwoFive) {
  EXPECT_DOUBLE_EQ(NiceNumber(1.2, true), 1.0);
  EXPECT_DOUBLE_EQ(NiceNumber(1.6, true), 2.0);
  EXPECT_DOUBLE_EQ(NiceNumber(3.2, true), 5.0);
  EXPECT_DOUBLE_EQ(NiceNumber(7.5, true), 10.0);
  EXPECT_DOUBLE_EQ(NiceNumber(0.025, true), 0.02);
  EXPECT_DOUBLE_EQ(NiceNumber(420.0, true), 500.0);
}

TEST(NiceNumber, CeilingIsSmallestNiceAtLeastX) {
  EXPECT_DOUBLE_EQ(NiceNumber(1.0, false), 1.0);
  EXPECT_DOUBLE_EQ(NiceNumber(1.01, false), 2.0);
  EXPECT_DOUBLE_EQ(NiceNumber(2.5, false), 5.0);
  EXPECT_DOUBLE_EQ(NiceNumber(5.5, false), 10.0);
  EXPECT_DOUBLE_EQ(NiceNumber(0.0031, false), 0.005);
}

TEST(NiceNumber, ThrowsOnNonPositiveOrNonFinite) {
  EXPECT_THROW(NiceNumber(0.0, true), std::invalid_argument);
  EXPECT_THROW(NiceNumber(-1.0, false), std::invalid_argument);
  EXPECT_THROW(NiceNumber(std::numeric_limits<double>::infinity(), true), std::invalid_argument);
  EXPECT_THROW(NiceNumber(std::nan(""), true), std::invalid_argument);
}

TEST(NiceTicks, AnalyticCases) {
  // Heckbert 1990 with 6 ticks on [0, 1]: range 1, step nicenum(0.2) = 0.2.
  EXPECT_THAT(NiceTicks(0, 1, 6), ElementsAre(0.0, 0.2, 0.4, 0.6, 0.8, 1.0));
  // 5 allowed: step 0.2 gives 6, so the next 1-2-5 step is used.
  EXPECT_THAT(NiceTicks(0, 1, 5), ElementsAre(0.0, 0.5, 1.0));
  EXPECT_THAT(NiceTicks(0, 100, 11), ElementsAre(0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100));
  EXPECT_THAT(NiceTicks(-1, 1, 5), ElementsAre(-1.0, -0.5, 0.0, 0.5, 1.0));
  // Ticks stay inside the range (tight variant of Heckbert's loose labeling).
  EXPECT_THAT(NiceTicks(-0.05, 1.05, 6), ElementsAre(0.0, 0.2, 0.4, 0.6, 0.8, 1.0));
  EXPECT_THAT(NiceTicks(0, 15000, 8), ElementsAre(0, 2000, 4000, 6000, 8000, 10000, 12000, 14000));
  EXPECT_THAT(NiceTicks(0.1, 0.9, 2), ElementsAre(0.5));  // no 1-2-5 step gives 2 ticks ≤ 2
}

TEST(NiceTicks, ValuesAreTheNearestDoublesToTheDecimals) {
  const std::vector<double> ticks = NiceTicks(0.0, 1.0, 11);
  ASSERT_EQ(ticks.size(), 11u);
  EXPECT_EQ(ticks[3], 0.3);  // not 0.30000000000000004 = 3 * 0.1
  EXPECT_EQ(ticks[7], 0.7);
  const std::vector<double> small = NiceTicks(1e-6, 9e-6, 9);
  for (double v : small) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0e", v);
    EXPECT_EQ(v, std::stod(buf)) << buf;
  }
  EXPECT_FALSE(std::signbit(NiceTicks(-1, 1, 5)[2]));  // +0, not −0
}

/// Property test over random ranges: ticks inside the range, evenly spaced by m·10^e with m ∈ {1, 2, 5}, at most
/// max_ticks of them (at least 2 when max_ticks ≥ 5), and the step is the finest 1-2-5 step that fits.
TEST(NiceTicks, RandomRangesGiveEvenlySpacedOneTwoFiveTicks) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> log_span(-6.0, 7.0);
  std::uniform_real_distribution<double> offset(-5.0, 5.0);
  std::uniform_int_distribution<int> budget(2, 12);
  for (int trial = 0; trial < 2000; ++trial) {
    const double span = std::pow(10.0, log_span(rng));
    const double min = offset(rng) * span;
    const double max = min + span;
    const int max_ticks = budget(rng);
    const std::vector<double> t = NiceTicks(min, max, max_ticks);
    ASSERT_GE(t.size(), 1u);
    ASSERT_LE(static_cast<int>(t.size()), max_ticks);
    for (double v : t) {
      EXPECT_GE(v, min - 1e-9 * span);
      EXPECT_LE(v, max + 1e-9 * span);
    }
    if (t.size() >= 2) {
      const double d = t[1] - t[0];
      const double e = std::floor(std::log10(d) + 1e-9);
      const double m = d / std::pow(10.0, e);
      EXPECT_TRUE(std::fabs(m - 1) < 1e-6 || std::fabs(m - 2) < 1e-6 || std::fabs(m - 5) < 1e-6) << m;
      for (std::size_t i = 1; i < t.size(); ++i) EXPECT_NEAR(t[i] - t[i - 1], d, 1e-6 * d);
      // The finest such step: the next finer one (1 → 0.5, 2 → 1, 5 → 2, times 10^e) gives too many ticks.
      const double finer = std::fabs(m - 5) < 1e-6 ? 0.4 * d : 0.5 * d;
      const double count = std::floor(max / finer + 1e-9) - std::ceil(min / finer - 1e-9) + 1;
      EXPECT_GT(count, max_ticks) << "[" << min << ", " << max << "] " << max_ticks;
    }
    if (max_ticks >= 5) {
      EXPECT_GE(t.size(), 2u) << "[" << min << ", " << max << "] " << max_ticks;
    }
  }
}

TEST(NiceTicks, ThrowsOnNonFiniteRange) {
  EXPECT_THROW(NiceTicks(std::nan(""), 1, 5), std::invalid_argument);
  EXPECT_THROW(NiceTicks(0, std::numeric_limits<double>::infinity(), 5), std::invalid_argument);
}

TEST(NiceTicks, ThrowsOnEmptyOrReversedRange) {
  EXPECT_THROW(NiceTicks(1, 1, 5), std::invalid_argument);
  EXPECT_THROW(NiceTicks(2, 1, 5), std::invalid_argument);
  EXPECT_THROW(NiceTicks(-1.7e308, 1.7e308, 5), std::invalid_argument);  // span overflows
}

TEST(NiceTicks, ThrowsOnTooFewTicks) { EXPECT_THROW(NiceTicks(0, 1, 1), std::invalid_argument); }

TEST(FormatTickLabels, SameDecimalsForAll) {
  EXPECT_THAT(FormatTickLabels(NiceTicks(0, 1, 6)), ElementsAre("0.0", "0.2", "0.4", "0.6", "0.8", "1.0"));
  EXPECT_THAT(FormatTickLabels({0, 0.25, 0.5}), ElementsAre("0.00", "0.25", "0.50"));
  EXPECT_THAT(FormatTickLabels({1000, 1500, 2000}), ElementsAre("1000", "1500", "2000"));
  EXPECT_THAT(FormatTickLabels({0.1 + 0.2}), ElementsAre("0.3"));
}

TEST(FormatTickLabels, TypographicMinusAndNoNegativeZero) {
  EXPECT_THAT(FormatTickLabels({-0.5, -0.0, 0.5}), ElementsAre("\u22120.5", "0.0", "0.5"));
}

TEST(FormatTickLabels, ExponentFormForHugeAndTinyValues) {
  EXPECT_THAT(FormatTickLabels({0, 1e8, 2e8}), ElementsAre("0", "1e+08", "2e+08"));
  EXPECT_THAT(FormatTickLabels({1e-5, 2e-5}), ElementsAre("1e-05", "2e-05"));
  EXPECT_TRUE(FormatTickLabels({}).empty());
}

}  // namespace
}  // namespace skyshield::plot
