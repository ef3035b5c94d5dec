#include "png_reader.h"

#include <cmath>
#include <cstdlib>
#include <cstring>

namespace skyshield::plot::testing {
namespace {

struct ReadState {
  const std::string* bytes;
  std::size_t offset;
};

cairo_status_t ReadChunk(void* closure, unsigned char* data, unsigned int length) {
  auto* s = static_cast<ReadState*>(closure);
  if (s->offset + length > s->bytes->size()) return CAIRO_STATUS_READ_ERROR;
  std::memcpy(data, s->bytes->data() + s->offset, length);
  s->offset += length;
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

PngImage PngImage::FromSurface(cairo_surface_t* surface) {
  PngImage image;
  // cairo writes an opaque ARGB32 surface as an RGB PNG, which it reads back as RGB24.
  const cairo_format_t format = cairo_image_surface_get_format(surface);
  if (cairo_surface_status(surface) == CAIRO_STATUS_SUCCESS &&
      (format == CAIRO_FORMAT_ARGB32 || format == CAIRO_FORMAT_RGB24)) {
    image.ok_ = true;
    image.width_ = cairo_image_surface_get_width(surface);
    image.height_ = cairo_image_surface_get_height(surface);
    const int stride = cairo_image_surface_get_stride(surface);
    const unsigned char* data = cairo_image_surface_get_data(surface);
    image.argb_.resize(static_cast<std::size_t>(image.width_) * image.height_);
    for (int y = 0; y < image.height_; ++y) {
      std::memcpy(&image.argb_[static_cast<std::size_t>(y) * image.width_], data + static_cast<std::size_t>(y) * stride,
                  sizeof(std::uint32_t) * image.width_);
    }
    if (format == CAIRO_FORMAT_RGB24) {
      for (std::uint32_t& p : image.argb_) p |= 0xff000000u;
    }
  }
  cairo_surface_destroy(surface);
  return image;
}

PngImage PngImage::FromFile(const std::string& path) {
  return FromSurface(cairo_image_surface_create_from_png(path.c_str()));
}

PngImage PngImage::FromBytes(const std::string& bytes) {
  ReadState state{&bytes, 0};
  return FromSurface(cairo_image_surface_create_from_png_stream(ReadChunk, &state));
}

Rgb8 PngImage::At(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return Rgb8{-1000, -1000, -1000};
  const std::uint32_t p = argb_[static_cast<std::size_t>(y) * width_ + x];
  const int a = static_cast<int>(p >> 24);
  auto channel = [a](std::uint32_t v) { return a == 0 ? 0 : static_cast<int>((v * 255 + a / 2) / a); };
  return Rgb8{channel((p >> 16) & 0xff), channel((p >> 8) & 0xff), channel(p & 0xff)};
}

Rgb8 PngImage::AtPoint(double px, double py) const {
  return At(static_cast<int>(std::floor(px)), static_cast<int>(std::floor(py)));
}

int PngImage::CountNear(Rgb8 c, int tolerance, int x0, int y0, int x1, int y1) const {
  int n = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const Rgb8 p = At(x, y);
      if (std::abs(p.r - c.r) <= tolerance && std::abs(p.g - c.g) <= tolerance && std::abs(p.b - c.b) <= tolerance) {
        ++n;
      }
    }
  }
  return n;
}

Rgb8 ToRgb8(double r, double g, double b) {
  return Rgb8{static_cast<int>(std::lround(r * 255)), static_cast<int>(std::lround(g * 255)),
              static_cast<int>(std::lround(b * 255))};
}

}  // namespace skyshield::plot::testing
