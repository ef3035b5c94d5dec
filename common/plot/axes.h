#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "plot/color.h"
#include "plot/heat_grid.h"
#include "plot/items.h"
#include "plot/style.h"
#include "plot/transform.h"

namespace skyshield::plot {

/// One plot panel. Drawing calls take data coordinates (x right, y up) and are recorded; Figure renders
/// them later, in call order, clipped to the plot area. Non-finite points are skipped (a Line, Step or Band
/// breaks there). Without SetXRange / SetYRange the range is the data's extent padded by 5 % per side
/// (heat maps are not padded); an empty panel shows [0, 1] × [0, 1], and a degenerate extent (one point,
/// all values equal) is widened as PaddedRange does. Ticks follow NiceTicks (Heckbert 1990).
class Axes {
 public:
  void SetTitle(std::string title);
  void SetXLabel(std::string label);
  void SetYLabel(std::string label);
  /// Fixes the x range instead of fitting the data.
  /// @throws std::invalid_argument if min or max is not finite or max ≤ min.
  void SetXRange(double min, double max);
  /// Fixes the y range instead of fitting the data.
  /// @throws std::invalid_argument if min or max is not finite or max ≤ min.
  void SetYRange(double min, double max);
  /// One data unit the same length on both axes (maps, heat maps): the range of the axis with room to spare
  /// is widened about its centre (see EqualizeAspect).
  void SetEqualAspect(bool equal);
  /// Shows a legend box (top-right, inside the plot area) listing every item with a non-empty label.
  void SetLegend(bool show);

  /// A polyline through (x_i, y_i); a non-finite point ends one piece and the next finite point starts another.
  /// @throws std::invalid_argument if x and y differ in size.
  void Line(std::vector<double> x, std::vector<double> y, LineStyle style, std::string label = "");
  /// Post-step stairs: y_i holds on [x_i, x_{i+1}), then a vertical jump to y_{i+1}; the last value is a point.
  /// @throws std::invalid_argument if x and y differ in size.
  void Step(std::vector<double> x, std::vector<double> y, LineStyle style, std::string label = "");
  /// The filled area between lower(x) and upper(x); a non-finite x, lower or upper splits the band.
  /// @throws std::invalid_argument if x, lower and upper differ in size.
  void Band(std::vector<double> x, std::vector<double> lower, std::vector<double> upper, FillStyle fill,
            std::string label = "");
  /// One marker per finite point.
  /// @throws std::invalid_argument if x and y differ in size.
  void Markers(std::vector<double> x, std::vector<double> y, MarkerStyle style, std::string label = "");
  /// A closed polygon filled then stroked (non-finite vertices are skipped; fewer than 3 left draws nothing).
  void Polygon(std::vector<std::pair<double, double>> xy, FillStyle fill, LineStyle stroke, std::string label = "");
  /// An axis-aligned rectangle, filled and/or stroked (corners in any order; a non-finite corner draws nothing).
  void Rectangle(double x_min, double y_min, double x_max, double y_max, std::optional<FillStyle> fill,
                 std::optional<LineStyle> stroke, std::string label = "");
  /// A horizontal line across the whole panel at y (not part of the x extent).
  void HorizontalLine(double y, LineStyle style, std::string label = "");
  /// Text whose left end sits at x and whose vertical centre sits at y (skipped if x or y is not finite).
  /// @throws std::invalid_argument if size_px is not finite and > 0.
  void Text(double x, double y, std::string text, Color color, double size_px = 11);
  /// Cell (ix, iy) filled with Viridis((v − value_min) / (value_max − value_min)) (clamped), NaN cells with
  /// `empty`; a vertical colour bar with NiceTicks and `colorbar_label` is drawn to the right of the panel
  /// (for the last Heatmap call of the panel).
  /// @throws std::invalid_argument if the grid is invalid (see ValidateHeatGrid), e.g. values.size() ≠ nx·ny.
  /// @throws std::invalid_argument if value_min or value_max is not finite, or value_max ≤ value_min.
  void Heatmap(HeatGrid grid, double value_min, double value_max, Color empty, std::string colorbar_label);

  const std::string& title() const { return title_; }
  const std::string& x_label() const { return x_label_; }
  const std::string& y_label() const { return y_label_; }
  const std::optional<DataRange>& fixed_x_range() const { return x_range_; }
  const std::optional<DataRange>& fixed_y_range() const { return y_range_; }
  bool equal_aspect() const { return equal_aspect_; }
  bool legend() const { return legend_; }
  const std::vector<PlotItem>& items() const { return items_; }
  /// The last Heatmap item, if any (its colour bar is drawn).
  const HeatmapItem* colorbar_source() const;

  /// The ranges drawn before aspect equalisation: the fixed ranges, else the padded data extent.
  DataRange ResolvedXRange() const;
  DataRange ResolvedYRange() const;

 private:
  std::string title_, x_label_, y_label_;
  std::optional<DataRange> x_range_, y_range_;
  bool equal_aspect_ = false;
  bool legend_ = false;
  std::vector<PlotItem> items_;
};

}  // namespace skyshield::plot
