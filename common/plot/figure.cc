#include "plot/figure.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "plot/figure_renderer.h"

namespace skyshield::plot {
namespace {

std::runtime_error CairoError(const std::string& what, const std::string& path, cairo_status_t status) {
  return std::runtime_error("Figure::" + what + ": " + (path.empty() ? std::string() : "'" + path + "': ") +
                            cairo_status_to_string(status));
}

cairo_status_t AppendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

/// cairo names the SVG's root group after the surface's process-wide serial number (id="surface7" for the
/// seventh surface the process made); renaming it, and any reference to it, to "surface1" makes the document
/// depend on the drawing calls only.
std::string WithStableSurfaceId(std::string svg) {
  const std::string key = "<g id=\"surface";
  const std::size_t at = svg.find(key);
  if (at == std::string::npos) return svg;
  const std::size_t digits = at + key.size();
  std::size_t end = digits;
  while (end < svg.size() && svg[end] >= '0' && svg[end] <= '9') ++end;
  const std::string old_id = "surface" + svg.substr(digits, end - digits);
  if (old_id == "surface1") return svg;
  std::string out;
  out.reserve(svg.size());
  for (std::size_t i = 0; i < svg.size();) {
    const bool match = svg.compare(i, old_id.size(), old_id) == 0 &&
                       (i + old_id.size() >= svg.size() || svg[i + old_id.size()] < '0' || svg[i + old_id.size()] > '9') &&
                       i > 0 && (svg[i - 1] == '"' || svg[i - 1] == '#');
    if (match) {
      out += "surface1";
      i += old_id.size();
    } else {
      out += svg[i++];
    }
  }
  return out;
}

/// Owns a surface and a context drawing on it.
class Canvas {
 public:
  explicit Canvas(cairo_surface_t* surface) : surface_(surface), cr_(cairo_create(surface)) {}
  ~Canvas() {
    cairo_destroy(cr_);
    cairo_surface_destroy(surface_);
  }
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;
  cairo_surface_t* surface() const { return surface_; }
  cairo_t* cr() const { return cr_; }
  /// The first error of the context or the surface, else success.
  cairo_status_t status() const {
    const cairo_status_t s = cairo_status(cr_);
    return s != CAIRO_STATUS_SUCCESS ? s : cairo_surface_status(surface_);
  }

 private:
  cairo_surface_t* surface_;
  cairo_t* cr_;
};

void CheckSize(const char* what, int v) {
  if (v < 1 || v > Figure::kMaxSizePx) {
    throw std::invalid_argument(std::string("Figure: ") + what + " must be in 1.." +
                                std::to_string(Figure::kMaxSizePx) + ", got " + std::to_string(v));
  }
}

void CheckGrid(const char* what, int v) {
  if (v < 1 || v > Figure::kMaxPanelsPerSide) {
    throw std::invalid_argument(std::string("Figure: ") + what + " must be in 1.." +
                                std::to_string(Figure::kMaxPanelsPerSide) + ", got " + std::to_string(v));
  }
}

/// Renders onto an image surface; the caller checks the canvas status.
void RenderImage(const Canvas& canvas, const FigureContent& content) {
  if (canvas.status() != CAIRO_STATUS_SUCCESS) return;
  RenderFigure(canvas.cr(), content);
  cairo_surface_flush(canvas.surface());
}

}  // namespace

Figure::Figure(int width_px, int height_px, int rows, int cols)
    : width_px_(width_px), height_px_(height_px), rows_(rows), cols_(cols) {
  CheckSize("width_px", width_px);
  CheckSize("height_px", height_px);
  CheckGrid("rows", rows);
  CheckGrid("cols", cols);
  axes_.resize(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
}

void Figure::SetTitle(std::string title) { title_ = std::move(title); }

std::size_t Figure::Index(int row, int col) const {
  if (row < 0 || row >= rows_ || col < 0 || col >= cols_) {
    throw std::out_of_range("Figure::At: panel (" + std::to_string(row) + ", " + std::to_string(col) +
                            ") outside a " + std::to_string(rows_) + " x " + std::to_string(cols_) + " grid");
  }
  return static_cast<std::size_t>(row) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(col);
}

Axes& Figure::At(int row, int col) { return axes_[Index(row, col)]; }
const Axes& Figure::At(int row, int col) const { return axes_[Index(row, col)]; }

DataToPixel Figure::PanelTransform(int row, int col) const {
  Index(row, col);
  const FigureContent content{width_px_, height_px_, rows_, cols_, &title_, &axes_};
  return LayoutFigurePanel(content, row, col).transform();
}

void Figure::WritePng(const std::string& path) const {
  const FigureContent content{width_px_, height_px_, rows_, cols_, &title_, &axes_};
  Canvas canvas(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_px_, height_px_));
  RenderImage(canvas, content);
  if (canvas.status() != CAIRO_STATUS_SUCCESS) throw CairoError("WritePng", path, canvas.status());
  const cairo_status_t written = cairo_surface_write_to_png(canvas.surface(), path.c_str());
  if (written != CAIRO_STATUS_SUCCESS) throw CairoError("WritePng", path, written);
}

std::string Figure::EncodePng() const {
  const FigureContent content{width_px_, height_px_, rows_, cols_, &title_, &axes_};
  Canvas canvas(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_px_, height_px_));
  RenderImage(canvas, content);
  if (canvas.status() != CAIRO_STATUS_SUCCESS) throw CairoError("EncodePng", "", canvas.status());
  std::string bytes;
  const cairo_status_t written = cairo_surface_write_to_png_stream(canvas.surface(), AppendToString, &bytes);
  if (written != CAIRO_STATUS_SUCCESS) throw CairoError("EncodePng", "", written);
  return bytes;
}

void Figure::WriteSvg(const std::string& path) const {
  std::string svg;
  try {
    svg = EncodeSvg();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("Figure::WriteSvg: '" + path + "': " + e.what());
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(svg.data(), static_cast<std::streamsize>(svg.size()));
  out.close();
  if (!out) {
    const int error = errno;
    throw std::runtime_error("Figure::WriteSvg: '" + path + "': " + cairo_status_to_string(CAIRO_STATUS_WRITE_ERROR) +
                             " (" + std::strerror(error) + ")");
  }
}

std::string Figure::EncodeSvg() const {
  const FigureContent content{width_px_, height_px_, rows_, cols_, &title_, &axes_};
  std::string bytes;
  cairo_status_t status;
  {
    Canvas canvas(cairo_svg_surface_create_for_stream(AppendToString, &bytes, width_px_, height_px_));
    if (canvas.status() == CAIRO_STATUS_SUCCESS) {
      cairo_svg_surface_set_document_unit(canvas.surface(), CAIRO_SVG_UNIT_PX);
      RenderFigure(canvas.cr(), content);
      cairo_surface_finish(canvas.surface());
    }
    status = canvas.status();
  }
  if (status != CAIRO_STATUS_SUCCESS) throw CairoError("EncodeSvg", "", status);
  return WithStableSurfaceId(std::move(bytes));
}

}  // namespace skyshield::plot
