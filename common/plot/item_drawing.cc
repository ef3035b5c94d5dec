#include "plot/item_drawing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "plot/polyline_decimation.h"
#include "plot/text.h"
#include "util/math_constants.h"

namespace skyshield::plot {
namespace {

constexpr double kGuardPx = 4096.0;
using util::kPi;
constexpr std::size_t kRoundJoinMaxSegments = 2000;

struct Box {
  double x0, y0, x1, y1;
};

Box GuardBox(const DataToPixel& t) {
  const PixelRect& a = t.area();
  return Box{a.x - kGuardPx, a.y - kGuardPx, a.right() + kGuardPx, a.bottom() + kGuardPx};
}

/// Liang–Barsky: cuts segment p → q to box b; false if nothing is left.
bool ClipSegment(const Box& b, double& px, double& py, double& qx, double& qy) {
  const double dx = qx - px;
  const double dy = qy - py;
  double t0 = 0.0;
  double t1 = 1.0;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {px - b.x0, b.x1 - px, py - b.y0, b.y1 - py};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0.0) {
      if (r > t1) return false;
      t0 = std::max(t0, r);
    } else {
      if (r < t0) return false;
      t1 = std::min(t1, r);
    }
  }
  const double nqx = px + t1 * dx, nqy = py + t1 * dy;
  px += t0 * dx;
  py += t0 * dy;
  qx = nqx;
  qy = nqy;
  return true;
}

/// Appends the polyline through the finite points to cr's path; a non-finite point breaks it. The pixel points are
/// first reduced per pixel column (DecimatePixelColumns, M4), which keeps a 50,000-point series cheap to stroke.
/// @return the number of segments appended.
std::size_t AppendPolyline(cairo_t* cr, const std::vector<double>& x, const std::vector<double>& y,
                           const DataToPixel& t) {
  std::vector<PixelPoint> pixels(x.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < x.size(); ++i) {
    pixels[i] = std::isfinite(x[i]) && std::isfinite(y[i]) ? PixelPoint{t.X(x[i]), t.Y(y[i])} : PixelPoint{nan, nan};
  }
  pixels = DecimatePixelColumns(pixels);
  const Box box = GuardBox(t);
  bool have_prev = false;
  double prev_x = 0, prev_y = 0;
  bool pen_at_prev = false;  // the current point of the path is (prev_x, prev_y)
  std::size_t segments = 0;
  for (const PixelPoint& p : pixels) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      have_prev = false;
      pen_at_prev = false;
      continue;
    }
    if (!have_prev) {
      // The first point of a piece; the next segment draws from it.
      have_prev = true;
      pen_at_prev = false;
      prev_x = p.x;
      prev_y = p.y;
      continue;
    }
    double ax = prev_x, ay = prev_y, bx = p.x, by = p.y;
    const bool visible = ClipSegment(box, ax, ay, bx, by);
    if (visible) {
      if (!pen_at_prev || ax != prev_x || ay != prev_y) cairo_move_to(cr, ax, ay);
      cairo_line_to(cr, bx, by);
      ++segments;
    }
    pen_at_prev = visible && bx == p.x && by == p.y;
    prev_x = p.x;
    prev_y = p.y;
  }
  return segments;
}

void StrokeLine(cairo_t* cr, const std::vector<double>& x, const std::vector<double>& y, const LineStyle& style,
                const DataToPixel& t) {
  cairo_new_path(cr);
  const std::size_t segments = AppendPolyline(cr, x, y, t);
  ApplyLineStyle(cr, style);
  // Round joins on thousands of pixel-sized segments double cairo's stroking time and are invisible there.
  if (segments > kRoundJoinMaxSegments) cairo_set_line_join(cr, CAIRO_LINE_JOIN_BEVEL);
  cairo_stroke(cr);
}

void DrawStep(cairo_t* cr, const StepItem& step, const DataToPixel& t) {
  // Post-step: (x_i, y_i) → (x_{i+1}, y_i) → (x_{i+1}, y_{i+1}).
  std::vector<double> sx, sy;
  sx.reserve(2 * step.x.size());
  sy.reserve(2 * step.x.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < step.x.size(); ++i) {
    if (!std::isfinite(step.x[i]) || !std::isfinite(step.y[i])) {
      sx.push_back(nan);
      sy.push_back(nan);
      continue;
    }
    sx.push_back(step.x[i]);
    sy.push_back(step.y[i]);
    if (i + 1 < step.x.size() && std::isfinite(step.x[i + 1])) {
      sx.push_back(step.x[i + 1]);
      sy.push_back(step.y[i]);
    }
  }
  StrokeLine(cr, sx, sy, step.style, t);
}

