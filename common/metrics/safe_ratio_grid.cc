#include "metrics/safe_ratio_grid.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace skyshield::metrics {

namespace {
constexpr double kEdgeTolerance = 1e-9;
}  // namespace

SafeRatioGrid::SafeRatioGrid(double cell_m) : cell_m_(cell_m) {
  if (!std::isfinite(cell_m) || cell_m <= 0.0) {
    throw std::invalid_argument("SafeRatioGrid: cell size must be finite and > 0, got " + std::to_string(cell_m));
  }
}

int SafeRatioGrid::CellIndex(double v_m) const { return static_cast<int>(std::floor(v_m / cell_m_ + kEdgeTolerance)); }

bool SafeRatioGrid::Add(double x_m, double y_m, bool safe) {
  // Beyond ±1e6 cells the index would not fit an int; no flight goes there.
  if (!std::isfinite(x_m) || !std::isfinite(y_m) || std::abs(x_m / cell_m_) > 1e6 || std::abs(y_m / cell_m_) > 1e6) return false;
  Cell& cell = cells_[{CellIndex(x_m), CellIndex(y_m)}];
  cell.safe += safe ? 1 : 0;
  ++cell.total;
  return true;
}

void SafeRatioGrid::Merge(const SafeRatioGrid& other) {
  if (other.cell_m_ != cell_m_) {
    throw std::invalid_argument("SafeRatioGrid::Merge: cell sizes differ: " + std::to_string(cell_m_) + " and " +
                                std::to_string(other.cell_m_));
  }
  for (const auto& [index, cell] : other.cells_) {
    Cell& mine = cells_[index];
    mine.safe += cell.safe;
    mine.total += cell.total;
  }
}

SafeRatioGrid::RegionRatio SafeRatioGrid::InRegion(const XyRegion& region) const {
  RegionRatio result;
  double sum = 0.0;
  const double tolerance = kEdgeTolerance * cell_m_;
  for (const auto& [index, cell] : cells_) {
    const double cx = (index.first + 0.5) * cell_m_;
    const double cy = (index.second + 0.5) * cell_m_;
    if (cx < region.x_min - tolerance || cx > region.x_max + tolerance || cy < region.y_min - tolerance ||
        cy > region.y_max + tolerance) {
      continue;
    }
    sum += static_cast<double>(cell.safe) / static_cast<double>(cell.total);
    ++result.nonempty_cells;
    result.verdicts += cell.total;
    result.safe += cell.safe;
  }
  result.mean_ratio = result.nonempty_cells > 0 ? sum / static_cast<double>(result.nonempty_cells)
                                                 : std::numeric_limits<double>::quiet_NaN();
  return result;
}

}  // namespace skyshield::metrics
