#pragma once

// Precondition checks shared by the encoders: each throws std::invalid_argument naming the field and the value.

#include <cmath>
#include <stdexcept>
#include <string>

namespace skyshield::crtp {

/// @throws std::invalid_argument if `value` is NaN or infinite; `what` names the field ("roll_deg").
inline double RequireFinite(double value, const char* what) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string(what) + " must be finite, got " + std::to_string(value));
  }
  return value;
}

/// @throws std::invalid_argument if `value` is not finite or does not fit a binary32 float.
inline float RequireFiniteFloat(double value, const char* what) {
  RequireFinite(value, what);
  if (std::fabs(value) > 3.4028234663852886e38) {
    throw std::invalid_argument(std::string(what) + " does not fit a 32-bit float: " + std::to_string(value));
  }
  return static_cast<float>(value);
}

}  // namespace skyshield::crtp