/// Clamps a pixel coordinate into the guard box (for filled areas whose vertices lie far outside).
double Clamp(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

/// Appends one closed band piece, points [i, j): the upper edge forwards, the lower edge backwards, each edge
/// reduced per pixel column (DecimatePixelColumns) and clamped into the guard box.
void AppendBandPiece(cairo_t* cr, const BandItem& band, std::size_t i, std::size_t j, const DataToPixel& t) {
  const Box box = GuardBox(t);
  std::vector<PixelPoint> upper, lower;
  upper.reserve(j - i);
  lower.reserve(j - i);
  for (std::size_t k = i; k < j; ++k) {
    const double px = Clamp(t.X(band.x[k]), box.x0, box.x1);
    upper.push_back({px, Clamp(t.Y(band.upper[k]), box.y0, box.y1)});
    lower.push_back({px, Clamp(t.Y(band.lower[k]), box.y0, box.y1)});
  }
  upper = DecimatePixelColumns(upper);
  lower = DecimatePixelColumns(lower);
  cairo_move_to(cr, upper.front().x, upper.front().y);
  for (std::size_t k = 1; k < upper.size(); ++k) cairo_line_to(cr, upper[k].x, upper[k].y);
  for (std::size_t k = lower.size(); k-- > 0;) cairo_line_to(cr, lower[k].x, lower[k].y);
  cairo_close_path(cr);
}

void DrawBand(cairo_t* cr, const BandItem& band, const DataToPixel& t) {
  cairo_new_path(cr);
  const std::size_t n = band.x.size();
  auto valid = [&](std::size_t k) {
    return std::isfinite(band.x[k]) && std::isfinite(band.lower[k]) && std::isfinite(band.upper[k]);
  };
  std::size_t i = 0;
  while (i < n) {
    while (i < n && !valid(i)) ++i;
    std::size_t j = i;
    while (j < n && valid(j)) ++j;
    if (j > i) AppendBandPiece(cr, band, i, j, t);
    i = j;
  }
  SetColor(cr, band.fill.color);
  cairo_fill(cr);
}

void DrawMarkers(cairo_t* cr, const MarkersItem& markers, const DataToPixel& t) {
  const Box box = GuardBox(t);
  for (std::size_t i = 0; i < markers.x.size(); ++i) {
    if (!std::isfinite(markers.x[i]) || !std::isfinite(markers.y[i])) continue;
    const double px = t.X(markers.x[i]);
    const double py = t.Y(markers.y[i]);
    if (px < box.x0 || px > box.x1 || py < box.y0 || py > box.y1) continue;
    DrawMarker(cr, markers.style, px, py);
  }
}

void DrawPolygon(cairo_t* cr, const PolygonItem& polygon, const DataToPixel& t) {
  const Box box = GuardBox(t);
  cairo_new_path(cr);
  int vertices = 0;
  for (const auto& [x, y] : polygon.xy) {
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    const double px = Clamp(t.X(x), box.x0, box.x1), py = Clamp(t.Y(y), box.y0, box.y1);
    if (vertices++ == 0) cairo_move_to(cr, px, py);
    else cairo_line_to(cr, px, py);
  }
  if (vertices < 3) {
    cairo_new_path(cr);
    return;
  }
  cairo_close_path(cr);
  SetColor(cr, polygon.fill.color);
  cairo_fill_preserve(cr);
  ApplyLineStyle(cr, polygon.stroke);
  cairo_stroke(cr);
}

void DrawRectangle(cairo_t* cr, const RectangleItem& rect, const DataToPixel& t) {
  if (!std::isfinite(rect.x_min) || !std::isfinite(rect.x_max) || !std::isfinite(rect.y_min) ||
      !std::isfinite(rect.y_max)) {
    return;
  }
  const Box box = GuardBox(t);
  const double x0 = Clamp(t.X(rect.x_min), box.x0, box.x1), x1 = Clamp(t.X(rect.x_max), box.x0, box.x1);
  const double y0 = Clamp(t.Y(rect.y_max), box.y0, box.y1), y1 = Clamp(t.Y(rect.y_min), box.y0, box.y1);
  cairo_new_path(cr);
  cairo_rectangle(cr, x0, y0, x1 - x0, y1 - y0);
  if (rect.fill) {
    SetColor(cr, rect.fill->color);
    cairo_fill_preserve(cr);
  }
  if (rect.stroke) {
    ApplyLineStyle(cr, *rect.stroke);
    cairo_stroke_preserve(cr);
  }
  cairo_new_path(cr);
}

void DrawHorizontalLine(cairo_t* cr, const HorizontalLineItem& line, const DataToPixel& t) {
  if (!std::isfinite(line.y)) return;
  const double py = t.Y(line.y);
  const PixelRect& a = t.area();
  if (py < a.y - kGuardPx || py > a.bottom() + kGuardPx) return;
  cairo_new_path(cr);
  cairo_move_to(cr, a.x, py);
  cairo_line_to(cr, a.right(), py);
  ApplyLineStyle(cr, line.style);
  cairo_stroke(cr);
}

void DrawTextItem(cairo_t* cr, const TextItem& text, const DataToPixel& t) {
  if (!std::isfinite(text.x) || !std::isfinite(text.y)) return;
  const double px = t.X(text.x), py = t.Y(text.y);
  const Box box = GuardBox(t);
  if (px < box.x0 || px > box.x1 || py < box.y0 || py > box.y1) return;
  DrawText(cr, text.text, px, py, text.size_px, false, text.color, HAlign::kLeft, VAlign::kCenter);
}

void DrawHeatmap(cairo_t* cr, const HeatmapItem& heat, const DataToPixel& t) {
  const HeatGrid& g = heat.grid;
  if (g.nx == 0 || g.ny == 0) return;
  const Box box = GuardBox(t);
  // Cell edges snapped to whole pixels, so that neighbouring cells share an edge without an antialiased seam.
  std::vector<double> ex(static_cast<std::size_t>(g.nx) + 1), ey(static_cast<std::size_t>(g.ny) + 1);
  for (int i = 0; i <= g.nx; ++i) ex[i] = std::round(Clamp(t.X(g.x0 + i * g.cell_w), box.x0, box.x1));
  for (int j = 0; j <= g.ny; ++j) ey[j] = std::round(Clamp(t.Y(g.y0 + j * g.cell_h), box.y0, box.y1));
  const PixelRect& a = t.area();
  const double span = heat.value_max - heat.value_min;
  for (int iy = 0; iy < g.ny; ++iy) {
    const double top = ey[iy + 1], bottom = ey[iy];  // y up: row iy+1's edge is above row iy's
    if (bottom <= top || bottom < a.y || top > a.bottom()) continue;
    for (int ix = 0; ix < g.nx; ++ix) {
      const double left = ex[ix], right = ex[ix + 1];
      if (right <= left || right < a.x || left > a.right()) continue;
      const double v = g.values[static_cast<std::size_t>(iy) * g.nx + ix];
      SetColor(cr, std::isnan(v) ? heat.empty : Viridis((v - heat.value_min) / span));
      cairo_rectangle(cr, left, top, right - left, bottom - top);
      cairo_fill(cr);
    }
  }
}

}  // namespace

