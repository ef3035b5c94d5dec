#include "plot/heat_grid.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace skyshield::plot {
namespace {

std::size_t CheckedIndex(const HeatGrid& g, int ix, int iy) {
  if (ix < 0 || ix >= g.nx || iy < 0 || iy >= g.ny) {
    throw std::out_of_range("HeatGrid::at: cell (" + std::to_string(ix) + ", " + std::to_string(iy) +
                            ") outside " + std::to_string(g.nx) + " x " + std::to_string(g.ny));
  }
  const std::size_t i = static_cast<std::size_t>(iy) * static_cast<std::size_t>(g.nx) + static_cast<std::size_t>(ix);
  if (i >= g.values.size()) {
    throw std::out_of_range("HeatGrid::at: values has " + std::to_string(g.values.size()) + " entries, index " +
                            std::to_string(i));
  }
  return i;
}

}  // namespace

HeatGrid HeatGrid::Empty(double x0, double y0, double cell_w, double cell_h, int nx, int ny) {
  HeatGrid g;
  g.x0 = x0;
  g.y0 = y0;
  g.cell_w = cell_w;
  g.cell_h = cell_h;
  g.nx = nx;
  g.ny = ny;
  if (nx >= 0 && ny >= 0) {
    g.values.assign(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny),
                    std::numeric_limits<double>::quiet_NaN());
  }
  ValidateHeatGrid(g, "HeatGrid::Empty");
  return g;
}

double HeatGrid::at(int ix, int iy) const { return values[CheckedIndex(*this, ix, iy)]; }

double& HeatGrid::at(int ix, int iy) { return values[CheckedIndex(*this, ix, iy)]; }

void ValidateHeatGrid(const HeatGrid& grid, const char* where) {
  const std::string w(where);
  if (grid.nx < 0 || grid.ny < 0) {
    throw std::invalid_argument(w + ": grid size must be >= 0, got nx=" + std::to_string(grid.nx) +
                                " ny=" + std::to_string(grid.ny));
  }
  const std::size_t expected = static_cast<std::size_t>(grid.nx) * static_cast<std::size_t>(grid.ny);
  if (grid.values.size() != expected) {
    throw std::invalid_argument(w + ": values has " + std::to_string(grid.values.size()) + " entries, nx*ny = " +
                                std::to_string(grid.nx) + "*" + std::to_string(grid.ny) + " = " +
                                std::to_string(expected));
  }
  if (!(std::isfinite(grid.cell_w) && grid.cell_w > 0 && std::isfinite(grid.cell_h) && grid.cell_h > 0)) {
    throw std::invalid_argument(w + ": cell size must be finite and > 0, got " + std::to_string(grid.cell_w) +
                                " x " + std::to_string(grid.cell_h));
  }
  if (!(std::isfinite(grid.x0) && std::isfinite(grid.y0))) {
    throw std::invalid_argument(w + ": origin must be finite, got (" + std::to_string(grid.x0) + ", " +
                                std::to_string(grid.y0) + ")");
  }
}

}  // namespace skyshield::plot
