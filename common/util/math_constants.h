#pragma once

// Mathematical constants shared by the libraries (C++17 has no std::numbers).

namespace skyshield::util {

/// π to double precision.
inline constexpr double kPi = 3.14159265358979323846;

}  // namespace skyshield::util