void ApplyLineStyle(cairo_t* cr, const LineStyle& style) {
  SetColor(cr, style.color);
  cairo_set_line_width(cr, style.width_px);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  if (style.dash_px.empty()) {
    cairo_set_dash(cr, nullptr, 0, 0.0);
  } else {
    cairo_set_dash(cr, style.dash_px.data(), static_cast<int>(style.dash_px.size()), 0.0);
  }
}

void DrawMarker(cairo_t* cr, const MarkerStyle& style, double px, double py) {
  const double s = style.size_px;
  SetColor(cr, style.color);
  cairo_new_path(cr);
  switch (style.shape) {
    case MarkerShape::kCircle:
      cairo_arc(cr, px, py, 0.5 * s, 0.0, 2.0 * kPi);
      cairo_fill(cr);
      break;
    case MarkerShape::kSquare:
      cairo_rectangle(cr, px - 0.5 * s, py - 0.5 * s, s, s);
      cairo_fill(cr);
      break;
    case MarkerShape::kTickUp:
    case MarkerShape::kTickDown:
      cairo_set_dash(cr, nullptr, 0, 0.0);
      cairo_set_line_width(cr, std::max(1.0, 0.25 * s));
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
      cairo_move_to(cr, px, py);
      cairo_line_to(cr, px, style.shape == MarkerShape::kTickUp ? py - s : py + s);
      cairo_stroke(cr);
      break;
    case MarkerShape::kCross:
      cairo_set_dash(cr, nullptr, 0, 0.0);
      cairo_set_line_width(cr, std::max(1.0, 0.25 * s));
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
      cairo_move_to(cr, px - 0.5 * s, py - 0.5 * s);
      cairo_line_to(cr, px + 0.5 * s, py + 0.5 * s);
      cairo_move_to(cr, px - 0.5 * s, py + 0.5 * s);
      cairo_line_to(cr, px + 0.5 * s, py - 0.5 * s);
      cairo_stroke(cr);
      break;
  }
}

void DrawItem(cairo_t* cr, const PlotItem& item, const DataToPixel& t) {
  cairo_save(cr);
  if (const auto* line = std::get_if<LineItem>(&item)) {
    StrokeLine(cr, line->x, line->y, line->style, t);
  } else if (const auto* step = std::get_if<StepItem>(&item)) {
    DrawStep(cr, *step, t);
  } else if (const auto* band = std::get_if<BandItem>(&item)) {
    DrawBand(cr, *band, t);
  } else if (const auto* markers = std::get_if<MarkersItem>(&item)) {
    DrawMarkers(cr, *markers, t);
  } else if (const auto* polygon = std::get_if<PolygonItem>(&item)) {
    DrawPolygon(cr, *polygon, t);
  } else if (const auto* rect = std::get_if<RectangleItem>(&item)) {
    DrawRectangle(cr, *rect, t);
  } else if (const auto* hline = std::get_if<HorizontalLineItem>(&item)) {
    DrawHorizontalLine(cr, *hline, t);
  } else if (const auto* text = std::get_if<TextItem>(&item)) {
    DrawTextItem(cr, *text, t);
  } else if (const auto* heat = std::get_if<HeatmapItem>(&item)) {
    DrawHeatmap(cr, *heat, t);
  }
  cairo_restore(cr);
}

}  // namespace skyshield::plot
