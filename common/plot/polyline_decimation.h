#pragma once

#include <vector>

namespace skyshield::plot {

/// A point in device pixels.
struct PixelPoint {
  double x = 0, y = 0;
};

/// M4 aggregation for drawing (U. Jugel, Z. Jerzak, G. Hackenbroich, V. Markl, "M4: A Visualization-Oriented
/// Time Series Data Aggregation", PVLDB 7(10), 2014): every maximal run of consecutive points whose x falls in
/// the same pixel column ⌊x⌋ is replaced by its first, lowest, highest and last point (kept in their original
/// order, duplicates dropped). A polyline through the result covers the same vertical extent in every column
/// and enters and leaves each column at the same points, so it rasterises (almost) identically, with at most
/// 4 points per run instead of thousands.
/// Non-finite points are breaks: each is copied to the output and ends the current run.
/// @param points pixel coordinates, in drawing order.
/// @return a subsequence of `points`.
std::vector<PixelPoint> DecimatePixelColumns(const std::vector<PixelPoint>& points);

}  // namespace skyshield::plot
