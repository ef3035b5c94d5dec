#pragma once

#include <cairo.h>

#include "plot/axes.h"
#include "plot/transform.h"

namespace skyshield::plot {

/// Draws the legend of `axes` (every item with a non-empty label, in call order) in a box at the top-right
/// corner inside `plot_area`: a sample of each item's style, then its label. Draws nothing without labels.
void DrawLegend(cairo_t* cr, const Axes& axes, const PixelRect& plot_area);

}  // namespace skyshield::plot
