#include "plot/polyline_decimation.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace skyshield::plot {

std::vector<PixelPoint> DecimatePixelColumns(const std::vector<PixelPoint>& points) {
  std::vector<PixelPoint> out;
  out.reserve(std::min<std::size_t>(points.size(), 4096));
  std::size_t i = 0;
  const std::size_t n = points.size();
  while (i < n) {
    const PixelPoint& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      out.push_back(p);
      ++i;
      continue;
    }
    // The run [i, j) of finite points in column ⌊p.x⌋.
    const double column = std::floor(p.x);
    std::size_t lowest = i, highest = i;  // pixel y grows downwards; "lowest" is the smallest y
    std::size_t j = i + 1;
    for (; j < n; ++j) {
      const PixelPoint& q = points[j];
      if (!std::isfinite(q.x) || !std::isfinite(q.y) || std::floor(q.x) != column) break;
      if (q.y < points[lowest].y) lowest = j;
      if (q.y > points[highest].y) highest = j;
    }
    std::array<std::size_t, 4> keep = {i, lowest, highest, j - 1};
    std::sort(keep.begin(), keep.end());
    for (std::size_t k = 0; k < keep.size(); ++k) {
      if (k > 0 && keep[k] == keep[k - 1]) continue;
      out.push_back(points[keep[k]]);
    }
    i = j;
  }
  return out;
}

}  // namespace skyshield::plot
