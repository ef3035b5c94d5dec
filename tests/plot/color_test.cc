#include "plot/color.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace skyshield::plot {
namespace {

int To255(double c) { return static_cast<int>(std::lround(c * 255.0)); }

void ExpectHex(const Color& c, int r, int g, int b) {
  EXPECT_EQ(To255(c.r), r);
  EXPECT_EQ(To255(c.g), g);
  EXPECT_EQ(To255(c.b), b);
  EXPECT_DOUBLE_EQ(c.a, 1.0);
}

TEST(Viridis, EndpointsAndMiddleMatchThePublishedTable) {
  ExpectHex(Viridis(0.0), 0x44, 0x01, 0x54);  // #440154
  ExpectHex(Viridis(1.0), 0xfd, 0xe7, 0x25);  // #fde725
  ExpectHex(Viridis(0.5), 0x21, 0x91, 0x8c);  // #21918c, matplotlib.cm.viridis(0.5)
  // matplotlib's table entry 0, digit for digit.
  EXPECT_DOUBLE_EQ(Viridis(0.0).r, 0.267004);
  EXPECT_DOUBLE_EQ(Viridis(0.0).g, 0.004874);
  EXPECT_DOUBLE_EQ(Viridis(0.0).b, 0.329415);
}

TEST(Viridis, ClampsOutsideZeroOne) {
  ExpectHex(Viridis(-3.0), 0x44, 0x01, 0x54);
  ExpectHex(Viridis(7.0), 0xfd, 0xe7, 0x25);
  ExpectHex(Viridis(-std::numeric_limits<double>::infinity()), 0x44, 0x01, 0x54);
  ExpectHex(Viridis(std::numeric_limits<double>::infinity()), 0xfd, 0xe7, 0x25);
}

/// Viridis is sequential: its relative luminance (ITU-R BT.709 weights on linearised sRGB) rises with t.
TEST(Viridis, LuminanceIncreasesMonotonically) {
  auto linear = [](double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); };
  double previous = -1.0;
  for (int i = 0; i <= 255; ++i) {
    const Color c = Viridis(i / 255.0);
    const double y = 0.2126 * linear(c.r) + 0.7152 * linear(c.g) + 0.0722 * linear(c.b);
    EXPECT_GT(y, previous) << "entry " << i;
    previous = y;
  }
}

TEST(Viridis, ThrowsOnNaN) { EXPECT_THROW(Viridis(std::nan("")), std::invalid_argument); }

TEST(Palette, TableauTenCycles) {
  ExpectHex(Palette(0), 0x1f, 0x77, 0xb4);
  ExpectHex(Palette(1), 0xff, 0x7f, 0x0e);
  ExpectHex(Palette(9), 0x17, 0xbe, 0xcf);
  for (int i = -20; i < 30; ++i) {
    const Color a = Palette(i), b = Palette(i + 10);
    EXPECT_EQ(a.r, b.r);
    EXPECT_EQ(a.g, b.g);
    EXPECT_EQ(a.b, b.b);
  }
}

TEST(Rgb, ScalesComponents) {
  const Color c = Rgb(255, 0, 51, 0.5);
  EXPECT_DOUBLE_EQ(c.r, 1.0);
  EXPECT_DOUBLE_EQ(c.g, 0.0);
  EXPECT_DOUBLE_EQ(c.b, 0.2);
  EXPECT_DOUBLE_EQ(c.a, 0.5);
}

TEST(Rgb, ThrowsOnComponentOutOfRange) {
  EXPECT_THROW(Rgb(256, 0, 0), std::invalid_argument);
  EXPECT_THROW(Rgb(0, -1, 0), std::invalid_argument);
}

TEST(Rgb, ThrowsOnAlphaOutOfRange) {
  EXPECT_THROW(Rgb(0, 0, 0, 1.5), std::invalid_argument);
  EXPECT_THROW(Rgb(0, 0, 0, std::nan("")), std::invalid_argument);
}

TEST(WithAlpha, ReplacesAlphaAndThrowsOutOfRange) {
  EXPECT_DOUBLE_EQ(WithAlpha(Palette(0), 0.25).a, 0.25);
  EXPECT_THROW(WithAlpha(Palette(0), -0.1), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::plot
