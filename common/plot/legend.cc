#include "plot/legend.h"

#include <algorithm>
#include <string>
#include <vector>

#include "plot/item_drawing.h"
#include "plot/text.h"

namespace skyshield::plot {
namespace {

constexpr double kInset = 8.0;     // box to plot area edge
constexpr double kPadding = 6.0;   // inside the box
constexpr double kSwatchW = 24.0;  // style sample
constexpr double kSwatchGap = 6.0;
constexpr double kRowH = 16.0;

const std::string* LabelOf(const PlotItem& item) {
  return std::visit(
      [](const auto& it) -> const std::string* {
        using T = std::decay_t<decltype(it)>;
        if constexpr (std::is_same_v<T, TextItem> || std::is_same_v<T, HeatmapItem>) {
          return nullptr;
        } else {
          return it.label.empty() ? nullptr : &it.label;
        }
      },
      item);
}

void DrawSwatch(cairo_t* cr, const PlotItem& item, double x, double cy) {
  cairo_save(cr);
  auto line_sample = [&](const LineStyle& style) {
    cairo_new_path(cr);
    cairo_move_to(cr, x, cy);
    cairo_line_to(cr, x + kSwatchW, cy);
    ApplyLineStyle(cr, style);
    cairo_stroke(cr);
  };
  auto box_sample = [&](const FillStyle* fill, const LineStyle* stroke) {
    cairo_new_path(cr);
    cairo_rectangle(cr, x + 2, cy - 5, kSwatchW - 4, 10);
    if (fill != nullptr) {
      SetColor(cr, fill->color);
      cairo_fill_preserve(cr);
    }
    if (stroke != nullptr) {
      ApplyLineStyle(cr, *stroke);
      cairo_stroke_preserve(cr);
    }
    cairo_new_path(cr);
  };
  if (const auto* line = std::get_if<LineItem>(&item)) {
    line_sample(line->style);
  } else if (const auto* step = std::get_if<StepItem>(&item)) {
    line_sample(step->style);
  } else if (const auto* hline = std::get_if<HorizontalLineItem>(&item)) {
    line_sample(hline->style);
  } else if (const auto* band = std::get_if<BandItem>(&item)) {
    box_sample(&band->fill, nullptr);
  } else if (const auto* polygon = std::get_if<PolygonItem>(&item)) {
    box_sample(&polygon->fill, &polygon->stroke);
  } else if (const auto* rect = std::get_if<RectangleItem>(&item)) {
    box_sample(rect->fill ? &*rect->fill : nullptr, rect->stroke ? &*rect->stroke : nullptr);
  } else if (const auto* markers = std::get_if<MarkersItem>(&item)) {
    MarkerStyle style = markers->style;
    style.size_px = std::min(style.size_px, 10.0);
    const double offset = style.shape == MarkerShape::kTickUp     ? 0.5 * style.size_px
                          : style.shape == MarkerShape::kTickDown ? -0.5 * style.size_px
                                                                  : 0.0;
    DrawMarker(cr, style, x + 0.5 * kSwatchW, cy + offset);
  }
  cairo_restore(cr);
}

}  // namespace

void DrawLegend(cairo_t* cr, const Axes& axes, const PixelRect& plot_area) {
  std::vector<const PlotItem*> entries;
  double widest = 0;
  for (const PlotItem& item : axes.items()) {
    if (const std::string* label = LabelOf(item)) {
      entries.push_back(&item);
      widest = std::max(widest, MeasureText(cr, *label, FontSizes::kLegend).width);
    }
  }
  if (entries.empty()) return;
  const double w = 2 * kPadding + kSwatchW + kSwatchGap + widest;
  const double h = 2 * kPadding + kRowH * static_cast<double>(entries.size());
  const double x = plot_area.right() - kInset - w;
  const double y = plot_area.y + kInset;
  cairo_save(cr);
  cairo_new_path(cr);
  cairo_rectangle(cr, x, y, w, h);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
  cairo_set_line_width(cr, 1.0);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double cy = y + kPadding + kRowH * (static_cast<double>(i) + 0.5);
    DrawSwatch(cr, *entries[i], x + kPadding, cy);
    DrawText(cr, *LabelOf(*entries[i]), x + kPadding + kSwatchW + kSwatchGap, cy, FontSizes::kLegend, false,
             Color{0.1, 0.1, 0.1, 1}, HAlign::kLeft, VAlign::kCenter);
  }
  cairo_restore(cr);
}

}  // namespace skyshield::plot
