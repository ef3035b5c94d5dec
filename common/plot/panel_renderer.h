#pragma once

#include <cairo.h>

#include "plot/axes.h"
#include "plot/panel_layout.h"

namespace skyshield::plot {

/// Draws one panel: light grid lines at the ticks, the recorded items in call order clipped to the plot area,
/// the frame, outward ticks with labels, axis labels, the title, the legend (if enabled) and the colour bar.
void RenderPanel(cairo_t* cr, const Axes& axes, const PanelLayout& layout);

}  // namespace skyshield::plot
