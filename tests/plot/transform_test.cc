#include "plot/transform.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace skyshield::plot {
namespace {

TEST(DataToPixel, CornersMapYUp) {
  const DataToPixel t(DataRange{0, 10}, DataRange{-1, 1}, PixelRect{50, 20, 200, 100});
  EXPECT_DOUBLE_EQ(t.X(0), 50);
  EXPECT_DOUBLE_EQ(t.X(10), 250);
  EXPECT_DOUBLE_EQ(t.Y(-1), 120);  // y.min at the bottom edge
  EXPECT_DOUBLE_EQ(t.Y(1), 20);    // y.max at the top edge
  EXPECT_DOUBLE_EQ(t.X(5), 150);
  EXPECT_DOUBLE_EQ(t.Y(0), 70);
  EXPECT_DOUBLE_EQ(t.x_scale(), 20);
  EXPECT_DOUBLE_EQ(t.y_scale(), 50);
}

TEST(DataToPixel, ThrowsOnBadRange) {
  EXPECT_THROW(DataToPixel(DataRange{1, 1}, DataRange{0, 1}, PixelRect{0, 0, 10, 10}), std::invalid_argument);
  EXPECT_THROW(DataToPixel(DataRange{0, 1}, DataRange{0, std::nan("")}, PixelRect{0, 0, 10, 10}),
               std::invalid_argument);
}

TEST(DataToPixel, ThrowsOnEmptyArea) {
  EXPECT_THROW(DataToPixel(DataRange{0, 1}, DataRange{0, 1}, PixelRect{0, 0, 0, 10}), std::invalid_argument);
}

TEST(PaddedRange, PadsAndWidensDegenerateRanges) {
  const DataRange r = PaddedRange(0, 10, 0.05);
  EXPECT_DOUBLE_EQ(r.min, -0.5);
  EXPECT_DOUBLE_EQ(r.max, 10.5);
  const DataRange one = PaddedRange(5, 5, 0.05);
  EXPECT_DOUBLE_EQ(one.min, 4.5);
  EXPECT_DOUBLE_EQ(one.max, 5.5);
  const DataRange zero = PaddedRange(0, 0, 0.05);
  EXPECT_DOUBLE_EQ(zero.min, -1);
  EXPECT_DOUBLE_EQ(zero.max, 1);
  const DataRange big = PaddedRange(1e12, 1e12, 0.05);
  EXPECT_GT(big.max, big.min);
}

TEST(PaddedRange, ThrowsOnReversedOrNonFinite) {
  EXPECT_THROW(PaddedRange(2, 1, 0.05), std::invalid_argument);
  EXPECT_THROW(PaddedRange(std::nan(""), 1, 0.05), std::invalid_argument);
}

TEST(PaddedRange, ThrowsOnNegativePad) { EXPECT_THROW(PaddedRange(0, 1, -0.1), std::invalid_argument); }

/// After EqualizeAspect both axes have the same pixels per unit and each range still contains the original.
TEST(EqualizeAspect, EqualScalesAndContainsOriginalRanges) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.1, 100.0);
  for (int trial = 0; trial < 200; ++trial) {
    const DataRange x0{-u(rng), u(rng)}, y0{-u(rng), u(rng)};
    const PixelRect area{10, 10, u(rng) * 10, u(rng) * 10};
    DataRange x = x0, y = y0;
    EqualizeAspect(x, y, area);
    const DataToPixel t(x, y, area);
    EXPECT_NEAR(t.x_scale(), t.y_scale(), 1e-9 * t.x_scale());
    EXPECT_LE(x.min, x0.min + 1e-9);
    EXPECT_GE(x.max, x0.max - 1e-9);
    EXPECT_LE(y.min, y0.min + 1e-9);
    EXPECT_GE(y.max, y0.max - 1e-9);
  }
}

TEST(EqualizeAspect, ThrowsOnBadInput) {
  DataRange x{0, 0}, y{0, 1};
  EXPECT_THROW(EqualizeAspect(x, y, PixelRect{0, 0, 10, 10}), std::invalid_argument);
  DataRange x2{0, 1};
  EXPECT_THROW(EqualizeAspect(x2, y, PixelRect{0, 0, 10, -1}), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::plot
