#pragma once

#include <vector>

#include "plot/color.h"

namespace skyshield::plot {

/// How a line is stroked: colour, width in device pixels and an optional dash pattern
/// (alternating on/off lengths in pixels, as cairo_set_dash; empty = solid).
struct LineStyle {
  Color color;
  double width_px = 1.5;
  std::vector<double> dash_px;
};

/// How an area is filled (use Color::a < 1 for translucent bands).
struct FillStyle {
  Color color;
};

/// Marker glyphs. kTickUp / kTickDown are vertical strokes of length size_px starting at the point and going
/// up / down on the page (event marks); kCross is an "×"; kCircle and kSquare are filled, size_px across.
enum class MarkerShape { kCircle, kSquare, kTickUp, kTickDown, kCross };

struct MarkerStyle {
  Color color;
  MarkerShape shape = MarkerShape::kCircle;
  double size_px = 4.0;
};

}  // namespace skyshield::plot
