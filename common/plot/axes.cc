#include "plot/axes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace skyshield::plot {
namespace {

constexpr double kAutoPadFraction = 0.05;

void CheckSameSize(const char* call, const char* a_name, std::size_t a, const char* b_name, std::size_t b) {
  if (a != b) {
    throw std::invalid_argument(std::string(call) + ": " + a_name + " has " + std::to_string(a) + " values but " +
                                b_name + " has " + std::to_string(b));
  }
}

DataRange CheckedRange(const char* call, double min, double max) {
  if (!(std::isfinite(min) && std::isfinite(max) && max > min)) {
    throw std::invalid_argument(std::string(call) + ": need finite min < max, got [" + std::to_string(min) + ", " +
                                std::to_string(max) + "]");
  }
  return DataRange{min, max};
}

/// The extent of the finite values added.
struct Extent {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
};

/// Padded (from points) and tight (from heat maps) extents of x and y.
struct Extents {
  Extent x_padded, y_padded, x_tight, y_tight;
  void AddPoint(double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x_padded.Add(x);
    y_padded.Add(y);
  }
};

Extents CollectExtents(const std::vector<PlotItem>& items) {
  Extents e;
  for (const PlotItem& item : items) {
    if (const auto* line = std::get_if<LineItem>(&item)) {
      for (std::size_t i = 0; i < line->x.size(); ++i) e.AddPoint(line->x[i], line->y[i]);
    } else if (const auto* step = std::get_if<StepItem>(&item)) {
      for (std::size_t i = 0; i < step->x.size(); ++i) e.AddPoint(step->x[i], step->y[i]);
    } else if (const auto* band = std::get_if<BandItem>(&item)) {
      for (std::size_t i = 0; i < band->x.size(); ++i) {
        if (std::isfinite(band->lower[i]) && std::isfinite(band->upper[i])) {
          e.AddPoint(band->x[i], band->lower[i]);
          e.AddPoint(band->x[i], band->upper[i]);
        }
      }
    } else if (const auto* markers = std::get_if<MarkersItem>(&item)) {
      for (std::size_t i = 0; i < markers->x.size(); ++i) e.AddPoint(markers->x[i], markers->y[i]);
    } else if (const auto* polygon = std::get_if<PolygonItem>(&item)) {
      for (const auto& [x, y] : polygon->xy) e.AddPoint(x, y);
    } else if (const auto* rect = std::get_if<RectangleItem>(&item)) {
      if (std::isfinite(rect->x_min) && std::isfinite(rect->x_max) && std::isfinite(rect->y_min) &&
          std::isfinite(rect->y_max)) {
        e.AddPoint(rect->x_min, rect->y_min);
        e.AddPoint(rect->x_max, rect->y_max);
      }
    } else if (const auto* hline = std::get_if<HorizontalLineItem>(&item)) {
      e.y_padded.Add(hline->y);
    } else if (const auto* text = std::get_if<TextItem>(&item)) {
      e.AddPoint(text->x, text->y);
    } else if (const auto* heat = std::get_if<HeatmapItem>(&item)) {
      const HeatGrid& g = heat->grid;
      if (g.nx > 0 && g.ny > 0) {
        e.x_tight.Add(g.x0);
        e.x_tight.Add(g.x0 + g.nx * g.cell_w);
        e.y_tight.Add(g.y0);
        e.y_tight.Add(g.y0 + g.ny * g.cell_h);
      }
    }
  }
  return e;
}

DataRange Resolve(const Extent& padded, const Extent& tight) {
  if (padded.empty() && tight.empty()) return DataRange{0.0, 1.0};
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  if (!padded.empty()) {
    const DataRange r = PaddedRange(padded.lo, padded.hi, kAutoPadFraction);
    lo = r.min;
    hi = r.max;
  }
  if (!tight.empty()) {
    lo = std::min(lo, tight.lo);
    hi = std::max(hi, tight.hi);
  }
  if (!(hi > lo)) return PaddedRange(lo, hi, kAutoPadFraction);
  return DataRange{lo, hi};
}

}  // namespace

