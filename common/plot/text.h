#pragma once

#include <cairo.h>

#include <string>

#include "plot/color.h"

namespace skyshield::plot {

/// Text drawn with cairo's toy font API, family "sans-serif" (resolved by fontconfig; DejaVu Sans on
/// Debian), with hinting off so that metrics and layout are the same on every surface type.

/// Font sizes in pixels used by the figure layout.
struct FontSizes {
  static constexpr double kTick = 10.0;
  static constexpr double kAxisLabel = 11.5;
  static constexpr double kPanelTitle = 12.5;
  static constexpr double kFigureTitle = 15.0;
  static constexpr double kLegend = 10.0;
};

enum class HAlign { kLeft, kCenter, kRight };
enum class VAlign { kTop, kCenter, kBaseline, kBottom };

/// Width (advance) and line height (ascent + descent) of a text, pixels.
struct TextSize {
  double width = 0;
  double height = 0;
};

/// Selects the font on cr and sets the surface-independent font options (no hinting, grey antialiasing).
void SelectFont(cairo_t* cr, double size_px, bool bold);

/// The size of `text` in the given font (cr's font is changed).
TextSize MeasureText(cairo_t* cr, const std::string& text, double size_px, bool bold = false);

/// Draws `text` anchored at (x, y) in device pixels, aligned as asked; rotation_rad turns it about the anchor
/// (−π/2: reading bottom to top).
void DrawText(cairo_t* cr, const std::string& text, double x, double y, double size_px, bool bold, Color color,
              HAlign h, VAlign v, double rotation_rad = 0.0);

/// Sets cr's source colour.
void SetColor(cairo_t* cr, const Color& c);

}  // namespace skyshield::plot
