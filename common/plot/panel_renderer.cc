#include "plot/panel_renderer.h"

#include <cmath>

#include "plot/colorbar.h"
#include "plot/item_drawing.h"
#include "plot/legend.h"
#include "plot/text.h"
#include "util/math_constants.h"

namespace skyshield::plot {
namespace {

using util::kPi;
const Color kInk{0.15, 0.15, 0.15, 1};
const Color kGrid{0.88, 0.88, 0.88, 1};
const Color kFrame{0.35, 0.35, 0.35, 1};

/// The centre of the pixel column / row containing v, for crisp 1 px lines.
double Crisp(double v) { return std::floor(v) + 0.5; }

void DrawGrid(cairo_t* cr, const PanelLayout& layout, const DataToPixel& t) {
  const PixelRect& a = layout.plot_area;
  cairo_save(cr);
  SetColor(cr, kGrid);
  cairo_set_line_width(cr, 1.0);
  cairo_new_path(cr);
  for (double v : layout.x_ticks) {
    const double x = Crisp(t.X(v));
    cairo_move_to(cr, x, a.y);
    cairo_line_to(cr, x, a.bottom());
  }
  for (double v : layout.y_ticks) {
    const double y = Crisp(t.Y(v));
    cairo_move_to(cr, a.x, y);
    cairo_line_to(cr, a.right(), y);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

void DrawFrameAndTicks(cairo_t* cr, const PanelLayout& layout, const DataToPixel& t) {
  using M = PanelMetrics;
  const PixelRect& a = layout.plot_area;
  cairo_save(cr);
  SetColor(cr, kFrame);
  cairo_set_line_width(cr, 1.0);
  cairo_new_path(cr);
  const double left = Crisp(a.x), top = Crisp(a.y), right = Crisp(a.right() - 1.0), bottom = Crisp(a.bottom() - 1.0);
  cairo_rectangle(cr, left, top, right - left, bottom - top);
  for (double v : layout.x_ticks) {
    const double x = Crisp(t.X(v));
    cairo_move_to(cr, x, bottom);
    cairo_line_to(cr, x, bottom + M::kTickLength);
  }
  for (double v : layout.y_ticks) {
    const double y = Crisp(t.Y(v));
    cairo_move_to(cr, left, y);
    cairo_line_to(cr, left - M::kTickLength, y);
  }
  cairo_stroke(cr);
  for (std::size_t i = 0; i < layout.x_ticks.size(); ++i) {
    DrawText(cr, layout.x_tick_labels[i], Crisp(t.X(layout.x_ticks[i])), bottom + M::kTickLength + M::kTickGap,
             FontSizes::kTick, false, kInk, HAlign::kCenter, VAlign::kTop);
  }
  for (std::size_t i = 0; i < layout.y_ticks.size(); ++i) {
    DrawText(cr, layout.y_tick_labels[i], left - M::kTickLength - M::kTickGap, Crisp(t.Y(layout.y_ticks[i])),
             FontSizes::kTick, false, kInk, HAlign::kRight, VAlign::kCenter);
  }
  cairo_restore(cr);
}

void DrawLabels(cairo_t* cr, const Axes& axes, const PanelLayout& layout) {
  using M = PanelMetrics;
  const PixelRect& a = layout.plot_area;
  const PixelRect& c = layout.cell;
  if (!axes.title().empty()) {
    DrawText(cr, axes.title(), a.x + 0.5 * a.width, c.y + M::kPad, FontSizes::kPanelTitle, true, kInk,
             HAlign::kCenter, VAlign::kTop);
  }
  if (!axes.x_label().empty()) {
    DrawText(cr, axes.x_label(), a.x + 0.5 * a.width, c.bottom() - M::kPad, FontSizes::kAxisLabel, false, kInk,
             HAlign::kCenter, VAlign::kBottom);
  }
  if (!axes.y_label().empty()) {
    // Rotated to read bottom to top; its top edge faces the panel's left edge.
    DrawText(cr, axes.y_label(), c.x + M::kPad, a.y + 0.5 * a.height, FontSizes::kAxisLabel, false, kInk,
             HAlign::kCenter, VAlign::kTop, -0.5 * kPi);
  }
}

}  // namespace

void RenderPanel(cairo_t* cr, const Axes& axes, const PanelLayout& layout) {
  const DataToPixel t = layout.transform();
  const PixelRect& a = layout.plot_area;
  DrawGrid(cr, layout, t);
  cairo_save(cr);
  cairo_new_path(cr);
  cairo_rectangle(cr, a.x, a.y, a.width, a.height);
  cairo_clip(cr);
  for (const PlotItem& item : axes.items()) DrawItem(cr, item, t);
  cairo_restore(cr);
  DrawFrameAndTicks(cr, layout, t);
  DrawLabels(cr, axes, layout);
  if (axes.legend()) DrawLegend(cr, axes, a);
  if (const HeatmapItem* heat = axes.colorbar_source()) DrawColorbar(cr, *heat, layout);
}

}  // namespace skyshield::plot
