#include "plot/axes.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace skyshield::plot {
namespace {

using ::testing::HasSubstr;

const double kNaN = std::numeric_limits<double>::quiet_NaN();

template <typename F>
std::string InvalidArgumentMessage(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no std::invalid_argument)";
}

TEST(Axes, LineThrowsOnSizeMismatchNamingCallAndSizes) {
  Axes a;
  EXPECT_THROW(a.Line({1, 2, 3}, {1, 2}, LineStyle{}), std::invalid_argument);
  const std::string msg = InvalidArgumentMessage([&] { a.Line({1, 2, 3}, {1, 2}, LineStyle{}); });
  EXPECT_THAT(msg, HasSubstr("Axes::Line"));
  EXPECT_THAT(msg, HasSubstr("3"));
  EXPECT_THAT(msg, HasSubstr("2"));
}

TEST(Axes, StepThrowsOnSizeMismatch) {
  Axes a;
  EXPECT_THROW(a.Step({1}, {}, LineStyle{}), std::invalid_argument);
  EXPECT_THAT(InvalidArgumentMessage([&] { a.Step({1}, {}, LineStyle{}); }), HasSubstr("Axes::Step"));
}

TEST(Axes, BandThrowsOnSizeMismatch) {
  Axes a;
  EXPECT_THROW(a.Band({1, 2}, {1, 2}, {1}, FillStyle{}), std::invalid_argument);
  EXPECT_THROW(a.Band({1, 2}, {1}, {1, 2}, FillStyle{}), std::invalid_argument);
  EXPECT_THAT(InvalidArgumentMessage([&] { a.Band({1, 2}, {1, 2}, {1}, FillStyle{}); }),
              HasSubstr("Axes::Band: x has 2 values but upper has 1"));
}

TEST(Axes, MarkersThrowsOnSizeMismatch) {
  Axes a;
  EXPECT_THROW(a.Markers({1, 2}, {1}, MarkerStyle{}), std::invalid_argument);
  EXPECT_THAT(InvalidArgumentMessage([&] { a.Markers({1, 2}, {1}, MarkerStyle{}); }),
              HasSubstr("Axes::Markers"));
}

TEST(Axes, SetRangeThrowsOnEmptyOrNonFinite) {
  Axes a;
  EXPECT_THROW(a.SetXRange(1, 1), std::invalid_argument);
  EXPECT_THROW(a.SetXRange(0, kNaN), std::invalid_argument);
  EXPECT_THROW(a.SetYRange(2, 1), std::invalid_argument);
}

TEST(Axes, TextThrowsOnBadSize) {
  Axes a;
  EXPECT_THROW(a.Text(0, 0, "x", Color{}, 0.0), std::invalid_argument);
}

TEST(Axes, HeatmapThrowsOnValueCountMismatch) {
  Axes a;
  HeatGrid g;
  g.nx = 2;
  g.ny = 2;
  g.values = {1, 2, 3};
  EXPECT_THROW(a.Heatmap(g, 0, 1, Color{}, ""), std::invalid_argument);
}

TEST(Axes, HeatmapThrowsOnEmptyValueRange) {
  Axes a;
  const HeatGrid g = HeatGrid::Empty(0, 0, 1, 1, 2, 2);
  EXPECT_THROW(a.Heatmap(g, 1, 1, Color{}, ""), std::invalid_argument);
  EXPECT_THROW(a.Heatmap(g, 2, 1, Color{}, ""), std::invalid_argument);
  EXPECT_THROW(a.Heatmap(g, 0, kNaN, Color{}, ""), std::invalid_argument);
}

TEST(Axes, AutoRangeIsDataExtentPaddedFivePercent) {
  Axes a;
  a.Line({0, 5, 10}, {-1, 3, 1}, LineStyle{});
  EXPECT_DOUBLE_EQ(a.ResolvedXRange().min, -0.5);
  EXPECT_DOUBLE_EQ(a.ResolvedXRange().max, 10.5);
  EXPECT_DOUBLE_EQ(a.ResolvedYRange().min, -1.2);
  EXPECT_DOUBLE_EQ(a.ResolvedYRange().max, 3.2);
}

TEST(Axes, NonFinitePointsDoNotWidenTheRange) {
  Axes a;
  a.Line({0, kNaN, 2, 1e300 * 1e300}, {0, 100, 1, 50}, LineStyle{});
  a.Markers({1, 500}, {0.5, kNaN}, MarkerStyle{});
  EXPECT_DOUBLE_EQ(a.ResolvedXRange().min, -0.1);
  EXPECT_DOUBLE_EQ(a.ResolvedXRange().max, 2.1);
  EXPECT_DOUBLE_EQ(a.ResolvedYRange().max, 1.05);
}

TEST(Axes, EmptyAndDegenerateRanges) {
  Axes empty;
  EXPECT_DOUBLE_EQ(empty.ResolvedXRange().min, 0);
  EXPECT_DOUBLE_EQ(empty.ResolvedXRange().max, 1);
  Axes point;
  point.Markers({3}, {0}, MarkerStyle{});
  EXPECT_DOUBLE_EQ(point.ResolvedXRange().min, 2.7);
  EXPECT_DOUBLE_EQ(point.ResolvedXRange().max, 3.3);
  EXPECT_DOUBLE_EQ(point.ResolvedYRange().min, -1);
  EXPECT_DOUBLE_EQ(point.ResolvedYRange().max, 1);
}

TEST(Axes, FixedRangeWinsAndHeatmapIsNotPadded) {
  Axes a;
  a.Heatmap(HeatGrid::Empty(-2, 1, 0.5, 0.5, 8, 4), 0, 1, Color{}, "v");
  EXPECT_DOUBLE_EQ(a.ResolvedXRange().min, -2);
  EXPECT_DOUBLE_EQ(a.ResolvedXRange().max, 2);
  EXPECT_DOUBLE_EQ(a.ResolvedYRange().min, 1);
  EXPECT_DOUBLE_EQ(a.ResolvedYRange().max, 3);
  a.SetXRange(-10, 10);
  EXPECT_DOUBLE_EQ(a.ResolvedXRange().min, -10);
  EXPECT_DOUBLE_EQ(a.ResolvedXRange().max, 10);
}

TEST(Axes, HorizontalLineWidensOnlyY) {
  Axes a;
  a.Line({0, 1}, {0, 1}, LineStyle{});
  a.HorizontalLine(3, LineStyle{});
  EXPECT_DOUBLE_EQ(a.ResolvedXRange().max, 1.05);
  EXPECT_DOUBLE_EQ(a.ResolvedYRange().max, 3.15);
}

}  // namespace
}  // namespace skyshield::plot
