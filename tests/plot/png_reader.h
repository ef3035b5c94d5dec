#pragma once

#include <cairo.h>

#include <cstdint>
#include <string>
#include <vector>

namespace skyshield::plot::testing {

/// An 8-bit RGB pixel.
struct Rgb8 {
  int r = 0, g = 0, b = 0;
};

/// A PNG decoded with cairo_image_surface_create_from_png (ARGB32, or RGB24 for opaque files), for pixel checks.
class PngImage {
 public:
  /// Reads a PNG file; ok() is false if cairo could not.
  static PngImage FromFile(const std::string& path);
  /// Decodes PNG bytes held in memory.
  static PngImage FromBytes(const std::string& bytes);

  bool ok() const { return ok_; }
  int width() const { return width_; }
  int height() const { return height_; }
  /// The colour of pixel (x, y) (un-premultiplied; the figures are opaque).
  Rgb8 At(int x, int y) const;
  /// The colour of the pixel containing device point (px, py).
  Rgb8 AtPoint(double px, double py) const;
  /// Number of pixels in [x0, x1) × [y0, y1) within `tolerance` (per channel) of `c`.
  int CountNear(Rgb8 c, int tolerance, int x0, int y0, int x1, int y1) const;

 private:
  static PngImage FromSurface(cairo_surface_t* surface);
  bool ok_ = false;
  int width_ = 0, height_ = 0;
  std::vector<std::uint32_t> argb_;
};

/// The 8-bit colour cairo stores for a colour component c ∈ [0, 1] (round to nearest).
Rgb8 ToRgb8(double r, double g, double b);

}  // namespace skyshield::plot::testing
