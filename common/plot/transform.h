#pragma once

namespace skyshield::plot {

/// A closed interval [min, max] of data values, min < max once resolved for drawing.
struct DataRange {
  double min = 0;
  double max = 1;
  double span() const { return max - min; }
};

/// A rectangle in device pixels; (x, y) is the top-left corner, y grows downwards (cairo's convention).
struct PixelRect {
  double x = 0, y = 0, width = 0, height = 0;
  double right() const { return x + width; }
  double bottom() const { return y + height; }
};

/// The range to draw for data spanning [lo, hi] (lo ≤ hi, finite): widened by `pad_fraction`·(hi − lo) on each
/// side. A degenerate range (lo == hi: one point, or all values equal) becomes lo ± 0.1·|lo| (lo ± 1 when
/// lo == 0) and is not padded further.
/// @throws std::invalid_argument if lo or hi is not finite, lo > hi, or pad_fraction < 0.
DataRange PaddedRange(double lo, double hi, double pad_fraction);

/// The affine data → pixel map of one plot panel, y up:
///   px = area.x + area.width · (x − x.min) / (x.max − x.min)
///   py = area.y + area.height · (1 − (y − y.min) / (y.max − y.min))
/// so (x.min, y.min) is the bottom-left corner of `area` and (x.max, y.max) its top-right corner.
class DataToPixel {
 public:
  /// @throws std::invalid_argument if a range is not finite with max > min, or area has width or height ≤ 0.
  DataToPixel(DataRange x, DataRange y, PixelRect area);

  double X(double x) const { return area_.x + (x - x_.min) * sx_; }
  double Y(double y) const { return area_.y + area_.height - (y - y_.min) * sy_; }
  /// Pixels per data unit along x and y.
  double x_scale() const { return sx_; }
  double y_scale() const { return sy_; }
  const DataRange& x_range() const { return x_; }
  const DataRange& y_range() const { return y_; }
  const PixelRect& area() const { return area_; }

 private:
  DataRange x_, y_;
  PixelRect area_;
  double sx_, sy_;
};

/// Widens the range of one axis about its centre so that one data unit has the same length on both axes
/// (the other axis keeps its range): used for maps and heat maps.
/// @throws std::invalid_argument if a range has max ≤ min or area has width or height ≤ 0.
void EqualizeAspect(DataRange& x, DataRange& y, const PixelRect& area);

}  // namespace skyshield::plot
