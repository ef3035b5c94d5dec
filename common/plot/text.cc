#include "plot/text.h"

namespace skyshield::plot {

void SetColor(cairo_t* cr, const Color& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void SelectFont(cairo_t* cr, double size_px, bool bold) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size_px);
  cairo_font_options_t* options = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(options, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_antialias(options, CAIRO_ANTIALIAS_GRAY);
  cairo_set_font_options(cr, options);
  cairo_font_options_destroy(options);
}

TextSize MeasureText(cairo_t* cr, const std::string& text, double size_px, bool bold) {
  SelectFont(cr, size_px, bold);
  cairo_font_extents_t font;
  cairo_font_extents(cr, &font);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  return TextSize{extents.x_advance, font.ascent + font.descent};
}

void DrawText(cairo_t* cr, const std::string& text, double x, double y, double size_px, bool bold, Color color,
              HAlign h, VAlign v, double rotation_rad) {
  if (text.empty()) return;
  SelectFont(cr, size_px, bold);
  cairo_font_extents_t font;
  cairo_font_extents(cr, &font);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  double dx = 0;
  if (h == HAlign::kCenter) dx = -0.5 * extents.x_advance;
  if (h == HAlign::kRight) dx = -extents.x_advance;
  double dy = 0;  // baseline
  if (v == VAlign::kTop) dy = font.ascent;
  if (v == VAlign::kCenter) dy = 0.5 * (font.ascent - font.descent);
  if (v == VAlign::kBottom) dy = -font.descent;
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, rotation_rad);
  cairo_move_to(cr, dx, dy);
  SetColor(cr, color);
  cairo_show_text(cr, text.c_str());
  cairo_new_path(cr);
  cairo_restore(cr);
}

}  // namespace skyshield::plot
