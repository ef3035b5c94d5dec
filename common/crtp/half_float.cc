#include "crtp/half_float.h"

#include <cmath>
#include <cstring>
#include <limits>

namespace skyshield::crtp {

float HalfToFloat(uint16_t bits) {
  const bool negative = (bits & 0x8000) != 0;
  const int exponent = (bits >> 10) & 0x1F;
  const int mantissa = bits & 0x3FF;
  float magnitude;
  if (exponent == 0) {
    magnitude = std::ldexp(static_cast<float>(mantissa), -24);  // subnormal: m · 2^-24
  } else if (exponent == 0x1F) {
    magnitude = mantissa == 0 ? std::numeric_limits<float>::infinity() : std::numeric_limits<float>::quiet_NaN();
  } else {
    magnitude = std::ldexp(static_cast<float>(mantissa + 1024), exponent - 25);  // (1 + m/1024) · 2^(e-15)
  }
  return negative ? -magnitude : magnitude;
}

uint16_t FloatToHalf(float value) {
  uint32_t f;
  std::memcpy(&f, &value, sizeof(f));
  const uint16_t sign = static_cast<uint16_t>((f >> 16) & 0x8000);
  const uint32_t abs_bits = f & 0x7FFFFFFF;
  if (abs_bits > 0x7F800000) return 0x7E00;                   // NaN
  if (abs_bits >= 0x477FF000) return sign | 0x7C00;           // ≥ 65520 rounds to inf (and inf itself)
  if (abs_bits < 0x38800000) {                                // below 2^-14: subnormal or zero
    // m = |value| · 2^24, rounded to nearest even; std::nearbyint uses the default rounding (to even).
    const float magnitude = std::fabs(value);
    const auto m = static_cast<uint16_t>(std::nearbyint(std::ldexp(magnitude, 24)));
    return sign | m;  // m == 1024 is the smallest normal, which the bit pattern encodes correctly
  }
  // Normal: rebias the exponent (127 → 15) and round the 23-bit mantissa to 10 bits, ties to even.
  uint32_t half = ((abs_bits >> 23) - 112) << 10 | ((abs_bits >> 13) & 0x3FF);
  const uint32_t rest = abs_bits & 0x1FFF;
  if (rest > 0x1000 || (rest == 0x1000 && (half & 1) != 0)) ++half;  // a carry into the exponent is correct
  return static_cast<uint16_t>(sign | half);
}

}  // namespace skyshield::crtp
