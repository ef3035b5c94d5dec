#pragma once

#include <cairo.h>

#include <optional>
#include <string>
#include <vector>

#include "plot/axes.h"
#include "plot/transform.h"

namespace skyshield::plot {

/// Where one panel's parts go, in device pixels, and the ranges and ticks it shows.
struct PanelLayout {
  PixelRect cell;                     ///< the panel's share of the figure
  PixelRect plot_area;                ///< the data rectangle (clip region)
  DataRange x, y;                     ///< ranges drawn (after equal aspect)
  std::vector<double> x_ticks, y_ticks;
  std::vector<std::string> x_tick_labels, y_tick_labels;
  std::optional<PixelRect> colorbar;  ///< the colour bar, when the panel has a heat map
  std::vector<double> colorbar_ticks;
  std::vector<std::string> colorbar_tick_labels;

  DataToPixel transform() const { return DataToPixel(x, y, plot_area); }
};

/// Layout constants, pixels.
struct PanelMetrics {
  static constexpr double kPad = 8.0;          ///< around the panel
  static constexpr double kTickLength = 4.0;   ///< ticks point outwards
  static constexpr double kTickGap = 3.0;      ///< tick to its label
  static constexpr double kLabelGap = 5.0;     ///< tick labels to axis label
  static constexpr double kColorbarGap = 14.0; ///< plot area to colour bar
  static constexpr double kColorbarWidth = 16.0;
};

/// Lays out a panel: margins wide enough for the tick labels, axis labels, title and colour bar (measured in
/// `measure`'s font), the plot area inside them, the drawn ranges (Axes::Resolved*Range, then
/// EqualizeAspect when asked) and NiceTicks with about one tick per 80 px along x and per 45 px along y.
/// Margins and ticks depend on each other, so the computation is repeated a fixed three times.
PanelLayout LayoutPanel(const Axes& axes, const PixelRect& cell, cairo_t* measure);

}  // namespace skyshield::plot
