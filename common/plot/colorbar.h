#pragma once

#include <cairo.h>

#include "plot/items.h"
#include "plot/panel_layout.h"

namespace skyshield::plot {

/// Draws the vertical viridis colour bar of `heat` in layout.colorbar (value_min at the bottom, value_max at the
/// top, one slice per table entry), its ticks and labels (layout.colorbar_ticks) and the rotated colour-bar label.
void DrawColorbar(cairo_t* cr, const HeatmapItem& heat, const PanelLayout& layout);

}  // namespace skyshield::plot
