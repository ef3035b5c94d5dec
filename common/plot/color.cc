#include "plot/color.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "plot/viridis_table.h"

namespace skyshield::plot {
namespace {

void CheckAlpha(const char* where, double a) {
  if (!(a >= 0.0 && a <= 1.0)) {
    throw std::invalid_argument(std::string(where) + ": alpha must be in [0, 1], got " + std::to_string(a));
  }
}

}  // namespace

Color Rgb(int r, int g, int b, double a) {
  for (int c : {r, g, b}) {
    if (c < 0 || c > 255) {
      throw std::invalid_argument("Rgb: component must be in 0..255, got " + std::to_string(c));
    }
  }
  CheckAlpha("Rgb", a);
  return Color{r / 255.0, g / 255.0, b / 255.0, a};
}

Color Viridis(double t) {
  if (std::isnan(t)) throw std::invalid_argument("Viridis: t is NaN");
  const double clamped = std::fmin(std::fmax(t, 0.0), 1.0);
  // matplotlib ListedColormap lookup: index ⌊t·N⌋ with t = 1 mapped to the last entry.
  int index = static_cast<int>(std::floor(clamped * kViridisTableSize));
  if (index >= kViridisTableSize) index = kViridisTableSize - 1;
  const double* rgb = kViridisTable[index];
  return Color{rgb[0], rgb[1], rgb[2], 1.0};
}

Color Palette(int index) {
  static constexpr int kTableau10[10][3] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44},  {214, 39, 40},
                                            {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {127, 127, 127},
                                            {188, 189, 34},  {23, 190, 207}};
  const int i = ((index % 10) + 10) % 10;
  return Rgb(kTableau10[i][0], kTableau10[i][1], kTableau10[i][2]);
}

Color WithAlpha(Color c, double a) {
  CheckAlpha("WithAlpha", a);
  c.a = a;
  return c;
}

}  // namespace skyshield::plot
