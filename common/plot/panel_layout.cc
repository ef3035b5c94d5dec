#include "plot/panel_layout.h"

#include <algorithm>
#include <cmath>

#include "plot/text.h"
#include "plot/ticks.h"

namespace skyshield::plot {
namespace {

int TickBudget(double length_px, double px_per_tick) {
  return std::clamp(static_cast<int>(std::floor(length_px / px_per_tick)), 2, 11);
}

double WidestLabel(cairo_t* measure, const std::vector<std::string>& labels, double size_px) {
  double widest = 0;
  for (const std::string& s : labels) widest = std::max(widest, MeasureText(measure, s, size_px).width);
  return widest;
}

}  // namespace

PanelLayout LayoutPanel(const Axes& axes, const PixelRect& cell, cairo_t* measure) {
  using M = PanelMetrics;
  PanelLayout layout;
  layout.cell = cell;
  const DataRange x0 = axes.ResolvedXRange();
  const DataRange y0 = axes.ResolvedYRange();
  const HeatmapItem* heat = axes.colorbar_source();

  const double tick_h = MeasureText(measure, "0", FontSizes::kTick).height;
  const double label_h = MeasureText(measure, "0", FontSizes::kAxisLabel).height;
  const double title_h = MeasureText(measure, "0", FontSizes::kPanelTitle, true).height;

  const double top = M::kPad + (axes.title().empty() ? 4.0 : title_h + 6.0);
  const double bottom = M::kPad + M::kTickLength + M::kTickGap + tick_h +
                        (axes.x_label().empty() ? 0.0 : M::kLabelGap + label_h);
  // First guess of the plot area; refined below once the tick labels are known.
  PixelRect area{cell.x + 50.0, cell.y + top, std::max(1.0, cell.width - 70.0), std::max(1.0, cell.height - top - bottom)};

  for (int pass = 0; pass < 3; ++pass) {
    layout.x = x0;
    layout.y = y0;
    if (axes.equal_aspect()) EqualizeAspect(layout.x, layout.y, area);
    layout.x_ticks = NiceTicks(layout.x.min, layout.x.max, TickBudget(area.width, 80.0));
    layout.y_ticks = NiceTicks(layout.y.min, layout.y.max, TickBudget(area.height, 45.0));
    layout.x_tick_labels = FormatTickLabels(layout.x_ticks);
    layout.y_tick_labels = FormatTickLabels(layout.y_ticks);

    double left = M::kPad + WidestLabel(measure, layout.y_tick_labels, FontSizes::kTick) + M::kTickGap +
                  M::kTickLength + (axes.y_label().empty() ? 0.0 : label_h + M::kLabelGap);
    // Room for half of the last x tick label past the right edge.
    const double last_x_label_half =
        layout.x_tick_labels.empty() ? 0.0 : 0.5 * MeasureText(measure, layout.x_tick_labels.back(), FontSizes::kTick).width;
    double right = std::max(M::kPad + 4.0, last_x_label_half + 2.0);
    if (heat != nullptr) {
      const double bar_h = std::max(1.0, area.height);
      layout.colorbar_ticks = NiceTicks(heat->value_min, heat->value_max, TickBudget(bar_h, 40.0));
      layout.colorbar_tick_labels = FormatTickLabels(layout.colorbar_ticks);
      right = M::kPad + M::kColorbarGap + M::kColorbarWidth + M::kTickLength + M::kTickGap +
              WidestLabel(measure, layout.colorbar_tick_labels, FontSizes::kTick) +
              (heat->colorbar_label.empty() ? 0.0 : M::kLabelGap + label_h);
    }
    left = std::max(left, 0.5 * (layout.x_tick_labels.empty()
                                     ? 0.0
                                     : MeasureText(measure, layout.x_tick_labels.front(), FontSizes::kTick).width) + 2.0);
    area = PixelRect{cell.x + left, cell.y + top, std::max(1.0, cell.width - left - right),
                     std::max(1.0, cell.height - top - bottom)};
  }
  // Final ranges for the final area (ticks and labels from the last pass already fit this area's margins).
  layout.x = x0;
  layout.y = y0;
  if (axes.equal_aspect()) {
    EqualizeAspect(layout.x, layout.y, area);
    layout.x_ticks = NiceTicks(layout.x.min, layout.x.max, TickBudget(area.width, 80.0));
    layout.y_ticks = NiceTicks(layout.y.min, layout.y.max, TickBudget(area.height, 45.0));
    layout.x_tick_labels = FormatTickLabels(layout.x_ticks);
    layout.y_tick_labels = FormatTickLabels(layout.y_ticks);
  }
  layout.plot_area = area;
  if (heat != nullptr) {
    layout.colorbar = PixelRect{area.right() + M::kColorbarGap, area.y, M::kColorbarWidth, area.height};
  }
  return layout;
}

}  // namespace skyshield::plot
