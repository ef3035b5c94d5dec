#include "plot/figure_renderer.h"

#include <memory>
#include <stdexcept>

#include "plot/panel_renderer.h"
#include "plot/text.h"

namespace skyshield::plot {
namespace {

constexpr double kTitleTopPx = 10.0;
constexpr double kTitleBottomPx = 6.0;

/// A 1×1 image surface and context for measuring text.
struct MeasureContext {
  MeasureContext() : surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1)), cr(cairo_create(surface)) {}
  ~MeasureContext() {
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
  }
  MeasureContext(const MeasureContext&) = delete;
  MeasureContext& operator=(const MeasureContext&) = delete;
  cairo_surface_t* surface;
  cairo_t* cr;
};

double TitleBand(const FigureContent& figure, cairo_t* measure) {
  if (figure.title == nullptr || figure.title->empty()) return 0.0;
  return kTitleTopPx + MeasureText(measure, *figure.title, FontSizes::kFigureTitle, true).height + kTitleBottomPx;
}

}  // namespace

PixelRect PanelCell(const FigureContent& figure, int row, int col, cairo_t* measure) {
  const double band = TitleBand(figure, measure);
  const double cell_w = static_cast<double>(figure.width_px) / figure.cols;
  const double cell_h = (static_cast<double>(figure.height_px) - band) / figure.rows;
  return PixelRect{col * cell_w, band + row * cell_h, cell_w, std::max(1.0, cell_h)};
}

PanelLayout LayoutFigurePanel(const FigureContent& figure, int row, int col) {
  MeasureContext m;
  const Axes& axes = (*figure.axes)[static_cast<std::size_t>(row) * figure.cols + col];
  return LayoutPanel(axes, PanelCell(figure, row, col, m.cr), m.cr);
}

void RenderFigure(cairo_t* cr, const FigureContent& figure) {
  MeasureContext m;
  cairo_save(cr);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_restore(cr);
  if (figure.title != nullptr && !figure.title->empty()) {
    DrawText(cr, *figure.title, 0.5 * figure.width_px, kTitleTopPx, FontSizes::kFigureTitle, true,
             Color{0.1, 0.1, 0.1, 1}, HAlign::kCenter, VAlign::kTop);
  }
  for (int row = 0; row < figure.rows; ++row) {
    for (int col = 0; col < figure.cols; ++col) {
      const Axes& axes = (*figure.axes)[static_cast<std::size_t>(row) * figure.cols + col];
      const PanelLayout layout = LayoutPanel(axes, PanelCell(figure, row, col, m.cr), m.cr);
      cairo_save(cr);
      RenderPanel(cr, axes, layout);
      cairo_restore(cr);
    }
  }
}

}  // namespace skyshield::plot
