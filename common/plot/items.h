#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "plot/color.h"
#include "plot/heat_grid.h"
#include "plot/style.h"

namespace skyshield::plot {

/// The drawing calls an Axes records (data units), rendered later by RenderPanel. One struct per call.
struct LineItem {
  std::vector<double> x, y;
  LineStyle style;
  std::string label;
};
struct StepItem {
  std::vector<double> x, y;
  LineStyle style;
  std::string label;
};
struct BandItem {
  std::vector<double> x, lower, upper;
  FillStyle fill;
  std::string label;
};
struct MarkersItem {
  std::vector<double> x, y;
  MarkerStyle style;
  std::string label;
};
struct PolygonItem {
  std::vector<std::pair<double, double>> xy;
  FillStyle fill;
  LineStyle stroke;
  std::string label;
};
struct RectangleItem {
  double x_min, y_min, x_max, y_max;
  std::optional<FillStyle> fill;
  std::optional<LineStyle> stroke;
  std::string label;
};
struct HorizontalLineItem {
  double y;
  LineStyle style;
  std::string label;
};
struct TextItem {
  double x, y;
  std::string text;
  Color color;
  double size_px;
};
struct HeatmapItem {
  HeatGrid grid;
  double value_min, value_max;
  Color empty;
  std::string colorbar_label;
};

using PlotItem = std::variant<LineItem, StepItem, BandItem, MarkersItem, PolygonItem, RectangleItem,
                              HorizontalLineItem, TextItem, HeatmapItem>;

}  // namespace skyshield::plot
