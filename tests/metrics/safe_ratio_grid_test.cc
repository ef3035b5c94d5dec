// The paper's canyon measure (§VI) on hand-computed cases: cells, empty cells, region edges, pooling.
#include "metrics/safe_ratio_grid.h"

#include <cmath>
#include <map>
#include <random>

#include <gtest/gtest.h>

namespace skyshield::metrics {
namespace {

const XyRegion kCanyon{-0.4, 0.4, 1.2, 1.7};

TEST(SafeRatioGridTest, CellsAreHalfOpenTwoCentimetreSquares) {
  SafeRatioGrid grid;
  EXPECT_EQ(grid.CellIndex(0.0), 0);
  EXPECT_EQ(grid.CellIndex(0.0199), 0);
  EXPECT_EQ(grid.CellIndex(0.02), 1);
  EXPECT_EQ(grid.CellIndex(-0.0001), -1);
  EXPECT_EQ(grid.CellIndex(-0.02), -1);
  // Decimal edges land on the cell they name, although 1.7 / 0.02 = 84.999… in binary.
  EXPECT_EQ(grid.CellIndex(1.7), 85);
  EXPECT_EQ(grid.CellIndex(1.2), 60);
  EXPECT_EQ(grid.CellIndex(-0.4), -20);
  EXPECT_EQ(grid.CellIndex(0.4), 20);
}

TEST(SafeRatioGridTest, MeanOverNonEmptyCellsByHand) {
  SafeRatioGrid grid;
  // Cell (0, 60) = [0, 0.02) × [1.20, 1.22): 1 safe of 2.
  grid.Add(0.010, 1.210, true);
  grid.Add(0.011, 1.215, false);
  // Cell (2, 62): 3 of 3 safe.
  for (int i = 0; i < 3; ++i) grid.Add(0.05, 1.25, true);
  // Cell (-3, 70): 0 of 4.
  for (int i = 0; i < 4; ++i) grid.Add(-0.05, 1.41, false);
  // Outside the region: must not count.
  grid.Add(0.0, 1.0, false);
  grid.Add(0.45, 1.3, false);
  const auto r = grid.InRegion(kCanyon);
  EXPECT_EQ(r.nonempty_cells, 3);
  EXPECT_EQ(r.verdicts, 9);
  EXPECT_EQ(r.safe, 4);
  // Mean of cell ratios (1/2 + 1 + 0) / 3, not the pooled 4/9: every visited cell weighs the same.
  EXPECT_DOUBLE_EQ(r.mean_ratio, 0.5);
  EXPECT_EQ(grid.cells().size(), 5u);
}

TEST(SafeRatioGridTest, RegionEdgesTakeTheCellsThatTileTheRegion) {
  SafeRatioGrid grid;
  grid.Add(-0.4, 1.2, true);    // cell (−20, 60): centre (−0.39, 1.21), inside
  grid.Add(0.3999, 1.6999, true);  // cell (19, 84): centre (0.39, 1.69), inside
  grid.Add(0.4, 1.45, false);   // cell (20, 72): centre 0.41, outside
  grid.Add(0.0, 1.7, false);    // cell (0, 85): centre 1.71, outside
  grid.Add(-0.4001, 1.3, false);  // cell (−21, 65): centre −0.41, outside
  grid.Add(0.0, 1.1999, false);  // cell (0, 59): centre 1.19, outside
  const auto r = grid.InRegion(kCanyon);
  EXPECT_EQ(r.nonempty_cells, 2);
  EXPECT_DOUBLE_EQ(r.mean_ratio, 1.0);
}

TEST(SafeRatioGridTest, NoVerdictInTheRegionIsNotANumber) {
  SafeRatioGrid grid;
  EXPECT_TRUE(std::isnan(grid.InRegion(kCanyon).mean_ratio));
  grid.Add(0.0, 0.5, true);
  const auto r = grid.InRegion(kCanyon);
  EXPECT_TRUE(std::isnan(r.mean_ratio));
  EXPECT_EQ(r.nonempty_cells, 0);
}

TEST(SafeRatioGridTest, NonFiniteAndAbsurdCoordinatesAreNotCounted) {
  SafeRatioGrid grid;
  EXPECT_FALSE(grid.Add(std::nan(""), 1.3, true));
  EXPECT_FALSE(grid.Add(0.0, INFINITY, true));
  EXPECT_FALSE(grid.Add(1e300, 1.3, true));
  EXPECT_TRUE(grid.Add(0.0, 1.3, true));
  EXPECT_EQ(grid.cells().size(), 1u);
}

TEST(SafeRatioGridTest, MergePoolsCountsPerCell) {
  SafeRatioGrid a, b;
  a.Add(0.01, 1.31, true);
  b.Add(0.01, 1.31, false);
  b.Add(0.01, 1.31, false);
  b.Add(0.11, 1.31, true);
  a.Merge(b);
  const auto r = a.InRegion(kCanyon);
  EXPECT_EQ(r.nonempty_cells, 2);
  EXPECT_DOUBLE_EQ(r.mean_ratio, (1.0 / 3.0 + 1.0) / 2.0);
  SafeRatioGrid coarse(0.05);
  EXPECT_THROW(a.Merge(coarse), std::invalid_argument);
}

TEST(SafeRatioGridTest, ThrowsOnABadCellSize) {
  EXPECT_THROW(SafeRatioGrid(0.0), std::invalid_argument);
  EXPECT_THROW(SafeRatioGrid(-0.02), std::invalid_argument);
  EXPECT_THROW(SafeRatioGrid(std::nan("")), std::invalid_argument);
}

// An independent computation: points drawn on cell centres of an integer lattice, the expected mean from
// integer cell indices and an integer region test, against the grid's floating-point path.
TEST(SafeRatioGridTest, AgreesWithAnIntegerLatticeComputation) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> ix(-30, 29), iy(50, 95);
  std::uniform_real_distribution<double> offset(0.001, 0.019);
  std::bernoulli_distribution safe(0.4);
  SafeRatioGrid grid;
  std::map<std::pair<int, int>, std::pair<int, int>> expected;  // (safe, total)
  for (int n = 0; n < 5000; ++n) {
    const int i = ix(rng), j = iy(rng);
    const bool s = safe(rng);
    grid.Add(i * 0.02 + offset(rng), j * 0.02 + offset(rng), s);
    auto& cell = expected[{i, j}];
    cell.first += s;
    ++cell.second;
  }
  double sum = 0.0;
  int cells = 0;
  for (const auto& [index, cell] : expected) {
    // Cells [i, i+1) × [j, j+1) (in 2 cm units) tile x ∈ [−20, 20), y ∈ [60, 85).
    if (index.first < -20 || index.first >= 20 || index.second < 60 || index.second >= 85) continue;
    sum += static_cast<double>(cell.first) / cell.second;
    ++cells;
  }
  const auto r = grid.InRegion(kCanyon);
  EXPECT_EQ(r.nonempty_cells, cells);
  EXPECT_NEAR(r.mean_ratio, sum / cells, 1e-12);
}

}  // namespace
}  // namespace skyshield::metrics
