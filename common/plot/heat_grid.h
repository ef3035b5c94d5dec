#pragma once

#include <vector>

namespace skyshield::plot {

/// Values on a regular grid of nx × ny cells. Cell (ix, iy) covers
///   [x0 + ix·cell_w, x0 + (ix+1)·cell_w] × [y0 + iy·cell_h, y0 + (iy+1)·cell_h]   (data units),
/// so (x0, y0) is the lower-left corner of cell (0, 0) and iy grows upwards. NaN marks an empty cell.
struct HeatGrid {
  double x0 = 0, y0 = 0;          ///< lower-left corner of cell (0,0), data units
  double cell_w = 1, cell_h = 1;  ///< cell size, data units, > 0
  int nx = 0, ny = 0;             ///< cells along x and y, ≥ 0
  std::vector<double> values;     ///< row-major, values[iy * nx + ix]; size nx*ny

  /// A grid of nx × ny empty (NaN) cells.
  /// @throws std::invalid_argument as ValidateHeatGrid.
  static HeatGrid Empty(double x0, double y0, double cell_w, double cell_h, int nx, int ny);

  /// values[iy * nx + ix].
  /// @throws std::out_of_range if ix ∉ [0, nx) or iy ∉ [0, ny) or values is shorter than nx·ny.
  double at(int ix, int iy) const;
  double& at(int ix, int iy);
};

/// Checks the grid's invariants.
/// @param where the calling function's name, for the message.
/// @throws std::invalid_argument if nx < 0 or ny < 0.
/// @throws std::invalid_argument if values.size() != nx·ny.
/// @throws std::invalid_argument if cell_w or cell_h is not finite and > 0, or x0 or y0 is not finite.
void ValidateHeatGrid(const HeatGrid& grid, const char* where);

}  // namespace skyshield::plot
