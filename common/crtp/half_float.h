#pragma once

// IEEE-754 binary16 ("FP16") conversions for the log type LOG_FP16 (8) and the param type FP16 (0x05).
// The firmware packs with single2half (src/utils/src/num.c): NaN → 0x7E00, overflow → ±inf, magnitudes below
// 2^-14 → 0 (no subnormals), mantissa rounded half-up. The decoder here is the exact binary16 → binary32
// conversion (subnormals included); the encoder rounds to nearest, ties to even, with subnormals.

#include <cstdint>

namespace skyshield::crtp {

/// The exact value of binary16 `bits` (±0, subnormals, normals, ±inf, NaN).
float HalfToFloat(uint16_t bits);

/// `value` rounded to binary16 (nearest, ties to even); overflow gives ±inf and NaN gives 0x7E00.
uint16_t FloatToHalf(float value);

}  // namespace skyshield::crtp
