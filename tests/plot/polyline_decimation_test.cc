#include "plot/polyline_decimation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <utility>

namespace skyshield::plot {
namespace {

TEST(DecimatePixelColumns, KeepsFirstLowestHighestLastPerColumn) {
  // Five points in column 3, then two in column 4.
  const std::vector<PixelPoint> in = {{3.1, 10}, {3.2, 2}, {3.3, 7}, {3.4, 15}, {3.9, 8}, {4.0, 1}, {4.5, 1}};
  const std::vector<PixelPoint> out = DecimatePixelColumns(in);
  ASSERT_EQ(out.size(), 6u);
  EXPECT_DOUBLE_EQ(out[0].y, 10);  // first
  EXPECT_DOUBLE_EQ(out[1].y, 2);   // lowest y (highest on the page)
  EXPECT_DOUBLE_EQ(out[2].y, 15);  // highest y
  EXPECT_DOUBLE_EQ(out[3].y, 8);   // last
  EXPECT_DOUBLE_EQ(out[4].x, 4.0);
  EXPECT_DOUBLE_EQ(out[5].x, 4.5);
}

TEST(DecimatePixelColumns, NonFinitePointsAreKeptAsBreaks) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<PixelPoint> in = {{1.1, 1}, {1.2, 2}, {nan, nan}, {1.3, 3}, {1.4, 4}};
  const std::vector<PixelPoint> out = DecimatePixelColumns(in);
  ASSERT_EQ(out.size(), 5u);
  EXPECT_TRUE(std::isnan(out[2].x));
}

/// Property: the output is a subsequence of the input with the same first and last point, and for every
/// maximal same-column run the vertical extent is unchanged; at most 4 points per run.
TEST(DecimatePixelColumns, RandomSeriesKeepColumnExtents) {
  std::mt19937 rng(99);
  std::normal_distribution<double> noise(0.0, 20.0);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<PixelPoint> in;
    const int n = 5000;
    for (int i = 0; i < n; ++i) in.push_back({100.0 + i * 0.037, 300.0 + noise(rng)});
    const std::vector<PixelPoint> out = DecimatePixelColumns(in);
    ASSERT_FALSE(out.empty());
    EXPECT_EQ(out.front().x, in.front().x);
    EXPECT_EQ(out.back().x, in.back().x);
    std::size_t j = 0;
    for (const PixelPoint& p : out) {  // subsequence
      while (j < in.size() && (in[j].x != p.x || in[j].y != p.y)) ++j;
      ASSERT_LT(j, in.size());
      ++j;
    }
    std::map<double, std::pair<double, double>> in_extent, out_extent;
    std::map<double, int> out_count;
    auto add = [](std::map<double, std::pair<double, double>>& m, const PixelPoint& p) {
      const double c = std::floor(p.x);
      auto it = m.find(c);
      if (it == m.end()) m[c] = {p.y, p.y};
      else it->second = {std::min(it->second.first, p.y), std::max(it->second.second, p.y)};
    };
    for (const PixelPoint& p : in) add(in_extent, p);
    for (const PixelPoint& p : out) {
      add(out_extent, p);
      ++out_count[std::floor(p.x)];
    }
    EXPECT_EQ(in_extent, out_extent);
    for (const auto& [column, count] : out_count) EXPECT_LE(count, 4) << column;
    EXPECT_LT(out.size(), in.size() / 5);
  }
}

}  // namespace
}  // namespace skyshield::plot
