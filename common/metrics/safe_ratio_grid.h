#pragma once

#include <cstdint>
#include <map>
#include <utility>

// The paper's safe-ratio measure (§VI, Figs. 4–5): verdicts counted per 2 cm cell of the xy-plane.

namespace skyshield::metrics {

/// An axis-aligned rectangle of the xy-plane, m.
struct XyRegion {
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;
};

/// The paper's evaluation measure (§VI, Figs. 4–5): the xy-plane cut into square cells of `cell_m` (2 cm),
/// cell (i, j) = [i·c, (i+1)·c) × [j·c, (j+1)·c), each counting the shield's verdicts at the drone centres that
/// fell in it. A cell's safe ratio is safe / all; the region figure is the mean of the ratios of the non-empty
/// cells whose centre lies in the region (for a region whose edges lie on the grid, as the canyon's
/// y ∈ [1.2, 1.7], x ∈ [−0.4, 0.4] does, exactly the cells that tile it). A point on a cell edge belongs to the
/// cell above/right of it; coordinates are divided by c with a 1e-9 tolerance so that decimal edges such as
/// 1.7 = 85 · 0.02 land on the cell they name.
class SafeRatioGrid {
 public:
  struct Cell {
    int64_t safe = 0;
    int64_t total = 0;
  };
  struct RegionRatio {
    double mean_ratio = 0.0;    ///< mean over non-empty cells of safe/total; NaN if no cell is non-empty
    int64_t nonempty_cells = 0;
    int64_t verdicts = 0;       ///< verdicts in those cells
    int64_t safe = 0;
  };

  /// @throws std::invalid_argument if cell_m is not finite and > 0.
  explicit SafeRatioGrid(double cell_m = 0.02);

  /// Counts one verdict at (x, y). Non-finite coordinates are not counted (returns false).
  bool Add(double x_m, double y_m, bool safe);
  /// Adds the counts of another grid of the same cell size.
  /// @throws std::invalid_argument if the cell sizes differ.
  void Merge(const SafeRatioGrid& other);

  /// The cell index of a coordinate: floor(v / c + 1e-9).
  int CellIndex(double v_m) const;
  /// Mean safe ratio over the non-empty cells whose centre lies in `region` (edges included).
  RegionRatio InRegion(const XyRegion& region) const;

  double cell_m() const { return cell_m_; }
  /// Non-empty cells by (i, j).
  const std::map<std::pair<int, int>, Cell>& cells() const { return cells_; }

 private:
  double cell_m_;
  std::map<std::pair<int, int>, Cell> cells_;
};

}  // namespace skyshield::metrics
