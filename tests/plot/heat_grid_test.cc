#include "plot/heat_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace skyshield::plot {
namespace {

TEST(HeatGrid, AtIsRowMajor) {
  HeatGrid g;
  g.nx = 3;
  g.ny = 2;
  g.values = {0, 1, 2, 10, 11, 12};
  EXPECT_EQ(g.at(0, 0), 0);
  EXPECT_EQ(g.at(2, 0), 2);
  EXPECT_EQ(g.at(0, 1), 10);
  EXPECT_EQ(g.at(2, 1), 12);
  g.at(1, 1) = 42;
  EXPECT_EQ(g.values[4], 42);
}

TEST(HeatGrid, AtThrowsOutOfRange) {
  HeatGrid g = HeatGrid::Empty(0, 0, 1, 1, 2, 2);
  EXPECT_THROW(g.at(2, 0), std::out_of_range);
  EXPECT_THROW(g.at(0, -1), std::out_of_range);
  g.values.pop_back();
  EXPECT_THROW(g.at(1, 1), std::out_of_range);
}

TEST(HeatGrid, EmptyIsAllNaN) {
  const HeatGrid g = HeatGrid::Empty(1, 2, 0.5, 0.25, 4, 3);
  ASSERT_EQ(g.values.size(), 12u);
  for (double v : g.values) EXPECT_TRUE(std::isnan(v));
}

TEST(ValidateHeatGrid, ThrowsOnNegativeSize) {
  HeatGrid g;
  g.nx = -1;
  EXPECT_THROW(ValidateHeatGrid(g, "test"), std::invalid_argument);
}

TEST(ValidateHeatGrid, ThrowsOnValueCountMismatch) {
  HeatGrid g;
  g.nx = 2;
  g.ny = 2;
  g.values = {1, 2, 3};
  EXPECT_THROW(ValidateHeatGrid(g, "test"), std::invalid_argument);
}

TEST(ValidateHeatGrid, ThrowsOnBadCellSize) {
  EXPECT_THROW(HeatGrid::Empty(0, 0, 0.0, 1, 2, 2), std::invalid_argument);
  EXPECT_THROW(HeatGrid::Empty(0, 0, 1, -1, 2, 2), std::invalid_argument);
}

TEST(ValidateHeatGrid, ThrowsOnNonFiniteOrigin) {
  EXPECT_THROW(HeatGrid::Empty(std::nan(""), 0, 1, 1, 2, 2), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::plot
