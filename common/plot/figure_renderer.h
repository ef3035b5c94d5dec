#pragma once

#include <cairo.h>

#include <string>
#include <vector>

#include "plot/axes.h"
#include "plot/panel_layout.h"

namespace skyshield::plot {

/// What a figure is made of, for rendering: size, title and panels in row-major order.
struct FigureContent {
  int width_px = 0, height_px = 0, rows = 1, cols = 1;
  const std::string* title = nullptr;
  const std::vector<Axes>* axes = nullptr;
};

/// The cell of panel (row, col): the figure below the title band, divided evenly.
PixelRect PanelCell(const FigureContent& figure, int row, int col, cairo_t* measure);

/// Lays out panel (row, col), measuring text on a private image surface (same result for every target).
PanelLayout LayoutFigurePanel(const FigureContent& figure, int row, int col);

/// Paints the white background, the title and every panel on cr.
void RenderFigure(cairo_t* cr, const FigureContent& figure);

}  // namespace skyshield::plot