void Axes::SetTitle(std::string title) { title_ = std::move(title); }
void Axes::SetXLabel(std::string label) { x_label_ = std::move(label); }
void Axes::SetYLabel(std::string label) { y_label_ = std::move(label); }
void Axes::SetXRange(double min, double max) { x_range_ = CheckedRange("Axes::SetXRange", min, max); }
void Axes::SetYRange(double min, double max) { y_range_ = CheckedRange("Axes::SetYRange", min, max); }
void Axes::SetEqualAspect(bool equal) { equal_aspect_ = equal; }
void Axes::SetLegend(bool show) { legend_ = show; }

void Axes::Line(std::vector<double> x, std::vector<double> y, LineStyle style, std::string label) {
  CheckSameSize("Axes::Line", "x", x.size(), "y", y.size());
  items_.emplace_back(LineItem{std::move(x), std::move(y), std::move(style), std::move(label)});
}

void Axes::Step(std::vector<double> x, std::vector<double> y, LineStyle style, std::string label) {
  CheckSameSize("Axes::Step", "x", x.size(), "y", y.size());
  items_.emplace_back(StepItem{std::move(x), std::move(y), std::move(style), std::move(label)});
}

void Axes::Band(std::vector<double> x, std::vector<double> lower, std::vector<double> upper, FillStyle fill,
                std::string label) {
  CheckSameSize("Axes::Band", "x", x.size(), "lower", lower.size());
  CheckSameSize("Axes::Band", "x", x.size(), "upper", upper.size());
  items_.emplace_back(BandItem{std::move(x), std::move(lower), std::move(upper), fill, std::move(label)});
}

void Axes::Markers(std::vector<double> x, std::vector<double> y, MarkerStyle style, std::string label) {
  CheckSameSize("Axes::Markers", "x", x.size(), "y", y.size());
  items_.emplace_back(MarkersItem{std::move(x), std::move(y), style, std::move(label)});
}

void Axes::Polygon(std::vector<std::pair<double, double>> xy, FillStyle fill, LineStyle stroke, std::string label) {
  items_.emplace_back(PolygonItem{std::move(xy), fill, std::move(stroke), std::move(label)});
}

void Axes::Rectangle(double x_min, double y_min, double x_max, double y_max, std::optional<FillStyle> fill,
                     std::optional<LineStyle> stroke, std::string label) {
  items_.emplace_back(RectangleItem{std::min(x_min, x_max), std::min(y_min, y_max), std::max(x_min, x_max),
                                    std::max(y_min, y_max), fill, std::move(stroke), std::move(label)});
}

void Axes::HorizontalLine(double y, LineStyle style, std::string label) {
  items_.emplace_back(HorizontalLineItem{y, std::move(style), std::move(label)});
}

void Axes::Text(double x, double y, std::string text, Color color, double size_px) {
  if (!(std::isfinite(size_px) && size_px > 0)) {
    throw std::invalid_argument("Axes::Text: size_px must be finite and > 0, got " + std::to_string(size_px));
  }
  items_.emplace_back(TextItem{x, y, std::move(text), color, size_px});
}

void Axes::Heatmap(HeatGrid grid, double value_min, double value_max, Color empty, std::string colorbar_label) {
  ValidateHeatGrid(grid, "Axes::Heatmap");
  if (!(std::isfinite(value_min) && std::isfinite(value_max) && value_max > value_min)) {
    throw std::invalid_argument("Axes::Heatmap: need finite value_min < value_max, got [" +
                                std::to_string(value_min) + ", " + std::to_string(value_max) + "]");
  }
  items_.emplace_back(HeatmapItem{std::move(grid), value_min, value_max, empty, std::move(colorbar_label)});
}

const HeatmapItem* Axes::colorbar_source() const {
  for (auto it = items_.rbegin(); it != items_.rend(); ++it) {
    if (const auto* heat = std::get_if<HeatmapItem>(&*it)) return heat;
  }
  return nullptr;
}

DataRange Axes::ResolvedXRange() const {
  if (x_range_) return *x_range_;
  const Extents e = CollectExtents(items_);
  return Resolve(e.x_padded, e.x_tight);
}

DataRange Axes::ResolvedYRange() const {
  if (y_range_) return *y_range_;
  const Extents e = CollectExtents(items_);
  return Resolve(e.y_padded, e.y_tight);
}

}  // namespace skyshield::plot
