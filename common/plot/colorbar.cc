#include "plot/colorbar.h"

#include <algorithm>
#include <cmath>

#include "plot/color.h"
#include "plot/text.h"
#include "plot/viridis_table.h"

#include "util/math_constants.h"

namespace skyshield::plot {

void DrawColorbar(cairo_t* cr, const HeatmapItem& heat, const PanelLayout& layout) {
  if (!layout.colorbar) return;
  const PixelRect bar = *layout.colorbar;
  const Color ink{0.2, 0.2, 0.2, 1};
  cairo_save(cr);
  // Slice k covers t ∈ [k/N, (k+1)/N): the values that Viridis maps to table entry k. Edges snapped to pixels.
  const int n = kViridisTableSize;
  for (int k = 0; k < n; ++k) {
    const double y_low = std::round(bar.bottom() - bar.height * k / n);
    const double y_high = std::round(bar.bottom() - bar.height * (k + 1) / n);
    if (y_low <= y_high) continue;
    SetColor(cr, Viridis((k + 0.5) / n));
    cairo_rectangle(cr, bar.x, y_high, bar.width, y_low - y_high);
    cairo_fill(cr);
  }
  cairo_set_source_rgba(cr, ink.r, ink.g, ink.b, ink.a);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, std::round(bar.x) + 0.5, std::round(bar.y) + 0.5, std::round(bar.width) - 1.0,
                  std::round(bar.height) - 1.0);
  cairo_stroke(cr);
  const double span = heat.value_max - heat.value_min;
  double widest = 0;
  for (std::size_t i = 0; i < layout.colorbar_ticks.size(); ++i) {
    const double v = layout.colorbar_ticks[i];
    const double y = std::round(bar.bottom() - bar.height * (v - heat.value_min) / span) + 0.5;
    cairo_move_to(cr, bar.right(), y);
    cairo_line_to(cr, bar.right() + PanelMetrics::kTickLength, y);
    cairo_set_source_rgba(cr, ink.r, ink.g, ink.b, ink.a);
    cairo_stroke(cr);
    const std::string& label = layout.colorbar_tick_labels[i];
    widest = std::max(widest, MeasureText(cr, label, FontSizes::kTick).width);
    DrawText(cr, label, bar.right() + PanelMetrics::kTickLength + PanelMetrics::kTickGap, y, FontSizes::kTick, false,
             ink, HAlign::kLeft, VAlign::kCenter);
  }
  if (!heat.colorbar_label.empty()) {
    const double x = bar.right() + PanelMetrics::kTickLength + PanelMetrics::kTickGap + widest + PanelMetrics::kLabelGap;
    DrawText(cr, heat.colorbar_label, x, bar.y + 0.5 * bar.height, FontSizes::kAxisLabel, false, ink,
             HAlign::kCenter, VAlign::kTop, -0.5 * util::kPi);
  }
  cairo_restore(cr);
}

}  // namespace skyshield::plot
