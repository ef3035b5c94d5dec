#pragma once

#include <cairo.h>

#include "plot/items.h"
#include "plot/style.h"
#include "plot/transform.h"

namespace skyshield::plot {

/// Draws one recorded item on cr through the data → pixel map t (the caller clips to the plot area).
/// Non-finite points are skipped; lines and steps are reduced per pixel column first (DecimatePixelColumns); segments reaching far outside the area are cut to a box 4096 px around it
/// first (Liang–Barsky), so that huge coordinates never reach cairo's fixed-point rasteriser; vertices of filled
/// shapes (bands, polygons, rectangles) are clamped into that box instead, which leaves what is visible unchanged
/// except for shapes with vertices more than 4096 px outside.
void DrawItem(cairo_t* cr, const PlotItem& item, const DataToPixel& t);

/// Applies a line style (colour, width, dash, round joins, butt caps) to cr. Lines and steps of more than 2000
/// segments (after decimation) are stroked with bevel joins instead: the same picture at half the cost.
void ApplyLineStyle(cairo_t* cr, const LineStyle& style);

/// Adds one marker glyph centred at pixel (px, py) to cr's path (filled shapes) or strokes it (ticks, cross).
void DrawMarker(cairo_t* cr, const MarkerStyle& style, double px, double py);

}  // namespace skyshield::plot
