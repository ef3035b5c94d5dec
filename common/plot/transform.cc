#include "plot/transform.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace skyshield::plot {
namespace {

void CheckRange(const char* where, const char* axis, const DataRange& r) {
  if (!(std::isfinite(r.min) && std::isfinite(r.max) && r.max > r.min && std::isfinite(r.span()))) {
    throw std::invalid_argument(std::string(where) + ": " + axis + " range must be finite with max > min, got [" +
                                std::to_string(r.min) + ", " + std::to_string(r.max) + "]");
  }
}

void CheckArea(const char* where, const PixelRect& a) {
  if (!(a.width > 0 && a.height > 0)) {
    throw std::invalid_argument(std::string(where) + ": pixel area must have positive size, got " +
                                std::to_string(a.width) + " x " + std::to_string(a.height));
  }
}

}  // namespace

DataRange PaddedRange(double lo, double hi, double pad_fraction) {
  if (!(std::isfinite(lo) && std::isfinite(hi) && lo <= hi)) {
    throw std::invalid_argument("PaddedRange: need finite lo <= hi, got [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]");
  }
  if (!(pad_fraction >= 0)) {
    throw std::invalid_argument("PaddedRange: pad_fraction must be >= 0, got " + std::to_string(pad_fraction));
  }
  if (lo == hi || !(hi - lo > 1e-12 * std::fabs(lo))) {
    const double half = lo == 0.0 ? 1.0 : 0.1 * std::fabs(lo);
    return DataRange{lo - half, hi + half};
  }
  const double pad = pad_fraction * (hi - lo);
  return DataRange{lo - pad, hi + pad};
}

DataToPixel::DataToPixel(DataRange x, DataRange y, PixelRect area) : x_(x), y_(y), area_(area) {
  CheckRange("DataToPixel", "x", x);
  CheckRange("DataToPixel", "y", y);
  CheckArea("DataToPixel", area);
  sx_ = area.width / x.span();
  sy_ = area.height / y.span();
}

void EqualizeAspect(DataRange& x, DataRange& y, const PixelRect& area) {
  CheckRange("EqualizeAspect", "x", x);
  CheckRange("EqualizeAspect", "y", y);
  CheckArea("EqualizeAspect", area);
  // The common scale is the smaller one, so both ranges stay visible.
  const double scale = std::fmin(area.width / x.span(), area.height / y.span());
  const double x_half = 0.5 * area.width / scale;
  const double y_half = 0.5 * area.height / scale;
  const double xc = 0.5 * (x.min + x.max);
  const double yc = 0.5 * (y.min + y.max);
  x = DataRange{xc - x_half, xc + x_half};
  y = DataRange{yc - y_half, yc + y_half};
}

}  // namespace skyshield::plot
